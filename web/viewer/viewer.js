// The viewer page: ?bundle=URL of a .gltf/.glb, &limit=seconds (10), &policy=progressive, &size=WxH (the window),
// &beta0=bytes/s, &level=k (refine to this level, not as the camera needs), &view=px,py,pz,tx,ty,tz (the
// camera's position and target; default: framing the model). Orbit controls, a HUD of level, bytes, tiles and time left. For the tests it keeps what
// happened in window.texmeshViewer (first frame, events, the report, errors).
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { TexmeshPlugin } from '../src/index.js';

const startedAt = performance.now();
const params = new URLSearchParams(location.search);
const [width, height] = (params.get('size') ?? `${innerWidth}x${innerHeight}`).split('x').map(Number);
const state = (window.texmeshViewer = { startedAt, firstFrameAt: null, coreResources: null, progress: [], levels: [], tileBatches: [], report: null, errors: [] });

// The drawn pixels as base64 RGBA (bottom row first), for the tests.
state.pixels = () => {
  const gl = renderer.getContext();
  const buf = new Uint8Array(gl.drawingBufferWidth * gl.drawingBufferHeight * 4);
  gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, buf);
  let text = '';
  for (let i = 0; i < buf.length; i += 0x8000) text += String.fromCharCode(...buf.subarray(i, i + 0x8000));
  return btoa(text);
};

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(width, height);
renderer.setClearColor(0x1d2330);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.add(new THREE.HemisphereLight(0xffffff, 0x444450, 2.2));
const camera = new THREE.PerspectiveCamera(40, width / height, 0.01, 1000);
const controls = new OrbitControls(camera, renderer.domElement);
const hud = document.getElementById('hud');

// Frames are drawn when something changed (the camera, a batch of tiles), not continuously: the page's main
// thread stays free for the stream, and an idle viewer costs nothing.
let renderQueued = false;
function requestRender() {
  if (renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => {
    renderQueued = false;
    renderer.render(scene, camera);
    if (state.firstFrameAt === null) {
      state.firstFrameAt = (performance.now() - startedAt) / 1000;
      state.coreResources = performance.getEntriesByType('resource').map((e) => e.name);
    }
  });
}

function showHud(p) {
  const r = state.report;
  hud.textContent = r
    ? `level ${r.level.reached}   ${(r.bytesReceived / 1000).toFixed(0)} KB   ${r.texture?.delivered ?? 0} tiles\ndone at ${r.finishedAt.toFixed(2)} s of ${r.timeLimit} s`
    : `level ${p?.level ?? '-'}   ${((p?.bytes ?? 0) / 1000).toFixed(0)} KB   ${p?.tiles ?? 0} tiles\n${(p?.timeLeft ?? Number(params.get('limit') ?? 10)).toFixed(1)} s left`;
}

const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).setDRACOLoader(new DRACOLoader().setDecoderPath('/three/examples/jsm/libs/draco/gltf/'));
loader.register(
  (parser) =>
    new TexmeshPlugin(parser, {
      renderer,
      camera,
      startedAt,
      timeLimit: Number(params.get('limit') ?? 10),
      policy: params.get('policy') ?? 'progressive',
      beta0: params.has('beta0') ? Number(params.get('beta0')) : null,
      level: params.has('level') ? Number(params.get('level')) : null,
      onProgress: (p) => {
        state.progress.push({ ...p, at: (performance.now() - startedAt) / 1000 });
        showHud(p);
      },
      onLevel: (l) => {
        state.levels.push({ ...l, at: (performance.now() - startedAt) / 1000 });
        requestRender();
        showHud({ level: l.level, timeLeft: l.timeLeft });
      },
      onTiles: (n) => {
        requestRender();
        if (n === 0) return; // the full-size texture in place, before any tile
        state.tileBatches.push({ tiles: n, at: (performance.now() - startedAt) / 1000, textures: renderer.info.memory.textures, geometries: renderer.info.memory.geometries });
      },
      onComplete: (report) => {
        state.report = report;
        requestRender();
        showHud();
      },
      onError: (e) => state.errors.push(String(e.message ?? e)),
    }),
);

loader.load(
  params.get('bundle'),
  (gltf) => {
    scene.add(gltf.scene);
    // For the tests: what the renderer holds, and the stream's dispose().
    state.memory = () => ({ ...renderer.info.memory });
    state.dispose = () => {
      gltf.userData.texmesh?.dispose(); // the model goes back to its core texture
      renderer.render(scene, camera);
      return { ...renderer.info.memory };
    };
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const center = box.getCenter(new THREE.Vector3()), radius = box.getSize(new THREE.Vector3()).length() / 2;
    camera.near = radius / 100;
    camera.far = radius * 100;
    camera.updateProjectionMatrix();
    controls.addEventListener('change', requestRender);
    // The view as numbers (a link to the same view; the tests compare renders with them).
    state.view = () => [...camera.position.toArray(), ...controls.target.toArray()];
    state.setView = (v) => {
      camera.position.fromArray(v, 0);
      controls.target.fromArray(v, 3);
      controls.update();
      requestRender();
    };
    const framing = center.clone().add(new THREE.Vector3(0.3, 0.2, 1).normalize().multiplyScalar(radius / Math.sin(THREE.MathUtils.degToRad(20))));
    const given = params.get('view')?.split(',').map(Number);
    state.setView(given?.length === 6 && given.every(Number.isFinite) ? given : [...framing.toArray(), ...center.toArray()]);
  },
  undefined,
  (e) => state.errors.push(String(e.message ?? e)),
);
