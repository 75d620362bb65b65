// What the Node tests of tests/browser share: their arguments, running voxprm's programs, and
// skipping (exit 77, ctest's "skipped") with one line when a tool they need is absent.
'use strict';
const fs = require('fs');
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

module.exports = { arg, run, requireOrSkip, chromiumOrSkip };
