// node validate_glb.js FILE.glb...: validates each file with the Khronos glTF
// validator (npm gltf-validator, installed here by `npm ci`), prints one line
// per file with its error, warning, info and hint counts and every error's
// code and message, and exits 1 when any file has an error or cannot be read.
'use strict';
const fs = require('fs');
const validator = require('gltf-validator');

async function validate(path) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(path)), {
    uri: path,
    maxIssues: 0,
    externalResourceFunction: () => Promise.reject(new Error('no external resources')),
  });
  const i = report.issues;
  console.log(`${path}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  for (const m of i.messages) {
    if (m.severity === 0) console.log(`  error ${m.code} at ${m.pointer || ''}: ${m.message}`);
  }
  return i.numErrors;
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node validate_glb.js FILE.glb...');
    process.exit(2);
  }
  let errors = 0;
  for (const f of files) {
    try {
      errors += await validate(f);
    } catch (e) {
      console.log(`${f}: cannot validate: ${e.message}`);
      errors += 1;
    }
  }
  process.exit(errors > 0 ? 1 : 0);
})();
