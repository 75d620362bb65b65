#!/usr/bin/env node
// Runs the Khronos glTF validator (npm gltf-validator) over .glb files written by voxprm and
// fails on any error or warning: an independent check of the glTF exporter against the spec.
//
// usage: node gltf_validate.cjs --fixture EXE --voxprm EXE --data DIR --out DIR
// (NODE_PATH must reach gltf-validator). Exit 0 pass, 1 fail, 77 skipped (no validator).
'use strict';
const fs = require('fs');
const path = require('path');

const { arg, run, requireOrSkip } = require('./common.cjs');

const validator = requireOrSkip('gltf validator', 'gltf-validator');
const out = arg('--out');
fs.mkdirSync(out, { recursive: true });

(async () => {
  run(arg('--fixture'), [path.join(out, 'synthetic.html'), path.join(out, 'synthetic.json'), out]);
  const data = arg('--data');
  const files = [path.join(out, 'synthetic.glb'), path.join(out, 'empty.glb')];
  for (const name of ['Easy', 'cubicles']) {
    const glb = path.join(out, `${name}.glb`);
    run(arg('--voxprm'), ['view', path.join(data, `${name}.cfg`), '--path', path.join(data, `${name}.path`), '--glb', glb]);
    files.push(glb);
  }
  let failed = false;
  for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { maxIssues: 50 });
    const { numErrors, numWarnings, numInfos, numHints } = report.issues;
    console.log(`${path.basename(file)}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
    for (const m of report.issues.messages) console.log(`  ${m.severity === 0 ? 'error' : m.severity === 1 ? 'warning' : 'info'} ${m.code} ${m.pointer || ''}: ${m.message}`);
    if (numErrors > 0 || numWarnings > 0) failed = true;
  }
  if (failed) throw new Error('the validator reported errors or warnings');
  console.log('gltf validator: passed');
})().catch((e) => {
  console.error('gltf validator: FAILED: ' + (e.stack || e));
  process.exit(1);
});
