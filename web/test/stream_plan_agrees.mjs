// The browser runtime reads the progressive stream as the spec says: for a bundle with one, the plan the
// WebAssembly side hands the page (tm_stream_plan) and the page's own assembly (progressive_reader.js)
// give, for every tile at every step, the very bytes the independent reader (tests/js/texmesh_reader.mjs)
// makes of the stream file; the plan's steps fill the file after its header; and the report of a read
// cut after its first steps (tm_stream_report) counts those steps and their tiles.
// Usage: node stream_plan_agrees.mjs CORE (a .gltf or .glb with progressive tiles)
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadSchedulerModule, TexmeshScheduler } from '../src/scheduler.js';
import { progressiveTileJpeg } from '../src/progressive_reader.js';
import { readBundle, readStreamTiles, readTables } from '../../tests/js/texmesh_reader.mjs';

const [core] = process.argv.slice(2);
if (!core) {
  console.error('usage: node stream_plan_agrees.mjs CORE');
  process.exit(2);
}
const here = path.dirname(fileURLToPath(import.meta.url));
const wasm = await loadSchedulerModule({ wasmBinary: fs.readFileSync(path.join(here, '../dist/texmesh_scheduler.wasm')) });
let failures = 0;
const expect = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
};

const s = new TexmeshScheduler(wasm, new Uint8Array(fs.readFileSync(core)), core);
const bundle = readBundle(core);
const ext = bundle.json.extensions.TEXMESH_adaptive_streaming;
const level = ext.levels.length - 1;
const want = s.tableRanges(level, true, true);
const whole = fs.readFileSync(path.join(path.dirname(core), want.uri));
const buffer = new Uint8Array(want.byteLength);
let fetched = 0;
for (const [offset, length] of want.ranges) buffer.set(whole.subarray(offset, offset + length), offset), (fetched += length);
expect(fetched < want.byteLength, `the stream's reader fetches ${fetched} of the tables' ${want.byteLength} bytes`);
s.setTables(buffer);
const plan = s.streamPlan();
expect(plan && plan.length === ext.textures.length, `a stream plan for each of the ${ext.textures.length} texture(s)`);

for (const [t, texture] of (plan ?? []).entries()) {
  const file = new Uint8Array(fs.readFileSync(path.join(path.dirname(core), texture.uri)));
  const header = file.subarray(0, texture.headerLength);
  const independent = readStreamTiles(bundle, ext.textures[t], readTables(bundle, ext.textures[t]));
  // Every tile after every one of its steps, as the page assembles it, against the reader's final tiles
  // (at the tile's last step) and, on the way, against the file's layout.
  const scans = texture.rects.map(() => []);
  let at = texture.headerLength, mismatched = 0, laidOut = true;
  for (const [tile, after, offset, bytes] of texture.steps) {
    laidOut &&= offset === at;
    let cut = offset;
    for (let k = scans[tile].length; k < after; ++k) {
      const size = texture.scanSizes[tile][k];
      scans[tile].push(file.subarray(cut, cut + size));
      cut += size;
    }
    laidOut &&= cut === offset + bytes;
    at = offset + bytes;
  }
  expect(laidOut && at === file.length, `texture ${t}: the plan's steps lie one after another from the header to the file's end (${at} of ${file.length} bytes)`);
  for (const [tile, tileScans] of scans.entries()) {
    if (tileScans.length === 0) {
      if (independent.jpegs[tile] !== null) ++mismatched;
      continue;
    }
    const mine = progressiveTileJpeg(header, texture.strips[texture.tileStrips[tile]], tileScans);
    if (!independent.jpegs[tile] || Buffer.compare(Buffer.from(mine), independent.jpegs[tile]) !== 0) ++mismatched;
  }
  expect(mismatched === 0, `texture ${t}: every tile the page assembles is the independent reader's, byte for byte (${mismatched} differ)`);

  // The report of a read cut after its first third of steps.
  const n = Math.max(1, Math.floor(texture.steps.length / 3));
  const events = texture.steps.slice(0, n).map(([tile, after, , bytes], i) => ({ texture: t, tile, scans: after, bytes, start: i * 0.01, est: 0.01, act: 0.01 }));
  events.push({ texture: t, tile: texture.steps[n][0], bytes: 100, start: n * 0.01, est: 0.01, act: 0.005, fault: 'cancelled at the deadline', cancelled: true });
  const report = s.streamReport(level, 10, 1e5, events);
  const tiles = new Set(events.filter((e) => !e.fault).map((e) => e.tile)).size;
  const bytes = events.filter((e) => !e.fault).reduce((sum, e) => sum + e.bytes, 0);
  expect(report.streamSteps === n && report.streamStepCount === texture.steps.length, `texture ${t}: the report counts ${report.streamSteps} of ${report.streamStepCount} steps (${n} came)`);
  expect(report.delivered === tiles && report.bytes === bytes && report.cancelled === 1, `texture ${t}: ${report.delivered} tiles delivered (${tiles}), ${report.bytes} bytes (${bytes}), one cut request`);
}
s.dispose();
process.exit(failures ? 1 : 0);
