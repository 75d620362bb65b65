#!/usr/bin/env node
// Browser test of voxprm's HTML viewer (ctest label "browser"). Debian's chromium, headless,
// driven by playwright-core, loads two pages written by voxprm itself:
//  - a synthetic scene from voxprm_scene_fixture (every kind of object, expected counts in a
//    JSON file written by the same program from the Scene it exported);
//  - the bundled OMPL.app Easy problem with its stored path, from `voxprm view`.
// For each page it checks: the viewer started (WebGL works), the objects and their counts, that
// two screenshots at different animation times differ where the robot is and (almost) nowhere
// else, that the robot is drawn in its colour, that the UI toggles and the play button work, and
// that the page requested nothing but itself.
//
// usage: node viewer_test.cjs --chromium EXE --voxprm EXE --fixture EXE --data DIR --out DIR
// (NODE_PATH must reach playwright-core). Exit 0 pass, 1 fail, 77 skipped (no chromium).
'use strict';
const assert = require('assert');
const fs = require('fs');
const path = require('path');
const zlib = require('zlib');
const { pathToFileURL } = require('url');

const { arg, run, chromiumOrSkip, withHeadless, watchedPage, waitInPage } = require('./common.cjs');

const chromiumPath = arg('--chromium');
const voxprm = arg('--voxprm');
const fixture = arg('--fixture');
const data = arg('--data');
const out = arg('--out');
const chromium = chromiumOrSkip('browser.viewer', chromiumPath);
fs.mkdirSync(out, { recursive: true });

// ---- A minimal PNG decoder (8-bit RGB / RGBA, non-interlaced: what chromium writes). ----
function decodePng(buf) {
  assert.strictEqual(buf.subarray(0, 8).toString('hex'), '89504e470d0a1a0a', 'PNG signature');
  let at = 8, width = 0, height = 0, type = 0;
  const idat = [];
  while (at < buf.length) {
    const len = buf.readUInt32BE(at);
    const kind = buf.toString('latin1', at + 4, at + 8);
    const body = buf.subarray(at + 8, at + 8 + len);
    if (kind === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      assert.strictEqual(body[8], 8, 'bit depth 8');
      type = body[9];
      assert.ok(type === 2 || type === 6, 'RGB or RGBA');
      assert.strictEqual(body[12], 0, 'not interlaced');
    } else if (kind === 'IDAT') idat.push(body);
    at += 12 + len;
  }
  const bpp = type === 6 ? 4 : 3;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const px = Buffer.alloc(width * height * bpp);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const row = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? px[y * stride + x - bpp] : 0;
      const b = y > 0 ? px[(y - 1) * stride + x] : 0;
      const c = x >= bpp && y > 0 ? px[(y - 1) * stride + x - bpp] : 0;
      let v = row[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      px[y * stride + x] = v & 255;
    }
  }
  return { width, height, at: (x, y) => px.subarray((y * width + x) * bpp, (y * width + x) * bpp + 3) };
}

const inside = (r, x, y, pad = 0) => x >= r.x0 - pad && x <= r.x1 + pad && y >= r.y0 - pad && y <= r.y1 + pad;

/// Pixels that differ (any channel by more than 24) inside / outside the given boxes, ignoring
/// the control panel.
function diffPixels(a, b, boxes, panel) {
  let within = 0, elsewhere = 0;
  for (let y = 0; y < a.height; ++y)
    for (let x = 0; x < a.width; ++x) {
      if (inside(panel, x, y, 2)) continue;
      const p = a.at(x, y), q = b.at(x, y);
      if (Math.abs(p[0] - q[0]) + Math.abs(p[1] - q[1]) + Math.abs(p[2] - q[2]) <= 24) continue;
      if (boxes.some((r) => inside(r, x, y, 3))) ++within;
      else ++elsewhere;
    }
  return { within, elsewhere };
}

/// Pixels in the box whose colour is the robot's orange (red high, blue low), at any shading.
function orangePixels(img, box) {
  let n = 0;
  for (let y = Math.max(0, Math.floor(box.y0)); y <= Math.min(img.height - 1, box.y1); ++y)
    for (let x = Math.max(0, Math.floor(box.x0)); x <= Math.min(img.width - 1, box.x1); ++x) {
      const [r, g, b] = img.at(x, y);
      if (r > 120 && r > g + 25 && g > b + 25) ++n;
    }
  return n;
}

