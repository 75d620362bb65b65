// What the Node tests of tests/browser share: their arguments, running voxprm's programs,
// skipping (exit 77, ctest's "skipped") with one line when a tool they need is absent, and
// headless chromium with watched pages.
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { spawnSync } = require('child_process');

// The value after `name` on the command line.
function arg(name) {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) throw new Error(`missing ${name}`);
  return process.argv[i + 1];
}

// Runs `exe args`; its stdout, or an error with its stderr when it fails.
function run(exe, args) {
  const r = spawnSync(exe, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`${exe} ${args.join(' ')} failed (${r.status}): ${r.stderr}`);
  return r.stdout;
}

// require(module), or "<test> skipped: <module> not found (...)" and exit 77.
function requireOrSkip(test, module) {
  try {
    return require(module);
  } catch (e) {
    console.log(`${test} skipped: ${module} not found (${e.message})`);
    process.exit(77);
  }
}

// playwright-core's chromium for the browser at `exe`, or a skip line and exit 77.
function chromiumOrSkip(test, exe) {
  if (!fs.existsSync(exe)) {
    console.log(`${test} skipped: ${exe} not found`);
    process.exit(77);
  }
  return requireOrSkip(test, 'playwright-core').chromium;
}

// Headless chromium at `exe` with a fresh profile, a `viewport` and 1 device pixel per CSS pixel,
// every network feature off, and `extraArgs`. Runs `use(context)`, then closes the browser and
// removes the profile, whatever `use` did.
async function withHeadless(chromium, exe, viewport, extraArgs, use) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'voxprm-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: exe,
    headless: true,
    viewport,
    deviceScaleFactor: 1,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      ...extraArgs],
  });
  try {
    return await use(context);
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

// A new page of `context` that records every request's URL, page error and console message of
// the types in `consoleTypes` ('error', 'warning', ...). Returns { page, requests, errors }.
async function watchedPage(context, consoleTypes) {
  const requests = [];
  const errors = [];
  const page = await context.newPage();
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (consoleTypes.includes(m.type())) errors.push(m.text());
  });
  return { page, requests, errors };
}

// Polls `predicate` in the page every 50 ms until it is true; throws "<what>: not true after
// <timeoutMs> ms" when it does not become true in time.
async function waitInPage(page, predicate, timeoutMs, what) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    if (await page.evaluate(predicate)) return;
    if (Date.now() > end) throw new Error(`${what}: not true after ${timeoutMs} ms`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

module.exports = { arg, run, requireOrSkip, chromiumOrSkip, withHeadless, watchedPage, waitInPage };
