// Runs the Khronos glTF-Validator over .gltf/.glb files (external resources read from disk).
// Prints one line per file; exits 1 when any file has an error or a warning (but those named by
// --allow-warning, which are still printed), 2 on usage errors.
// Usage: node validate.mjs [--json] [--allow-warning CODE]... FILE...
import fs from 'node:fs';
import path from 'node:path';
import validator from 'gltf-validator';

const args = process.argv.slice(2);
const json = args.includes('--json');
const allowed = new Set();
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--allow-warning' && i + 1 < args.length) allowed.add(args[++i]);
  else if (!args[i].startsWith('--')) files.push(args[i]);
}
if (files.length === 0) {
  console.error('usage: node validate.mjs [--json] [--allow-warning CODE]... FILE...');
  process.exit(2);
}

let failed = false;
const reports = [];
for (const file of files) {
  const data = new Uint8Array(fs.readFileSync(file));
  const dir = path.dirname(file);
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const target = path.resolve(dir, decodeURIComponent(uri));
        fs.readFile(target, (err, bytes) => (err ? reject(err.toString()) : resolve(new Uint8Array(bytes))));
      }),
  });
  const { numErrors, numWarnings, numInfos, numHints } = report.issues;
  const counted = report.issues.messages.filter((m) => m.severity === 1 && !allowed.has(m.code)).length;
  if (numErrors > 0 || counted > 0) failed = true;
  reports.push({ file, numErrors, numWarnings, numInfos, numHints, messages: report.issues.messages });
  if (!json) {
    console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
    for (const m of report.issues.messages)
      console.log(`  [${['error', 'warning', 'info', 'hint'][m.severity]}] ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  }
}
if (json) console.log(JSON.stringify(reports, null, 2));
process.exit(failed ? 1 : 0);
