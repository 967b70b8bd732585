// `texmesh-gltf view` end to end: the command serves a bundle and the viewer on 127.0.0.1; Debian's
// Chromium opens the address it prints. Checked:
//  - the page streams to completion (the finest level the view asks for, tiles in), with no errors, and
//    takes the screenshots the README shows;
//  - a camera brought closer afterwards gets the finer level it needs, drawn with that level's triangles,
//    while the renderer holds as many geometries as before;
//  - dispose() frees the full-size texture while the model keeps its core texture;
//  - a bundle converted with --meshopt streams its levels as the EXT_meshopt_compression copies (decoded
//    by three's MeshoptDecoder), never as the plain files.
// Usage: node view_page.mjs TEXMESH_GLTF BUNDLE_DIR OUT_DIR [OBJ_FOR_MESHOPT]
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { launchChromium } from '../../tests/js/browser.mjs';

const [cli, bundle, out, meshoptScan] = process.argv.slice(2);
if (!cli || !bundle || !out) {
  console.error('usage: node view_page.mjs TEXMESH_GLTF BUNDLE_DIR OUT_DIR [OBJ_FOR_MESHOPT]');
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });
let failures = 0;
const fail = (why) => {
  console.log(`FAIL ${why}`);
  ++failures;
};

// Runs `texmesh-gltf view DIR`, opens its address (with `query` added to the viewer's) and, once the stream
// is done, `visit(page)`; the server must stop cleanly on SIGINT.
async function withViewer(browser, dir, query, visit) {
  const portFile = path.join(out, 'port');
  fs.rmSync(portFile, { force: true });
  const server = spawn(cli, ['view', dir, '--port', '0', '--port-file', portFile, '--limit', '6'], { stdio: ['ignore', 'inherit', 'inherit'] });
  const exited = new Promise((r) => server.on('exit', r));
  const page = await browser.newPage({ viewport: { width: 960, height: 640 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => m.type() === 'error' && !/Failed to load resource/.test(m.text()) && errors.push(m.text()));
  page.on('response', (res) => res.status() >= 400 && !res.url().endsWith('/favicon.ico') && errors.push(`HTTP ${res.status()} for ${res.url()}`));
  try {
    for (let i = 0; i < 100 && !fs.existsSync(portFile); ++i) await new Promise((r) => setTimeout(r, 50));
    await page.goto(`http://127.0.0.1:${Number(fs.readFileSync(portFile, 'utf8'))}/`);
    if (!page.url().includes('/web/viewer/index.html?bundle=/bundle/')) fail(`/ led to ${page.url()}`);
    if (query) await page.goto(page.url() + query);
    await page.waitForFunction(() => window.texmeshViewer.report || window.texmeshViewer.errors.length, null, { timeout: 60000, polling: 100 });
    await visit(page);
    const state = await page.evaluate(() => window.texmeshViewer);
    if (state.errors.length || errors.length) fail(`${dir}: errors: ${[...state.errors, ...errors].join('; ')}`);
  } catch (e) {
    fail(`${dir}: ${e.message ?? e}`);
  } finally {
    await page.close();
    server.kill('SIGINT');
  }
  await exited;
  if (server.exitCode !== 0 && server.signalCode === null) fail(`view exited ${server.exitCode} on SIGINT`);
}

const levelsOf = (dir) => {
  const core = fs.readdirSync(dir).find((f) => f.endsWith('.gltf'));
  return JSON.parse(fs.readFileSync(path.join(dir, core), 'utf8')).extensions.TEXMESH_adaptive_streaming.levels;
};

const browser = await launchChromium();
try {
  const levels = levelsOf(bundle);
  await withViewer(browser, bundle, '', async (page) => {
    await page.waitForTimeout(300);
    await page.screenshot({ path: path.join(out, 'viewer.png') });
    const r = await page.evaluate(() => window.texmeshViewer.report);
    if (r.level.reached !== r.level.wanted) fail(`level ${r.level.reached} of ${r.level.wanted} over an unpaced loopback link`);
    if (!(r.texture?.delivered > 0)) fail('no tile arrived');
    // A sanity bound: the deadline's figure over traces is browser_stream's (p95 within 1%); one run here
    // may meet a slow frame of the software renderer at its very end.
    if (r.finishedAt > 6 * 1.03) fail(`finished at ${r.finishedAt} s of a 6 s limit`);
    console.log(`view: level ${r.level.reached}, ${r.texture?.delivered} tiles, ${(r.bytesReceived / 1000).toFixed(0)} KB, done at ${r.finishedAt.toFixed(2)} s (flushes ${JSON.stringify(r.flushes)}, main-thread lag ${r.mainThreadLagMs.toFixed(0)} ms)`);

    // Closer: a quarter of the distance needs a finer level, if the bundle has one.
    const before = await page.evaluate(() => window.texmeshViewer.memory());
    const seen = await page.evaluate(() => window.texmeshViewer.levels.length);
    await page.evaluate(() => {
      const v = window.texmeshViewer.view();
      window.texmeshViewer.setView([0, 1, 2].map((i) => v[3 + i] + (v[i] - v[3 + i]) / 4).concat(v.slice(3)));
    });
    if (r.level.reached + 1 < levels.length) {
      await page.waitForFunction((n) => window.texmeshViewer.levels.length > n, seen, { timeout: 15000, polling: 100 });
      await page.waitForTimeout(500);
      const state = await page.evaluate(() => ({ levels: window.texmeshViewer.levels, memory: window.texmeshViewer.memory() }));
      const last = state.levels.at(-1);
      if (!(last.level > r.level.reached)) fail(`closer camera: level ${last.level}, was ${r.level.reached}`);
      if (last.triangles !== levels[last.level].triangleCount) fail(`closer camera: ${last.triangles} triangles drawn, level ${last.level} has ${levels[last.level].triangleCount}`);
      if (state.memory.geometries !== before.geometries || state.memory.textures !== before.textures)
        fail(`closer camera: renderer.info.memory ${JSON.stringify(before)} -> ${JSON.stringify(state.memory)}`);
      await page.screenshot({ path: path.join(out, 'viewer-closer.png') });
      console.log(`closer camera: level ${r.level.reached} -> ${last.level} (${last.triangles} triangles), memory ${JSON.stringify(state.memory)}`);
    }

    const held = await page.evaluate(() => window.texmeshViewer.memory());
    const after = await page.evaluate(() => window.texmeshViewer.dispose());
    if (after.textures !== held.textures - 1) fail(`dispose(): ${held.textures} textures before, ${after.textures} after (one full-size texture to free)`);
    await page.screenshot({ path: path.join(out, 'viewer-disposed.png') });
    console.log(`dispose(): textures ${held.textures} -> ${after.textures}`);
  });

  if (meshoptScan) {
    const dir = path.join(out, 'meshopt-bundle');
    const converted = spawnSync(cli, ['-q', 'convert', meshoptScan, '-o', dir, '--meshopt', '--force'], { stdio: 'inherit' });
    if (converted.status !== 0) fail(`convert --meshopt ${meshoptScan} exited ${converted.status}`);
    else {
      const levels = levelsOf(dir);
      // The finest level, whatever the view: every level's copies cross the link.
      await withViewer(browser, dir, `&level=${levels.length - 1}`, async (page) => {
        const r = await page.evaluate(() => window.texmeshViewer.report);
        const files = await page.evaluate(() => performance.getEntriesByType('resource').map((e) => new URL(e.name).pathname).filter((p) => p.startsWith('/bundle/')));
        const plain = files.filter((f) => /\.lod\d+\.(vertices|indices)\.bin$/.test(f));
        const compressed = files.filter((f) => f.endsWith('.meshopt.bin'));
        if (r.level.reached !== levels.length - 1) fail(`meshopt bundle: level ${r.level.reached} of ${levels.length - 1} over an unpaced loopback link`);
        if (compressed.length === 0) fail('meshopt bundle: no .meshopt.bin fetched');
        if (plain.length) fail(`meshopt bundle: plain level files fetched: ${plain.join(', ')}`);
        if (r.level.triangles !== levels[r.level.reached].triangleCount) fail(`meshopt bundle: ${r.level.triangles} triangles drawn, level ${r.level.reached} has ${levels[r.level.reached].triangleCount}`);
        await page.screenshot({ path: path.join(out, 'viewer-meshopt.png') });
        console.log(`meshopt bundle: level ${r.level.reached} of ${r.level.wanted}, ${r.level.triangles} triangles, level files fetched: ${compressed.map((f) => path.basename(f)).join(' ')}`);
      });
    }
  }
} finally {
  await browser.close();
}
process.exit(failures ? 1 : 0);
