// The browser runtime in a real browser over a paced link: Debian's Chromium (playwright-core, WebGL on
// SwiftShader) opens web/viewer on a bundle served by tests/scripts/paced_server.py, which follows a
// bandwidth trace (the page's own scripts unpaced, as if cached). Per run it checks:
//  - at the first frame only the core's files have been fetched;
//  - the texture phase ends by the deadline (the report's finish, on the page's clock from the load's start);
//  - no page or WebGL errors; the texture and geometry counts of renderer.info stay constant once tiles land;
//  - tiles arrived and the texture changed;
// and over all runs, the overrun's 95th percentile is at most 1% of the limit. One run also takes
// screenshots at 1, 2, 4 and 8 s and requires them to come ever closer to the final frame, and (given
// --cli) requires the final frame to match, from the same view, a render of what the CLI receives when
// it fetches the same tiles (`stream --tiles-from` the page's report).
// Usage: node browser_stream.mjs BUNDLE_DIR CORE_NAME TRACE... --out DIR [--limit S] [--rates 50000,200000] [--cli TEXMESH_GLTF]
//        [--policy P] [--expect-policy P] (the policy the reports must name: the progressive stream where the bundle has one)
// Runs alternate between a host that honours Range and one that ignores it (as python3 -m http.server).
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchChromium } from '../../tests/js/browser.mjs';
import { parseContainer } from '../../tests/js/texmesh_reader.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '../..');
const args = process.argv.slice(2);
const option = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const positional = args.filter((a, i) => !a.startsWith('--') && !args[i - 1]?.startsWith('--'));
const [bundleDir, coreName, ...traces] = positional;
const out = option('--out', fs.mkdtempSync(path.join(os.tmpdir(), 'browser-stream-')));
const limit = Number(option('--limit', '10'));
const rates = option('--rates', '50000,200000').split(',').map(Number);
const cli = option('--cli', null);
const policy = option('--policy', null); // the viewer's own default when absent
const expectPolicy = option('--expect-policy', null);
if (!bundleDir || !coreName || traces.length === 0) {
  console.error('usage: node browser_stream.mjs BUNDLE_DIR CORE_NAME TRACE... --out DIR [--limit S] [--rates A,B]');
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });

// The served root: the bundle, the runtime and three.js, copied (the server refuses links out of its root).
const root = fs.mkdtempSync(path.join(os.tmpdir(), 'texmesh-site-'));
fs.cpSync(bundleDir, path.join(root, 'bundle'), { recursive: true });
for (const dir of ['src', 'dist', 'viewer']) fs.cpSync(path.join(repo, 'web', dir), path.join(root, 'web', dir), { recursive: true });
const three = path.join(repo, 'web/node_modules/three');
for (const dir of ['build', 'examples/jsm/loaders', 'examples/jsm/controls', 'examples/jsm/libs', 'examples/jsm/utils'])
  fs.cpSync(path.join(three, dir), path.join(root, 'three', dir), { recursive: true });
// The files a loader of the core alone fetches.
const coreJson = parseContainer(new Uint8Array(fs.readFileSync(path.join(bundleDir, coreName)))).json;
const coreUris = [coreName, coreJson.buffers[0].uri, ...(coreJson.images ?? []).map((i) => i.uri)].filter(Boolean);
const coreFiles = new Set(coreUris.map((u) => `/bundle/${u}`));

async function startServer(trace, mean, noRange) {
  const portFile = path.join(root, `port-${process.hrtime.bigint()}`);
  const argv = [path.join(repo, 'tests/scripts/paced_server.py'), '--root', root, '--port-file', portFile, '--trace', trace, '--trace-mean', String(mean),
    '--unpaced', '/three/', '--unpaced', '/web/', '--unpaced', '/reference/'];
  if (noRange) argv.push('--no-range');
  const proc = spawn('python3', argv, { stdio: ['ignore', 'inherit', 'inherit'] });
  for (let i = 0; i < 100 && !fs.existsSync(portFile); ++i) await new Promise((r) => setTimeout(r, 50));
  if (!fs.existsSync(portFile)) throw new Error('paced_server did not start');
  return { port: Number(fs.readFileSync(portFile, 'utf8')), stop: () => proc.kill('SIGTERM') };
}

