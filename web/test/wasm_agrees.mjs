// The browser runtime and the CLI decide alike: the WebAssembly scheduler (web/dist) drives a transfer of a
// bundle's tiles over every shared trace (scaled to 50 and 200 KB/s) under each policy; the log of what it
// was told (elapsed times and tile durations) is replayed through the same C interface compiled natively
// (scheduler_replay), and every decision and the final report must be identical, to the last digit.
// Usage: node wasm_agrees.mjs SCHEDULER_REPLAY CORE.gltf TRACE...   (KEEP_LOGS=DIR keeps every run's log)
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadSchedulerModule, TexmeshScheduler } from '../src/scheduler.js';
import { TraceLink } from './trace_link.mjs';

const [replay, core, ...traces] = process.argv.slice(2);
if (!replay || !core || traces.length === 0) {
  console.error('usage: node wasm_agrees.mjs SCHEDULER_REPLAY CORE.gltf TRACE...');
  process.exit(2);
}
const here = path.dirname(fileURLToPath(import.meta.url));
const wasm = await loadSchedulerModule({ wasmBinary: fs.readFileSync(path.join(here, '../dist/texmesh_scheduler.wasm')) });
const coreBytes = fs.readFileSync(core);
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'wasm-agrees-'));

function tablesFor(s, level, rd) {
  const r = s.tableRanges(level, rd);
  const whole = fs.readFileSync(path.join(path.dirname(core), r.uri));
  const buf = new Uint8Array(r.byteLength);
  for (const [o, l] of r.ranges) buf.set(whole.subarray(o, o + l), o);
  return buf;
}

// One transfer: the scheduler asks, the trace answers; every 17th request fails halfway (a reset), to
// exercise retries, and a tile still running at its cancelAt is cancelled, as in the page.
let decisionMs = 0; // time inside the WebAssembly scheduler's next()
const sessions = new Map(); // one per policy: the tables it reads differ
function sessionFor(level, policy) {
  if (!sessions.has(policy)) {
    const s = new TexmeshScheduler(wasm, coreBytes, core);
    s.setTables(tablesFor(s, level, policy === 'rd'));
    sessions.set(policy, s);
  }
  return sessions.get(policy);
}

function run(level, policy, link, offset, T0, beta0) {
  const s = sessionFor(level, policy);
  s.start(level, policy, T0, beta0);
  const steps = [], decisions = [];
  let t = 0;
  for (let k = 0; k < 4096; ++k) {
    const asked = performance.now();
    const d = s.next(t);
    decisionMs += performance.now() - asked;
    decisions.push(JSON.stringify(d));
    if (!d) {
      steps.push({ elapsed: t, actual: 0 });
      break;
    }
    // As the page's transport does: a tile still running at its cancelAt is aborted there.
    let actual = link.transferSeconds(offset + t, d.bytes);
    let failed = k % 17 === 16 ? 'reset' : null;
    if (failed) actual /= 2;
    if (d.cancelAt !== null && t + actual > d.cancelAt) {
      actual = Math.max(0, d.cancelAt - t);
      failed = 'cancelled at the deadline';
    }
    steps.push(failed ? { elapsed: t, actual, failed } : { elapsed: t, actual });
    if (failed) s.failed(actual, failed);
    else s.completed(actual);
    t += actual;
  }
  const report = JSON.stringify(s.report(T0));
  return { log: { level, policy, T0, beta0, steps }, decisions, report };
}

let runs = 0, failures = 0, decisionsChecked = 0;
for (const trace of traces) {
  for (const mean of [50000, 200000]) {
    const link = TraceLink.load(trace, mean);
    for (const policy of ['rd', 'deadline', 'paper']) {
      const offset = (runs * 37.3) % link.period();
      const got = run(2, policy, link, offset, 10, mean * 0.8);
      const logFile = path.join(tmp, `log-${runs}.json`);
      fs.writeFileSync(logFile, JSON.stringify(got.log));
      if (process.env.KEEP_LOGS) fs.copyFileSync(logFile, path.join(process.env.KEEP_LOGS, `${path.basename(trace)}-${mean}-${policy}.json`));
      const lines = execFileSync(replay, [core, logFile], { encoding: 'utf8', maxBuffer: 1 << 26 }).trim().split('\n');
      const native = lines.slice(0, -1).map((l) => JSON.stringify(JSON.parse(l)));
      const nativeReport = JSON.stringify(JSON.parse(lines[lines.length - 1]));
      const wasmDecisions = got.decisions.map((d) => JSON.stringify(JSON.parse(d)));
      const same = native.length === wasmDecisions.length && native.every((d, i) => d === wasmDecisions[i]) && nativeReport === JSON.stringify(JSON.parse(got.report));
      if (!same) {
        const i = native.findIndex((d, k) => d !== wasmDecisions[k]);
        console.log(`DIFFER ${path.basename(trace)} ${mean} ${policy}: decision ${i}\n  wasm   ${wasmDecisions[i]}\n  native ${native[i]}`);
        ++failures;
      }
      decisionsChecked += wasmDecisions.length;
      ++runs;
    }
  }
}
for (const s of sessions.values()) s.dispose();
fs.rmSync(tmp, { recursive: true, force: true });
console.log(`${runs} transfers, ${decisionsChecked} decisions (${((decisionMs * 1000) / decisionsChecked).toFixed(1)} us each in WebAssembly, JSON included): ${failures ? failures + ' differ' : 'WebAssembly and native identical'}`);
process.exit(failures ? 1 : 0);
