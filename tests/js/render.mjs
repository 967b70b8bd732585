// Renders a .gltf/.glb with three.js GLTFLoader in headless Debian Chromium (driven by playwright-core),
// saves a screenshot, and checks that the model covers the view and that its textures change what is
// seen (rendered once as loaded and once with every texture removed).
// Usage: node render.mjs MODEL [--screenshot out.png] [--expect-textured] [--json]
// Exit: 0 checks passed, 1 a check failed, 2 usage or browser failure.
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from './static_server.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const flag = (name) => args.includes(name);
const value = (name) => (args.includes(name) ? args[args.indexOf(name) + 1] : undefined);
const model = args.find((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1] === '--screenshot'));
if (!model) {
  console.error('usage: node render.mjs MODEL [--screenshot out.png] [--expect-textured] [--json]');
  process.exit(2);
}

const page_html = `<!doctype html><html><body style="margin:0;background:#000">
<script type="importmap">{"imports":{"three":"/three/build/three.module.js","three/addons/":"/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';
const W = 512, H = 512, BG = new THREE.Color(0x203040);
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setSize(W, H);
renderer.setClearColor(BG);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.add(new THREE.AmbientLight(0xffffff, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
scene.add(sun);
const draco = new DRACOLoader().setDecoderPath('/three/examples/jsm/libs/draco/gltf/');
const loader = new GLTFLoader().setDRACOLoader(draco).setMeshoptDecoder(MeshoptDecoder);
function pixels() {
  const gl = renderer.getContext();
  const buf = new Uint8Array(W * H * 4);
  gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, buf);
  return buf;
}
loader.load(new URLSearchParams(location.search).get('model'), (gltf) => {
  scene.add(gltf.scene);
  const box = new THREE.Box3().setFromObject(gltf.scene);
  const size = box.getSize(new THREE.Vector3()), center = box.getCenter(new THREE.Vector3());
  const radius = size.length() / 2;
  const camera = new THREE.PerspectiveCamera(40, W / H, radius / 100, radius * 100);
  camera.position.copy(center).add(new THREE.Vector3(0.4, 0.3, 1).normalize().multiplyScalar(radius / Math.sin(THREE.MathUtils.degToRad(20))));
  camera.lookAt(center);
  sun.position.copy(camera.position);
  renderer.render(scene, camera);
  const textured = pixels();
  const bg = [textured[0], textured[1], textured[2]];  // a corner pixel: the clear colour as displayed
  let covered = 0;
  for (let i = 0; i < textured.length; i += 4)
    if (Math.abs(textured[i] - bg[0]) + Math.abs(textured[i + 1] - bg[1]) + Math.abs(textured[i + 2] - bg[2]) > 6) covered++;
  const maps = [], removed = [];
  let triangles = 0;
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    triangles += (o.geometry.index ? o.geometry.index.count : o.geometry.attributes.position.count) / 3;
    for (const m of [].concat(o.material)) if (m.map) {
      maps.push({ width: m.map.image?.width ?? 0, height: m.map.image?.height ?? 0 });
      removed.push([m, m.map]);
      m.map = null;
      m.needsUpdate = true;
    }
  });
  renderer.render(scene, camera);
  const flat = pixels();
  let diff = 0;
  for (let i = 0; i < flat.length; i += 4) diff += Math.abs(flat[i] - textured[i]) + Math.abs(flat[i + 1] - textured[i + 1]) + Math.abs(flat[i + 2] - textured[i + 2]);
  for (const [m, map] of removed) { m.map = map; m.needsUpdate = true; }  // the screenshot shows the textured model
  renderer.render(scene, camera);
  window.__result = { coverage: covered / (W * H), textureEffect: covered ? diff / covered / 3 : 0, triangles, maps, extensionsUsed: gltf.parser.json.extensionsUsed ?? [] };
}, undefined, (err) => { window.__result = { error: String(err && err.message ? err.message : err) }; });
</script></body></html>`;

const modelPath = path.resolve(model);
const server = await startServer(
  { '/three/': path.join(here, 'node_modules/three'), '/bundle/': path.dirname(modelPath) },
  { '/': page_html },
);
let browser;
let exitCode = 0;
try {
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  const page = await browser.newPage({ viewport: { width: 512, height: 512 } });
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.goto(`http://127.0.0.1:${server.port}/?model=/bundle/${encodeURIComponent(path.basename(modelPath))}`);
  await page.waitForFunction(() => window.__result !== undefined, null, { timeout: 120000 });
  const result = await page.evaluate(() => window.__result);
  if (value('--screenshot')) await page.locator('canvas').screenshot({ path: value('--screenshot') });
  const bundleBytes = server.served.filter((s) => s.root === '/bundle/');
  result.fetched = bundleBytes;
  result.fetchedBytes = bundleBytes.reduce((a, s) => a + s.bytes, 0);
  result.consoleErrors = consoleErrors;
  const problems = [];
  if (result.error) problems.push(`load failed: ${result.error}`);
  else {
    if (result.coverage < 0.02) problems.push(`the model covers only ${(100 * result.coverage).toFixed(2)}% of the view`);
    if (flag('--expect-textured')) {
      if (result.maps.length === 0 || result.maps.some((m) => m.width === 0)) problems.push('no texture was loaded');
      if (result.textureEffect < 3) problems.push(`textures barely change the image (mean difference ${result.textureEffect.toFixed(2)} levels)`);
    }
  }
  result.problems = problems;
  if (flag('--json')) console.log(JSON.stringify(result, null, 2));
  else console.log(`${model}: coverage ${(100 * (result.coverage ?? 0)).toFixed(1)}%, texture effect ${(result.textureEffect ?? 0).toFixed(1)}, ${result.triangles ?? 0} triangles, ${result.maps?.length ?? 0} textures, fetched ${result.fetchedBytes} bytes${problems.length ? ' -- ' + problems.join('; ') : ''}`);
  exitCode = problems.length ? 1 : 0;
} catch (e) {
  console.error(`render.mjs: ${e.message ?? e}`);
  exitCode = 2;
} finally {
  if (browser) await browser.close();
  await server.close();
}
process.exit(exitCode);
