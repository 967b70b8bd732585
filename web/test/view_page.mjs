// `texmesh-gltf view` end to end: the command serves a bundle and the viewer on 127.0.0.1; Debian's
// Chromium opens the address it prints. The page must stream to completion (the finest level the view
// asks for, tiles in), show no errors, take the screenshots the README shows, and dispose() must free
// the full-size texture while the model keeps its core texture.
// Usage: node view_page.mjs TEXMESH_GLTF BUNDLE_DIR OUT_DIR
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { launchChromium } from '../../tests/js/browser.mjs';

const [cli, bundle, out] = process.argv.slice(2);
if (!cli || !bundle || !out) {
  console.error('usage: node view_page.mjs TEXMESH_GLTF BUNDLE_DIR OUT_DIR');
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });
const portFile = path.join(out, 'port');
fs.rmSync(portFile, { force: true });
const server = spawn(cli, ['view', bundle, '--port', '0', '--port-file', portFile, '--limit', '6'], { stdio: ['ignore', 'inherit', 'inherit'] });
let failures = 0;
const fail = (why) => {
  console.log(`FAIL ${why}`);
  ++failures;
};
try {
  for (let i = 0; i < 100 && !fs.existsSync(portFile); ++i) await new Promise((r) => setTimeout(r, 50));
  const port = Number(fs.readFileSync(portFile, 'utf8'));
  const browser = await launchChromium();
  const page = await browser.newPage({ viewport: { width: 960, height: 640 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => m.type() === 'error' && !/Failed to load resource/.test(m.text()) && errors.push(m.text()));
  page.on('response', (res) => res.status() >= 400 && !res.url().endsWith('/favicon.ico') && errors.push(`HTTP ${res.status()} for ${res.url()}`));
  await page.goto(`http://127.0.0.1:${port}/`);
  if (!page.url().includes('/web/viewer/index.html?bundle=/bundle/')) fail(`/ led to ${page.url()}`);
  await page.waitForFunction(() => window.texmeshViewer.report || window.texmeshViewer.errors.length, null, { timeout: 60000, polling: 100 });
  await page.waitForTimeout(300);
  await page.screenshot({ path: path.join(out, 'viewer.png') });
  const state = await page.evaluate(() => window.texmeshViewer);
  const r = state.report;
  if (state.errors.length || errors.length) fail(`errors: ${[...state.errors, ...errors].join('; ')}`);
  if (r.level.reached !== r.level.wanted) fail(`level ${r.level.reached} of ${r.level.wanted} over an unpaced loopback link`);
  if (!(r.texture?.delivered > 0)) fail('no tile arrived');
  if (r.finishedAt > 6.06) fail(`finished at ${r.finishedAt} s of a 6 s limit`);
  const before = await page.evaluate(() => window.texmeshViewer.memory());
  const after = await page.evaluate(() => window.texmeshViewer.dispose());
  if (after.textures !== before.textures - 1) fail(`dispose(): ${before.textures} textures before, ${after.textures} after (one full-size texture to free)`);
  await page.screenshot({ path: path.join(out, 'viewer-disposed.png') });
  console.log(`view: level ${r.level.reached}, ${r.texture?.delivered} tiles, ${(r.bytesReceived / 1000).toFixed(0)} KB, done at ${r.finishedAt.toFixed(2)} s; textures ${before.textures} -> ${after.textures} on dispose`);
  await browser.close();
} catch (e) {
  fail(String(e.message ?? e));
} finally {
  server.kill('SIGINT');
}
await new Promise((r) => server.on('exit', r));
if (server.exitCode !== 0 && server.signalCode === null) fail(`view exited ${server.exitCode} on SIGINT`);
process.exit(failures ? 1 : 0);
