// Renders a .gltf/.glb with three.js GLTFLoader in headless Debian Chromium (driven by playwright-core),
// saves a screenshot, and checks that the model covers the view and that its textures change what is
// seen (rendered once as loaded and once with every texture removed).
// With --expect-core-only it also checks that the loader fetched exactly the core files of the bundle (the
// .gltf, the buffer its mesh uses and its images) and reports them against the whole bundle's bytes.
// Usage: node render.mjs MODEL... [--screenshots DIR] [--expect-textured] [--expect-core-only] [--json]
// Exit: 0 checks passed, 1 a check failed, 2 usage or browser failure.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchChromium } from './browser.mjs';
import { startServer } from './static_server.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const flag = (name) => args.includes(name);
const value = (name) => (args.includes(name) ? args[args.indexOf(name) + 1] : undefined);
const models = args.filter((a, i) => !a.startsWith('--') && !(i > 0 && args[i - 1] === '--screenshots'));
if (models.length === 0) {
  console.error('usage: node render.mjs MODEL... [--screenshots DIR] [--expect-textured] [--expect-core-only] [--json]');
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

// The files a standard loader needs for the core: the .gltf itself, the buffer its mesh uses, its images.
function coreFiles(modelPath) {
  const files = new Set([path.basename(modelPath)]);
  if (!modelPath.endsWith('.gltf')) return files;
  const json = JSON.parse(fs.readFileSync(modelPath, 'utf8'));
  const used = new Set();
  for (const mesh of json.meshes ?? [])
    for (const p of mesh.primitives)
      for (const acc of [...Object.values(p.attributes), p.indices].filter((x) => x !== undefined))
        used.add(json.bufferViews[json.accessors[acc].bufferView].buffer);
  for (const b of used) if (json.buffers[b].uri) files.add(json.buffers[b].uri);
  for (const img of json.images ?? []) if (img.uri) files.add(img.uri);
  return files;
}

function dirBytes(dir) {
  let total = 0;
  for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
    try {
      total += e.isDirectory() ? dirBytes(path.join(dir, e.name)) : fs.statSync(path.join(dir, e.name)).size;
    } catch {
      // a file that went away while we looked
    }
  }
  return total;
}

let browser;
let exitCode = 0;
const results = [];
try {
  browser = await launchChromium();
  for (const model of models) {
    const modelPath = path.resolve(model);
    const server = await startServer(
      { '/three/': path.join(here, 'node_modules/three'), '/bundle/': path.dirname(modelPath) },
      { '/': page_html },
    );
    try {
      const page = await browser.newPage({ viewport: { width: 512, height: 512 } });
      const consoleErrors = [];
      page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
      page.on('pageerror', (e) => consoleErrors.push(String(e)));
      await page.goto(`http://127.0.0.1:${server.port}/?model=/bundle/${encodeURIComponent(path.basename(modelPath))}`);
      await page.waitForFunction(() => window.__result !== undefined, null, { timeout: 120000 });
      const result = await page.evaluate(() => window.__result);
      if (value('--screenshots')) {
        fs.mkdirSync(value('--screenshots'), { recursive: true });
        const name = path.basename(path.dirname(modelPath)) + '-' + path.basename(modelPath).replace(/\.(gltf|glb)$/, '') + '.png';
        await page.locator('canvas').screenshot({ path: path.join(value('--screenshots'), name) });
      }
      await page.close();
      const bundleBytes = server.served.filter((s) => s.root === '/bundle/');
      result.model = model;
      result.fetched = bundleBytes.map((s) => ({ file: s.path.slice('/bundle/'.length), bytes: s.bytes }));
      result.fetchedBytes = bundleBytes.reduce((a, s) => a + s.bytes, 0);
      result.bundleBytes = dirBytes(path.dirname(modelPath));
      result.consoleErrors = consoleErrors;
      const problems = [];
      if (result.error) problems.push(`load failed: ${result.error}`);
      else {
        if (result.coverage < 0.02) problems.push(`the model covers only ${(100 * result.coverage).toFixed(2)}% of the view`);
        if (flag('--expect-textured')) {
          if (result.maps.length === 0 || result.maps.some((m) => m.width === 0)) problems.push('no texture was loaded');
          if (result.textureEffect < 3) problems.push(`textures barely change the image (mean difference ${result.textureEffect.toFixed(2)} levels)`);
        }
        if (flag('--expect-core-only')) {
          const expected = coreFiles(modelPath);
          const got = new Set(result.fetched.map((f) => decodeURIComponent(f.file)));
          for (const f of got) if (!expected.has(f)) problems.push(`fetched ${f}, which is not part of the core`);
          for (const f of expected) if (!got.has(f)) problems.push(`did not fetch core file ${f}`);
        }
      }
      result.problems = problems;
      results.push(result);
      if (!flag('--json'))
        console.log(`${model}: coverage ${(100 * (result.coverage ?? 0)).toFixed(1)}%, texture effect ${(result.textureEffect ?? 0).toFixed(1)}, ${result.triangles ?? 0} triangles, ${result.maps?.length ?? 0} textures, fetched ${result.fetchedBytes} of ${result.bundleBytes} bundle bytes (${(100 * result.fetchedBytes / result.bundleBytes).toFixed(1)}%)${problems.length ? ' -- ' + problems.join('; ') : ''}`);
      if (problems.length) exitCode = 1;
    } finally {
      await server.close();
    }
  }
  if (flag('--json')) console.log(JSON.stringify(results, null, 2));
} catch (e) {
  console.error(`render.mjs: ${e.message ?? e}`);
  exitCode = 2;
} finally {
  if (browser) await browser.close();
}
process.exit(exitCode);
