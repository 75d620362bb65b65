#!/usr/bin/env node
// Browser test of `voxprm bench`'s report.html (ctest label "browser"). Runs a small bench (two
// problems; OMPL's PRM with its own and with voxprm's sampler beside voxprm's PRM, when voxprm
// has OMPL), then Debian's chromium, headless, driven by playwright-core, loads the page and
// checks: no console errors or page errors and no request but the page itself; three charts per
// problem of the embedded data (time to solve: box plots on a logarithmic axis with labelled
// ticks, a time-limit line and a dataset of the configurations with unsolved runs, exactly those
// of the data; runs solved; path length), a box or bar per configuration (a length box only where
// a run solved), axis titles, and legends that name each family of configurations present; and
// that every chart drew on its canvas. It leaves
// a screenshot of the page in --out (report.png).
//
// usage: node report_test.cjs --chromium EXE --voxprm EXE --data DIR --out DIR
// (NODE_PATH must reach playwright-core). Exit 0 pass, 1 fail, 77 skipped (no chromium).
'use strict';
const assert = require('assert');
const fs = require('fs');
const path = require('path');
const { spawnSync } = require('child_process');
const { pathToFileURL } = require('url');

const { arg, chromiumOrSkip, withHeadless, watchedPage, waitInPage } = require('./common.cjs');

const chromiumPath = arg('--chromium');
const voxprm = arg('--voxprm');
const data = arg('--data');
const out = arg('--out');
const chromium = chromiumOrSkip('browser.report', chromiumPath);
fs.mkdirSync(out, { recursive: true });

// The bench: with OMPL's rows when this voxprm has OMPL.
function bench(dir) {
  const common = [path.join(data, 'Easy.cfg'), path.join(data, 'cubicles.cfg'), '--runs', '2',
    '--time-limit', '2', '--ours', 'uniform', 'voxel', '--threads', '1', '--out-dir', dir, '-q'];
  let r = spawnSync(voxprm, ['bench', ...common, '--ompl', 'uniform', 'voxel'], { encoding: 'utf8' });
  if (r.status === 2 && /built without OMPL/.test(r.stderr + r.stdout))
    r = spawnSync(voxprm, ['bench', ...common, '--no-ompl'], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`voxprm bench failed (${r.status}): ${r.stderr}${r.stdout}`);
}