async function checkPage(context, file, expect, name) {
  const url = pathToFileURL(file).href;
  const { page, requests, errors } = await watchedPage(context, ['error']);
  await page.goto(url);
  await waitInPage(page, () => window.voxprmViewer !== undefined, 30000, `${name}: viewer start`);
  const info = await page.evaluate(() => ({
    ready: voxprmViewer.ready,
    error: voxprmViewer.error,
    objectCount: voxprmViewer.objectCount,
    objects: voxprmViewer.objects,
  }));
  assert.strictEqual(info.ready, true, `${name}: viewer not ready: ${info.error}`);
  assert.strictEqual(info.objectCount, expect.objectCount, `${name}: object count`);
  assert.deepStrictEqual(info.objects, expect.objects, `${name}: objects`);
  for (const hidden of expect.hidden || [])
    assert.strictEqual(await page.evaluate((n) => voxprmViewer.visible(n), hidden), false, `${name}: ${hidden} starts hidden`);

  const panel = await page.evaluate(() => {
    const r = document.getElementById('voxprm-panel').getBoundingClientRect();
    return { x0: r.left, y0: r.top, x1: r.right, y1: r.bottom };
  });
  const shot = async (u, tag) => {
    const box = await page.evaluate((t) => {
      voxprmViewer.setTime(t);
      return voxprmViewer.robotScreenBox();
    }, u);
    const png = await page.screenshot({ path: path.join(out, `${name}-${tag}.png`) });
    return { box, img: decodePng(png) };
  };
  const a = await shot(0.15, 'early');
  const b = await shot(0.85, 'late');
  const area = (r) => (r.x1 - r.x0) * (r.y1 - r.y0);
  assert.ok(area(a.box) > 100 && area(b.box) > 100, `${name}: robot too small on screen`);
  assert.ok(!inside(panel, (a.box.x0 + a.box.x1) / 2, (a.box.y0 + a.box.y1) / 2), `${name}: robot hidden by the panel`);
  // The robot is drawn where robotScreenBox says: with the world hidden (it may stand in front),
  // the robot's orange fills part of its box at both times.
  await page.evaluate(() => voxprmViewer.setVisible('world', false));
  const bareA = await shot(0.15, 'early-no-world');
  const bareB = await shot(0.85, 'late-no-world');
  await page.evaluate(() => voxprmViewer.setVisible('world', true));
  const orangeA = orangePixels(bareA.img, bareA.box), orangeB = orangePixels(bareB.img, bareB.box);
  assert.ok(orangeA > Math.max(100, 0.03 * area(a.box)) && orangeB > Math.max(100, 0.03 * area(b.box)), `${name}: robot colour not found (${orangeA}, ${orangeB} pixels)`);
  const d = diffPixels(a.img, b.img, [a.box, b.box], panel);
  console.log(`${name}: robot boxes ${JSON.stringify(a.box)} -> ${JSON.stringify(b.box)}; ` +
    `orange ${orangeA}/${orangeB}; differing pixels ${d.within} at the robot, ${d.elsewhere} elsewhere`);
  assert.ok(d.within > Math.max(200, 0.5 * Math.min(orangeA, orangeB)), `${name}: screenshots do not differ where the robot is`);
  assert.ok(d.elsewhere < 0.02 * d.within, `${name}: screenshots differ away from the robot`);

  // The world toggle (through the UI) changes the picture; the play button advances time.
  await page.click('input[data-layer="world"]');
  assert.strictEqual(await page.evaluate(() => voxprmViewer.visible('world')), false, `${name}: world toggle`);
  const noWorld = decodePng(await page.screenshot());
  const w = diffPixels(b.img, noWorld, [], { x0: -1, y0: -1, x1: -1, y1: -1 });
  assert.ok(w.elsewhere > 1000, `${name}: hiding the world changed only ${w.elsewhere} pixels`);
  await page.click('input[data-layer="world"]');
  // Every point and line set that starts visible is drawn: hiding it changes the picture.
  for (const o of expect.objects.filter((x) => x.kind === 'points' || x.kind === 'lines')) {
    if ((expect.hidden || []).includes(o.name)) continue;
    const before = decodePng(await page.screenshot());
    await page.evaluate((n) => voxprmViewer.setVisible(n, false), o.name);
    const after = decodePng(await page.screenshot());
    await page.evaluate((n) => voxprmViewer.setVisible(n, true), o.name);
    const changed = diffPixels(before, after, [], panel).elsewhere;
    console.log(`${name}: hiding ${o.name} changed ${changed} pixels`);
    assert.ok(changed > 3 * o.count, `${name}: ${o.name} is not drawn (${changed} pixels changed)`);
  }
  await page.evaluate(() => voxprmViewer.setTime(0));
  await page.click('#voxprm-play');
  await waitInPage(page, () => voxprmViewer.playing() && voxprmViewer.time() > 0.01, 20000, `${name}: play`);
  await page.click('#voxprm-play');
  assert.strictEqual(await page.evaluate(() => voxprmViewer.playing()), false, `${name}: pause`);

  assert.deepStrictEqual(errors, [], `${name}: errors in the page`);
  assert.deepStrictEqual(requests, [url], `${name}: the page made requests besides itself`);
  await page.close();
}

// Polls a predicate with page.evaluate. Not page.waitForFunction: that re-runs its predicate
// through eval() from requestAnimationFrame, which the viewer's Content-Security-Policy (no
// 'unsafe-eval') refuses whenever the predicate is not already true at the first call, so it
// passed or failed with the machine's speed.
(async () => {
  const synthetic = path.join(out, 'synthetic.html');
  const syntheticExpect = path.join(out, 'synthetic.json');
  run(fixture, [synthetic, syntheticExpect]);
  const easy = path.join(out, 'easy.html');
  run(voxprm, ['view', path.join(data, 'Easy.cfg'), '--path', path.join(data, 'Easy.path'), '--html', easy]);
  // Easy: 176 triangles in Easy_env.dae of which 2 have zero area; 56 in the robot; 40 states.
  const easyExpect = {
    objectCount: 6,
    objects: [
      { name: 'world', kind: 'mesh', count: 174 },
      { name: 'robot', kind: 'mesh', count: 56 },
      { name: 'start', kind: 'pose', count: 1 },
      { name: 'goal', kind: 'pose', count: 1 },
      { name: 'ghosts', kind: 'poses', count: 10 },
      { name: 'path', kind: 'line', count: 40 },
    ],
    hidden: ['ghosts'],
  };

  await withHeadless(chromium, chromiumPath, { width: 900, height: 600 },
    ['--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'], async (context) => {
      await checkPage(context, synthetic, JSON.parse(fs.readFileSync(syntheticExpect, 'utf8')), 'synthetic');
      await checkPage(context, easy, easyExpect, 'easy');
    });
  console.log('browser.viewer: passed');
})().catch((e) => {
  console.error('browser.viewer: FAILED: ' + (e.stack || e));
  process.exit(1);
});
