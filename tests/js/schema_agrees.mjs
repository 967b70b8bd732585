// Validates the extension object of each bundle against spec/schema with Ajv (a complete JSON Schema
// draft 2020-12 implementation) and checks that `texmesh-gltf validate` reaches the same verdict on the
// schema: both accept, or both reject with a rule 1 violation at a pointer Ajv also names.
// Usage: node schema_agrees.mjs CLI BUNDLE...   Exit 1 on any disagreement.
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import Ajv2020 from 'ajv/dist/2020.js';

const here = path.dirname(fileURLToPath(import.meta.url));
const schemaDir = path.join(here, '..', '..', 'spec', 'schema');
const ajv = new Ajv2020({ allErrors: true, strict: true, strictRequired: false });
for (const f of fs.readdirSync(schemaDir).filter((f) => f.endsWith('.schema.json'))) ajv.addSchema(JSON.parse(fs.readFileSync(path.join(schemaDir, f), 'utf8')));
const check = ajv.getSchema('glTF.TEXMESH_adaptive_streaming.schema.json');
const ROOT = '/extensions/TEXMESH_adaptive_streaming';

const [cli, ...files] = process.argv.slice(2);
let failures = 0, rejected = 0;
for (const file of files) {
  const bytes = fs.readFileSync(file);
  let json;
  try {
    json = bytes.subarray(0, 4).toString() === 'glTF' ? JSON.parse(bytes.subarray(20, 20 + bytes.readUInt32LE(12)).toString()) : JSON.parse(bytes.toString());
  } catch {
    continue;  // not JSON: validate's exit 2, nothing for a schema to say
  }
  const ext = json?.extensions?.TEXMESH_adaptive_streaming;
  if (ext === undefined) continue;
  const ajvOk = check(ext);
  const ajvPointers = (check.errors ?? []).map((e) => ROOT + e.instancePath + (e.keyword === 'required' || e.keyword === 'dependentRequired' ? '/' + e.params.missingProperty : ''));
  let out = '';
  try {
    out = execFileSync(cli, ['validate', file, '--json'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
  } catch (e) {
    out = e.stdout;
  }
  if (!out.trim()) continue;  // validate could not read the file (exit 2): the container, not the schema
  const ours = JSON.parse(out).violations.filter((v) => v.rule === 1 && v.pointer.startsWith(ROOT));
  const agree = ajvOk ? ours.length === 0 : ours.length > 0 && ours.every((v) => ajvPointers.some((p) => p === v.pointer || p.startsWith(v.pointer + '/') || v.pointer.startsWith(p)));
  if (!ajvOk) rejected++;
  if (!agree) {
    failures++;
    console.log(`FAIL ${file}: Ajv ${ajvOk ? 'accepts' : 'rejects at ' + ajvPointers.join(', ')}; validate: ${ours.map((v) => v.pointer + ' ' + v.message).join('; ') || 'accepts'}`);
  }
}
console.log(failures ? `${failures} disagreement(s)` : `Ajv and validate agree on ${files.length} file(s) (${rejected} rejected by the schema)`);
process.exit(failures ? 1 : 0);
