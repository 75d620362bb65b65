#!/usr/bin/env node
// Renders a voxprm viewer page to a PNG with headless chromium (the same set-up as the browser
// test): used for the pictures in docs/.
//
// usage: node web/screenshot.cjs PAGE.html OUT.png [--time U] [--size WxH] [--hide-panel]
//        [--show LAYER,...] [--hide LAYER,...] [--zoom F] [--chromium /usr/bin/chromium]
// playwright-core comes from NODE_PATH (e.g. <build>/src/voxprm/scene/web/node_modules).
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { pathToFileURL } = require('url');
const { chromium } = require('playwright-core');

const [page_, out] = process.argv.slice(2).filter((a, i, all) => !a.startsWith('--') && !(all[i - 1] || '').match(/^--(time|size|show|hide|zoom|chromium)$/));
const opt = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i < 0 ? fallback : process.argv[i + 1];
};
if (!page_ || !out) {
  console.error('usage: node web/screenshot.cjs PAGE.html OUT.png [--time U] [--size WxH] [--hide-panel]');
  process.exit(2);
}
const [width, height] = opt('--size', '900x560').split('x').map(Number);
const list = (name) => (opt(name, '') || '').split(',').filter(Boolean);

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'voxprm-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: opt('--chromium', '/usr/bin/chromium'),
    headless: true,
    viewport: { width, height },
    deviceScaleFactor: 1,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    const page = await context.newPage();
    await page.goto(pathToFileURL(path.resolve(page_)).href);
    await page.waitForFunction(() => window.voxprmViewer !== undefined, null, { timeout: 30000 });
    const error = await page.evaluate(() => (voxprmViewer.ready ? null : voxprmViewer.error));
    if (error) throw new Error(error);
    if (process.argv.includes('--hide-panel')) await page.keyboard.press('h');
    await page.evaluate(
      ([u, show, hide, zoom]) => {
        for (const n of show) voxprmViewer.setVisible(n, true);
        for (const n of hide) voxprmViewer.setVisible(n, false);
        voxprmViewer.zoom(zoom);
        voxprmViewer.setTime(u);
      },
      [Number(opt('--time', '0.5')), list('--show'), list('--hide'), Number(opt('--zoom', '1'))],
    );
    await page.screenshot({ path: out });
    console.log(`wrote ${out} (${width}x${height})`);
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
})().catch((e) => {
  console.error('screenshot: ' + (e.stack || e));
  process.exit(1);
});