// The canvas's pixels, read in the page (the viewer keeps its drawing buffer).
async function pixels(page) {
  const base64 = await page.evaluate(() => window.texmeshViewer.pixels());
  return Buffer.from(base64, 'base64');
}

function difference(a, b) {
  let sum = 0;
  for (let i = 0; i < a.length; i += 4) for (let c = 0; c < 3; ++c) sum += Math.abs(a[i + c] - b[i + c]);
  return sum / ((a.length / 4) * 3);
}

// The CLI fetches the tiles the page's report lists (`stream --tiles-from`, from the bundle's folder); the
// viewer renders its received.glb, a plain glTF, from the page's view. The two frames must differ by at
// most a little (JPEG re-encoding, filtering), and far less than the page's frames with the model shown
// differed from its final one (`shownGap`, when one was taken).
async function compareWithCli(name, report, view, final, shownGap, port) {
  const reportFile = path.join(out, 'page-report.json');
  fs.writeFileSync(reportFile, JSON.stringify(report));
  fs.mkdirSync(path.join(root, 'reference'), { recursive: true });
  const glb = path.join(root, 'reference', 'received.glb');
  const run = spawnSync(cli, ['-q', 'stream', path.join(bundleDir, coreName), '--tiles-from', reportFile, '--time-limit', '120s', '-o', glb, '--report', path.join(out, 'cli-report.json')], {
    stdio: 'inherit',
  });
  if (run.status !== 0) return fail(name, `stream --tiles-from exited ${run.status}`);
  const arrived = (r) => (r.texture?.tiles ?? []).filter((t) => !t.fault).map((t) => `${t.texture}/${t.tile}@${t.quality}`).join(' ');
  const cliReport = JSON.parse(fs.readFileSync(path.join(out, 'cli-report.json'), 'utf8'));
  if (arrived(cliReport) !== arrived(report)) return fail(name, 'the CLI did not receive the tiles the page received');
  if (cliReport.level.reached !== report.level.reached) return fail(name, `the CLI reached level ${cliReport.level.reached}, the page ${report.level.reached}`);
  const page = await browser.newPage({ viewport: { width: 512, height: 512 } });
  try {
    await page.goto(`http://127.0.0.1:${port}/web/viewer/index.html?bundle=/reference/received.glb&size=512x512&view=${view.join(',')}`);
    await page.waitForFunction(() => window.texmeshViewer.firstFrameAt !== null || window.texmeshViewer.errors.length, null, { timeout: 60000, polling: 100 });
    await page.waitForTimeout(300);
    await page.screenshot({ path: path.join(out, 'cli-received.png') });
    const gap = difference(await pixels(page), final);
    const tiles = (report.texture?.tiles ?? []).filter((t) => !t.fault).length;
    console.log(`  final frame against the CLI's received.glb of the same ${tiles} tiles: ${gap.toFixed(2)} (the earliest frame showing the model: ${shownGap?.toFixed(2) ?? '-'})`);
    if (!(gap <= 1.5 && (shownGap === null || gap < shownGap / 4))) fail(name, `the final frame differs from the CLI's received.glb by ${gap.toFixed(2)} (mean |diff| per channel)`);
  } finally {
    await page.close();
  }
}