// Polls a predicate with page.evaluate (not waitForFunction: it needs eval, which the page's
// Content-Security-Policy forbids).
(async () => {
  const dir = path.join(out, 'bench');
  fs.rmSync(dir, { recursive: true, force: true });
  bench(dir);
  const file = path.join(dir, 'report.html');
  const html = fs.readFileSync(file, 'utf8');
  const open = '<script id="voxprm-bench" type="application/json">';
  const at = html.indexOf(open) + open.length;
  const embedded = JSON.parse(html.slice(at, html.indexOf('</script>', at)));
  const configs = embedded.configs;
  const families = new Set(configs.map((c) => c.family));
  // report/main.js's families, in its order.
  const familyKeys = ['ompl', 'ompl-voxel', 'voxprm'];
  const familyLabels = ["OMPL (OMPL's own sampling)", "OMPL's PRM with voxprm's voxel sampler", "voxprm's planners"];

  await withHeadless(chromium, chromiumPath, { width: 1300, height: 900 }, [], async (context) => {
    const url = pathToFileURL(file).href;
    const { page, requests, errors } = await watchedPage(context, ['error', 'warning']);
    await page.goto(url);
    await waitInPage(page, () => window.voxprmReport && (voxprmReport.ready || voxprmReport.error), 30000,
      'report start');
    const info = await page.evaluate(() => ({
      ready: voxprmReport.ready,
      error: voxprmReport.error,
      charts: voxprmReport.charts,
      canvases: document.querySelectorAll('canvas').length,
      instances: voxprmReport.instances().map((c) => {
        // Pixels drawn: not the page's white, nor transparent.
        const ctx = c.canvas.getContext('2d');
        const img = ctx.getImageData(0, 0, c.canvas.width, c.canvas.height).data;
        let drawn = 0;
        for (let i = 0; i < img.length; i += 4)
          if (img[i + 3] > 0 && (img[i] < 240 || img[i + 1] < 240 || img[i + 2] < 240)) ++drawn;
        return {
          id: c.canvas.id,
          type: c.config.type,
          drawn,
          labels: c.data.labels,
          datasets: c.data.datasets.map((d) => ({
            type: d.type || c.config.type,
            label: d.label,
            points: d.data.filter((v) => v !== null && v !== undefined).length,
          })),
          yType: c.scales.y.type,
          yTitle: c.options.scales.y.title.text,
          xTitle: c.options.scales.x.title.text,
          yTickLabels: c.scales.y.ticks.filter((t) => t.label !== '' && t.label !== undefined).length,
          legend: c.legend.legendItems.map((i) => i.text),
        };
      }),
    }));
    assert.strictEqual(info.error, null, 'the page script threw');
    assert.ok(info.ready, 'report ready');
    assert.deepStrictEqual(errors, [], 'console errors or warnings');
    assert.deepStrictEqual(requests, [url], 'the page made requests besides itself');

    const nProblems = embedded.problems.length;
    assert.strictEqual(nProblems, 2);
    assert.strictEqual(info.canvases, 3 * nProblems);
    assert.strictEqual(info.instances.length, 3 * nProblems, 'Chart.js instances');
    assert.strictEqual(info.charts.length, 3 * nProblems);
    const byId = new Map(info.instances.map((c) => [c.id, c]));
    embedded.problems.forEach((problem, p) => {
      const rows = embedded.summary.filter((s) => s.problem === problem.name);
      assert.strictEqual(rows.length, configs.length, `${problem.name}: a summary row a config`);
      const labels = rows.map((s) => configs[s.config].label);
      const unsolved = rows.filter((s) => s.solved < s.runs).length;

      const time = byId.get(`chart-${p}-time`);
      assert.ok(time, `${problem.name}: time chart`);
      assert.deepStrictEqual(time.labels, labels);
      assert.strictEqual(time.yType, 'logarithmic');
      assert.match(time.yTitle, /time to solve \(s, log scale\)/);
      assert.match(time.xTitle, /configuration/);
      assert.ok(time.yTickLabels >= 2, `${problem.name}: labelled time ticks (${time.yTickLabels})`);
      const boxes = time.datasets.filter((d) => d.type === 'boxplot');
      assert.strictEqual(boxes.length, 1, 'one box dataset');
      assert.strictEqual(boxes[0].points, configs.length, 'a box per config');
      const marks = time.datasets.find((d) => /^unsolved/.test(d.label));
      assert.ok(marks, 'unsolved dataset');
      assert.strictEqual(marks.points, unsolved, `${problem.name}: configs with unsolved runs`);
      assert.ok(time.datasets.some((d) => /^time limit/.test(d.label)), 'time limit line');
      assert.strictEqual(time.datasets.length, 3);
      // The legend: each family present (the boxes' colours), then the limit and the marks.
      const familyNames = familyLabels.filter((f, i) => families.has(familyKeys[i]));
      assert.deepStrictEqual(time.legend, [...familyNames, ...time.datasets.slice(1).map((d) => d.label)]);

      const solved = byId.get(`chart-${p}-solved`);
      assert.strictEqual(solved.type, 'bar');
      assert.strictEqual(solved.datasets.length, 1);
      assert.strictEqual(solved.datasets[0].points, configs.length);
      assert.deepStrictEqual(solved.legend, familyNames);
      assert.match(solved.yTitle, /runs solved \(%\)/);

      const length = byId.get(`chart-${p}-length`);
      assert.strictEqual(length.datasets.length, 1);
      const withPaths = rows.filter((s) => s.solved > 0).length;
      assert.strictEqual(length.datasets[0].points, withPaths,
        `${problem.name}: a length box per config with a solved run`);
      assert.match(length.yTitle, /path length/);
      for (const c of [time, solved, length])
        assert.ok(c.drawn > 5000, `${c.id}: drew ${c.drawn} pixels`);
    });
    await page.screenshot({ path: path.join(out, 'report.png'), fullPage: true });
    await page.close();
    console.log(`browser.report: ${configs.length} configurations (${[...families].join(', ')}) on ` +
      `${nProblems} problems, ${info.instances.length} charts`);
  });
  console.log('browser.report: passed');
})().catch((e) => {
  console.error('browser.report: FAILED: ' + (e.stack || e));
  process.exit(1);
});
