// Validates binary glTF files with the Khronos glTF-Validator (npm's gltf-validator) and prints,
// per file, its counts of errors, warnings, infos and hints and the messages of the first two
// kinds, as one JSON array. Usage: node validate_gltf.js FILE.glb...
'use strict';
const fs = require('fs');
const validator = require('gltf-validator');

(async () => {
  const results = [];
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)));
    const issues = report.issues;
    results.push({
      file,
      errors: issues.numErrors,
      warnings: issues.numWarnings,
      infos: issues.numInfos,
      hints: issues.numHints,
      messages: issues.messages.filter((m) => m.severity <= 1)
          .map((m) => `${m.code} ${m.pointer || ''}: ${m.message}`),
      primitives: report.info ? report.info.totalVertexCount : null,
    });
  }
  console.log(JSON.stringify(results));
})().catch((e) => {
  console.error(`validate_gltf: ${e.message || e}`);
  process.exit(1);
});
