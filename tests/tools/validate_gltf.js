// Validates .glb / .gltf files with the Khronos glTF-Validator (npm "gltf-validator", installed
// by scripts/setup into .tools/); prints each file's counts and every error, exits 1 when any
// file has errors, 2 when the validator itself cannot run.
//   NODE_PATH=.tools/node_modules node tests/tools/validate_gltf.js FILE...
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed (scripts/setup installs it into .tools/): ' + e.message);
  process.exit(2);
}

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const folder = path.dirname(file);
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      try {
        resolve(new Uint8Array(fs.readFileSync(path.resolve(folder, decodeURIComponent(uri)))));
      } catch (e) {
        reject(e.toString());
      }
    }),
  });
  const issues = report.issues;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos`);
  for (const m of issues.messages) {
    if (m.severity <= 1) console.log(`  ${m.severity === 0 ? "error" : "warning"} ${m.code} at ${m.pointer}: ${m.message}`);
  }
  return issues.numErrors;
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: validate_gltf.js FILE...');
    process.exit(2);
  }
  let failed = 0;
  for (const file of files) failed += (await validate(file)) > 0 ? 1 : 0;
  process.exit(failed > 0 ? 1 : 0);
})().catch((e) => {
  console.error(e);
  process.exit(2);
});
