// Validates a glTF or GLB file with the Khronos glTF validator and prints its report as JSON
// (issues.numErrors, issues.numWarnings, issues.messages, info) on stdout. Used by
// tests/e2e/test_export.py; exits 2 when the file cannot be read or the validator fails.
//
//   node tests/node/validate_gltf.js FILE.glb
"use strict";

const fs = require("fs");
const path = require("path");
const validator = require("gltf-validator");

async function main() {
  const file = process.argv[2];
  if (!file) {
    console.error("usage: node validate_gltf.js FILE.glb");
    process.exit(2);
  }
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0, // all of them
    // The GLB holds everything; an external resource is a finding, not something to load.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}`)),
  });
  process.stdout.write(JSON.stringify(report) + "\n");
}

main().catch((e) => {
  console.error(`validate_gltf.js: ${e && e.stack ? e.stack : e}`);
  process.exit(2);
});