const browser = await launchChromium();
const results = [];
let failures = 0;
const fail = (run, why) => {
  console.log(`FAIL ${run}: ${why}`);
  ++failures;
};
let runIndex = 0;
for (const [traceIndex, trace] of traces.entries()) {
  for (const [rateIndex, rate] of rates.entries()) {
    // Hosts with and without Range alternate over traces and rates alike.
    const noRange = (traceIndex + rateIndex) % 2 === 1;
    const shots = traceIndex === 0 && rate === Math.max(...rates); // the fast link shows the most steps
    const name = `${path.basename(trace)}@${rate / 1000}KB/s${noRange ? ' no-range' : ''}`;
    ++runIndex;
    const server = await startServer(trace, rate, noRange);
    const page = await browser.newPage({ viewport: { width: 512, height: 512 } });
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('response', (r) => {
      if (r.status() >= 400 && !r.url().endsWith('/favicon.ico')) pageErrors.push(`HTTP ${r.status()} for ${r.url()}`);
    });
    page.on('console', (m) => {
      // Driver performance notes ("GPU stall due to ReadPixels") are not errors; GL errors and page errors are.
      if (/GL_INVALID|GL ERROR|WebGL: /i.test(m.text()) || (m.type() === 'error' && !/Failed to load resource/.test(m.text()))) pageErrors.push(m.text());
    });
    try {
      const url = `http://127.0.0.1:${server.port}/web/viewer/index.html?bundle=/bundle/${coreName}&limit=${limit}&size=512x512${policy ? `&policy=${policy}` : ''}`;
      const opened = Date.now();
      await page.goto(url);
      const frames = [];
      if (shots) {
        for (const at of [1, 2, 4, 8]) {
          await page.waitForTimeout(Math.max(0, opened + at * 1000 - Date.now()));
          await page.screenshot({ path: path.join(out, `at-${at}s.png`) });
          frames.push({ at, pixels: await pixels(page) });
        }
      }
      await page.waitForFunction(() => window.texmeshViewer.report || window.texmeshViewer.errors.length, null, { timeout: (limit + 30) * 1000, polling: 100 });
      const state = await page.evaluate(() => window.texmeshViewer);
      if (state.errors.length) fail(name, `errors: ${state.errors.join('; ')}`);
      if (pageErrors.length) fail(name, `page errors: ${pageErrors.slice(0, 3).join('; ')}`);
      const early = (state.coreResources ?? []).map((u) => new URL(u).pathname).filter((p) => p.startsWith('/bundle/'));
      const extra = early.filter((p) => !coreFiles.has(p));
      if (extra.length) fail(name, `fetched before the first frame beyond the core: ${extra.join(', ')}`);
      const r = state.report;
      if (expectPolicy && r.policy !== expectPolicy) fail(name, `the report's policy is ${r.policy}, not ${expectPolicy}`);
      if (r.policy === 'progressive' && r.texture && !(r.texture.streamSteps > 0 || r.texture.T0 < 0.5)) fail(name, 'no step of the progressive stream arrived');
      fs.writeFileSync(path.join(out, `report-${runIndex}.json`), JSON.stringify(r, null, 1));
      // GLTFLoader fetches the core; what the runtime answers for starts when it has arrived. A core that
      // arrives after the limit leaves the runtime nothing to do but stop at once: late by the page's first
      // frame, or by the runtime's own look at the clock when it takes over (a frame drawn just before the
      // limit and the runtime's start just after it straddle the limit on a loaded machine).
      // Such a run is kept out of the overrun figures; it must make no request at all.
      const coreLate = state.firstFrameAt > limit || r.problems.some((p) => p.startsWith('the core arrived'));
      const overrun = coreLate ? 0 : Math.max(0, r.finishedAt - limit) / limit;
      if (coreLate && r.requests > 0) fail(name, `${r.requests} requests after a core that arrived past the limit`);
      const tiles = r.texture?.delivered ?? 0;
      // A link too slow for anything beyond the core must say so, not fail silently.
      if (!r.texture && !r.problems.some((p) => p.startsWith('no texture tiles') || (coreLate && p.includes('after the limit'))))
        fail(name, 'no texture phase and no problem reported');
      // A texture phase long enough for a tile must bring one (a few tens of ms left after the mesh need not).
      if (r.texture && r.texture.T0 >= 0.5 && tiles === 0 && r.texture.keptFallback === 0) fail(name, `no tile arrived in a ${r.texture.T0.toFixed(2)} s texture phase`);
      const reached = r.level.reached;
      if (r.level.triangles === null) {
        if (!coreLate || !r.problems.some((p) => p.includes('after the limit'))) fail(name, 'no level report');
      } else if (r.level.triangles !== coreJson.extensions.TEXMESH_adaptive_streaming.levels[reached].triangleCount)
        fail(name, `draws ${r.level.triangles} triangles, level ${reached} has ${coreJson.extensions.TEXMESH_adaptive_streaming.levels[reached].triangleCount}`);
      const counts = new Set(state.tileBatches.map((b) => `${b.textures}/${b.geometries}`));
      if (counts.size > 1) fail(name, `renderer.info.memory changed while tiles landed: ${[...counts].join(' ')}`);
      if (noRange !== r.packsRefused && r.texture && tiles > 0) fail(name, `packsRefused ${r.packsRefused} from a host ${noRange ? 'without' : 'with'} Range`);
      results.push({ name, coreLate, level: reached, firstFrame: state.firstFrameAt, finishedAt: r.finishedAt, overrun, tiles, bytes: r.bytesReceived, tablesByRange: r.tables.byRange });
      if (r.problems.length) console.log(`  ${name}: ${r.problems.join('; ')}`);
      console.log(`${name}: first frame ${state.firstFrameAt.toFixed(2)} s, level ${reached} of ${r.level.wanted} wanted, ${tiles} tiles, ${(r.bytesReceived / 1000).toFixed(0)} KB, done at ${r.finishedAt.toFixed(2)} s of ${limit}`);
      if (shots) {
        await page.waitForTimeout(300);
        await page.screenshot({ path: path.join(out, 'final.png') });
        const final = await pixels(page);
        const gaps = frames.map((f) => difference(f.pixels, final));
        console.log(`  screenshots at 1, 2, 4, 8 s differ from the final frame by ${gaps.map((g) => g.toFixed(2)).join(', ')} (mean |diff| per channel)`);
        for (let i = 1; i < gaps.length; ++i) if (gaps[i] > gaps[i - 1] + 0.05) fail(name, `the ${frames[i].at} s frame is further from the final one than the ${frames[i - 1].at} s frame`);
        if (!(gaps[0] > gaps[gaps.length - 1])) fail(name, 'the picture did not change toward the final frame');
        // How far the page's own frames were from its final one once the model showed: the scale for the CLI's.
        const shown = gaps.filter((g, i) => frames[i].at > state.firstFrameAt + 0.1);
        if (cli) await compareWithCli(name, r, await page.evaluate(() => window.texmeshViewer.view()), final, shown.length ? Math.max(...shown) : null, server.port);
      }
    } catch (e) {
      fail(name, String(e.message ?? e));
    } finally {
      await page.close();
      server.stop();
    }
  }
}
await browser.close();
fs.rmSync(root, { recursive: true, force: true });

const overruns = results.filter((r) => !r.coreLate).map((r) => r.overrun).sort((a, b) => a - b);
const p95 = overruns.length ? overruns[Math.min(overruns.length - 1, Math.ceil(overruns.length * 0.95) - 1)] : 0;
const firstFrames = results.map((r) => r.firstFrame).sort((a, b) => a - b);
console.log(`${results.length} runs (${results.filter((r) => r.coreLate).length} whose core itself arrived after the limit, left out): overrun p95 ${(p95 * 100).toFixed(2)}% of the limit (max ${((overruns.at(-1) ?? 0) * 100).toFixed(2)}%); first frame median ${(firstFrames[firstFrames.length >> 1] ?? 0).toFixed(2)} s`);
fs.writeFileSync(path.join(out, 'runs.json'), JSON.stringify(results, null, 1));
if (p95 > 0.01) fail('all', `overrun p95 ${(p95 * 100).toFixed(2)}% > 1%`);
process.exit(failures ? 1 : 0);
