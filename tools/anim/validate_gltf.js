// Runs the Khronos glTF validator (npm package gltf-validator) on one .gltf/.glb file and
// prints its counts; exit 0 only with 0 errors and 0 warnings, 77 when the validator is
// not installed (ctest skips), 1 otherwise. Usage: node validate_gltf.js FILE [MODULE_DIR]
'use strict';
const fs = require('fs');
const path = require('path');
let validator;
try {
  validator = require(process.argv[3] ? path.resolve(process.argv[3], 'gltf-validator') : 'gltf-validator');
} catch (e) {
  console.log('gltf-validator not installed: ' + e.message);
  process.exit(77);
}
const file = process.argv[2];
const data = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(data, {uri: path.basename(file), maxIssues: 100000})
    .then((report) => {
      const i = report.issues;
      console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
                  `${i.numHints} hints (gltf-validator ${report.validatorVersion})`);
      let shown = 0;
      for (const m of i.messages)
        if (m.severity <= 1 && shown++ < 20)
          console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code}: ${m.message} (${m.pointer || ''})`);
      process.exit(i.numErrors === 0 && i.numWarnings === 0 ? 0 : 1);
    })
    .catch((e) => {
      console.log('validator failed: ' + e);
      process.exit(1);
    });
