// Screen-space quality (issue 11, point 5): renders a set of GLBs that differ only in their texture with
// three.js in headless Debian Chromium, from 10 views at 1024x1024 (8 around the model 15 degrees up, 2
// from 60 degrees above), and compares every view of every variant with the same view of reference.glb:
// PSNR over the pixels the model covers, and SSIM of the luma (8x8 windows wholly on the model,
// constants of Wang et al. 2004). Unlit (MeshBasicMaterial with the same texture): the texture is what
// differs, so shading should not dilute it.
// Usage: node screen_quality.mjs DIR...  (each DIR holds reference.glb and the variants, from
//        bench_texture_quality --glbs)  Prints one Markdown row per DIR and variant; exit 2 on failure.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchChromium } from './browser.mjs';
import { startServer } from './static_server.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dirs = process.argv.slice(2);
if (dirs.length === 0) {
  console.error('usage: node screen_quality.mjs DIR...');
  process.exit(2);
}

const page_html = `<!doctype html><html><body style="margin:0;background:#000">
<script type="importmap">{"imports":{"three":"/three/build/three.module.js","three/addons/":"/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
const W = 1024, H = 1024;
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true, alpha: true });
renderer.setSize(W, H);
renderer.setClearColor(0x000000, 0);
document.body.appendChild(renderer.domElement);
const loader = new GLTFLoader();
const views = [];
for (let k = 0; k < 8; k++) views.push([k * 45, 15]);
views.push([0, 60], [180, 60]);
function load(url) {
  return new Promise((resolve, reject) => loader.load(url, (g) => {
    g.scene.traverse((o) => {
      if (!o.isMesh) return;
      o.material = [].concat(o.material).map((m) => new THREE.MeshBasicMaterial({ map: m.map ?? null, color: m.map ? 0xffffff : m.color, side: m.side }));
      if (o.material.length === 1) o.material = o.material[0];
    });
    resolve(g.scene);
  }, undefined, reject));
}
function renderViews(sceneRoot) {
  const scene = new THREE.Scene();
  scene.add(sceneRoot);
  const box = new THREE.Box3().setFromObject(sceneRoot);
  const center = box.getCenter(new THREE.Vector3()), radius = box.getSize(new THREE.Vector3()).length() / 2;
  const camera = new THREE.PerspectiveCamera(40, W / H, radius / 100, radius * 100);
  const out = [];
  for (const [az, el] of views) {
    const a = THREE.MathUtils.degToRad(az), e = THREE.MathUtils.degToRad(el);
    const dir = new THREE.Vector3(Math.sin(a) * Math.cos(e), Math.sin(e), Math.cos(a) * Math.cos(e));
    camera.position.copy(center).add(dir.multiplyScalar(radius / Math.sin(THREE.MathUtils.degToRad(20))));
    camera.lookAt(center);
    renderer.render(scene, camera);
    const gl = renderer.getContext();
    const buf = new Uint8Array(W * H * 4);
    gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, buf);
    out.push(buf);
  }
  scene.remove(sceneRoot);
  return out;
}
function compare(ref, img) {
  let se = 0, n = 0;
  for (let i = 0; i < ref.length; i += 4) {
    if (ref[i + 3] === 0) continue;
    for (let k = 0; k < 3; k++) se += (ref[i + k] - img[i + k]) ** 2;
    n += 3;
  }
  const luma = (b, i) => 0.299 * b[i] + 0.587 * b[i + 1] + 0.114 * b[i + 2];
  const C1 = (0.01 * 255) ** 2, C2 = (0.03 * 255) ** 2;
  let ssim = 0, windows = 0;
  for (let y = 0; y + 8 <= H; y += 8)
    for (let x = 0; x + 8 <= W; x += 8) {
      let inside = true, sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      for (let yy = 0; yy < 8 && inside; yy++)
        for (let xx = 0; xx < 8; xx++) {
          const i = ((y + yy) * W + x + xx) * 4;
          if (ref[i + 3] === 0 || img[i + 3] === 0) { inside = false; break; }
          const a = luma(ref, i), b = luma(img, i);
          sa += a; sb += b; saa += a * a; sbb += b * b; sab += a * b;
        }
      if (!inside) continue;
      const ma = sa / 64, mb = sb / 64, va = saa / 64 - ma * ma, vb = sbb / 64 - mb * mb, cov = sab / 64 - ma * mb;
      ssim += ((2 * ma * mb + C1) * (2 * cov + C2)) / ((ma * ma + mb * mb + C1) * (va + vb + C2));
      windows++;
    }
  return { psnr: se > 0 ? 10 * Math.log10((255 * 255 * n) / se) : 99, ssim: windows ? ssim / windows : 0, pixels: n / 3 };
}
window.run = async (names) => {
  const reference = renderViews(await load('/set/reference.glb'));
  const result = {};
  for (const name of names) {
    const views = renderViews(await load('/set/' + name));
    const per = views.map((v, k) => compare(reference[k], v));
    result[name] = { psnr: per.reduce((s, r) => s + r.psnr, 0) / per.length, ssim: per.reduce((s, r) => s + r.ssim, 0) / per.length,
                     minSsim: Math.min(...per.map((r) => r.ssim)), coverage: per.reduce((s, r) => s + r.pixels, 0) / per.length / (W * H) };
  }
  return result;
};
window.__ready = true;
</script></body></html>`;

let browser;
try {
  browser = await launchChromium();
  console.log('| set | variant | mean PSNR dB | mean SSIM | least SSIM of a view | model coverage |');
  console.log('|---|---|---|---|---|---|');
  for (const dir of dirs) {
    const variants = fs.readdirSync(dir).filter((f) => f.endsWith('.glb') && f !== 'reference.glb').sort();
    const server = await startServer({ '/three/': path.join(here, 'node_modules/three'), '/set/': path.resolve(dir) }, { '/': page_html });
    try {
      const page = await browser.newPage({ viewport: { width: 1024, height: 1024 } });
      await page.goto(`http://127.0.0.1:${server.port}/`);
      await page.waitForFunction(() => window.__ready === true, null, { timeout: 60000 });
      const result = await page.evaluate((names) => window.run(names), variants);
      for (const v of variants) {
        const r = result[v];
        console.log(`| ${dir} | ${v.replace('.glb', '')} | ${r.psnr.toFixed(2)} | ${r.ssim.toFixed(5)} | ${r.minSsim.toFixed(4)} | ${(100 * r.coverage).toFixed(1)}% |`);
      }
      await page.close();
    } finally {
      await server.close();
    }
  }
} catch (e) {
  console.error(`screen_quality: ${e.message ?? e}`);
  process.exitCode = 2;
} finally {
  if (browser) await browser.close();
}
