// node validate-gltf.js FILE...: runs the Khronos glTF validator (npm's gltf-validator) on each
// FILE (.glb or .gltf) and prints its issue counts and every message. Exits 1 if any file has
// an error or a warning, or cannot be read; 0 otherwise. Infos and hints are printed only.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function check(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} (the file must be self-contained)`)),
  });
  const n = report.issues;
  console.log(`${file}: ${n.numErrors} errors, ${n.numWarnings} warnings, ${n.numInfos} infos, ${n.numHints} hints`);
  for (const m of n.messages) console.log(`  [${['error', 'warning', 'info', 'hint'][m.severity]}] ${m.code} ${m.pointer || ''}: ${m.message}`);
  return n.numErrors === 0 && n.numWarnings === 0;
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node validate-gltf.js FILE...');
    process.exit(2);
  }
  let ok = true;
  for (const f of files) {
    try {
      ok = (await check(f)) && ok;
    } catch (e) {
      console.log(`${f}: ${e.message || e}`);
      ok = false;
    }
  }
  process.exit(ok ? 0 : 1);
})();
