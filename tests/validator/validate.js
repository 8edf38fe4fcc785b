#!/usr/bin/env node
// Runs the Khronos glTF-Validator on one .glb or .gltf file (external buffers are loaded from
// beside it) and prints one summary line, then each error and warning on a line of its own:
//
//   errors 0 warnings 0 infos 0 hints 0
//   error ACCESSOR_MIN_MISMATCH /accessors/0/min/1: ...
//
// Exit status: the number of errors plus warnings (capped at 100); 101 when the file could
// not be validated at all (unreadable, not glTF, the validator package missing).
'use strict';

const fs = require('fs');
const path = require('path');

const kCannotValidate = 101;
const kMaxCountStatus = 100;

function fail(message) {
  console.error('validate.js: ' + message);
  process.exit(kCannotValidate);
}

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  fail('the gltf-validator package is not installed (run scripts/setup): ' + e.message);
}

const file = process.argv[2];
if (!file || process.argv.length > 3) fail('usage: node validate.js FILE.glb|FILE.gltf');

let bytes;
try {
  bytes = fs.readFileSync(file);
} catch (e) {
  fail('cannot read ' + file + ': ' + e.message);
}

const severityName = ['error', 'warning', 'info', 'hint'];

validator
  .validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 0,
    writeTimestamp: false,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const resource = path.resolve(path.dirname(file), decodeURIComponent(uri));
        fs.readFile(resource, (err, data) => (err ? reject(err.toString()) : resolve(data)));
      }),
  })
  .then((report) => {
    const issues = report.issues;
    console.log(
      `errors ${issues.numErrors} warnings ${issues.numWarnings} ` +
        `infos ${issues.numInfos} hints ${issues.numHints}`
    );
    for (const m of issues.messages) {
      if (m.severity > 1) continue;
      console.log(`${severityName[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
    process.exit(Math.min(issues.numErrors + issues.numWarnings, kMaxCountStatus));
  })
  .catch((error) => fail('validation did not run: ' + error));
