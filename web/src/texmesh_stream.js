// One bundle's stream in the page after GLTFLoader's core, the CLI's `stream` with the browser's parts:
// mesh steps toward the level the view needs, the tables' rows, then the tiles. The scheduler (WebAssembly,
// the CLI's C++) decides every step and which tile at which quality next; the transport fetches by Range
// or as tile files; the target splices, decodes and copies each tile; the time each request took goes back
// to the scheduler (or, for a bundle's progressive stream, progressive_reader.js reads it in runs of steps).
// Everything ends by the deadline: each request is aborted at its own, and nothing starts
// after the limit.
import { loadSchedulerModule, TexmeshScheduler } from './scheduler.js';
import { LevelRefiner } from './level_refiner.js';
import { readStream } from './progressive_reader.js';
import { FetchOutcome, TileTransport } from './tile_transport.js';
import { TiledTextureTarget, spliceJpeg } from './tiled_texture_target.js';

export const EXTENSION = 'TEXMESH_adaptive_streaming';
const SHORTEST_TEXTURE_PHASE = 0.05; // seconds: below this no tile is worth starting (as the CLI)
const FLUSH_INTERVAL_MS = 200;
const MIN_FINISH_RESERVE_MS = 100; // kept back from the deadline for the last batch's copy to the GPU

export class TexmeshStream {
  /**
   * @param {object} o {parser, gltf, renderer, timeLimit (s), startedAt (performance.now() ms), policy,
   *   level (or null: as the camera needs), camera, pixelThreshold, meshShare, beta0 (bytes/s or null:
   *   measured from the core), memoryBudget (bytes), onProgress, onLevel, onTiles, onComplete, onError, fetchImpl}
   */
  constructor(o) {
    this.o = o;
    this.parser = o.parser;
    this.ext = o.parser.json.extensions[EXTENSION];
    this.base = new URL(o.parser.options.path || './', globalThis.location?.href ?? 'http://localhost/').href;
    this.transport = new TileTransport(this.base, { fetchImpl: o.fetchImpl });
    this.deadlineMs = o.startedAt + o.timeLimit * 1000;
    this.targets = new Map(); // texture index -> TiledTextureTarget
    this.tables = new Map(); // quality -> shared JPEG tables
    this.disposed = false;
    this.report = null;
    this.decodeFailures = 0;
    this.problems = [];
    this.flushes = { count: 0, maxMs: 0, totalMs: 0 };
    this.lag = new MainThreadLag();
    this.flushTimer = null;
    // The bundle's progressive stream when the policy asks for it and every texture has one (as the CLI
    // decides); else the tile ladder, under rd for the progressive policy.
    const textures = this.ext.textures ?? [];
    this.readsStream = o.policy === 'progressive' && textures.length > 0 && textures.every((t) => t.progressive && t.rateDistortion);
  }

  // Bytes per second to plan with: the page's, else what the bundle's files came at so far, else 100 KB/s.
  plannedBeta0() {
    return this.o.beta0 ?? measuredBeta0(this.base) ?? 100e3;
  }

  // Seconds to the limit (negative past it).
  secondsLeft() {
    return (this.deadlineMs - performance.now()) / 1000;
  }

  async run() {
    try {
      if (this.secondsLeft() <= 0) {
        // The core itself came after the limit: nothing more may be fetched.
        this.problem(`the core arrived ${(-this.secondsLeft()).toFixed(2)} s after the limit: nothing beyond it`);
        return this.finish(0);
      }
      // The main thread's lateness is watched from the start: the frames the page draws while the mesh
      // refines count toward the reserve kept back from the deadline.
      this.lag.start();
      const wasm = await loadSchedulerModule(this.o.wasmOptions ?? {});
      this.scheduler = new TexmeshScheduler(wasm, this.coreBytes(), this.parser.options.path || 'the bundle');
      const level = await this.refineMesh();
      // The full-size targets cost a frame's worth of GPU work: not made when no tile could follow.
      if ((await this.fetchTables(level)) && this.textureTime() !== null) {
        await this.makeTargets();
        if (this.readsStream) await this.streamProgressive(level, this.scheduler.streamPlan());
        else await this.streamTiles(level);
      } else {
        this.finish(0);
      }
    } catch (e) {
      this.o.onError?.(e);
      throw e;
    }
  }

  // What the C++ reader expects: the .gltf text, or a GLB rebuilt from the parsed JSON and its binary chunk.
  coreBytes() {
    const text = new TextEncoder().encode(JSON.stringify(this.parser.json));
    const body = this.parser.extensions?.KHR_binary_glTF?.body;
    if (!body) return text;
    const jsonLength = (text.length + 3) & ~3, binLength = (body.byteLength + 3) & ~3;
    const glb = new Uint8Array(12 + 8 + jsonLength + 8 + binLength);
    const view = new DataView(glb.buffer);
    view.setUint32(0, 0x46546c67, true);
    view.setUint32(4, 2, true);
    view.setUint32(8, glb.length, true);
    view.setUint32(12, jsonLength, true);
    view.setUint32(16, 0x4e4f534a, true);
    glb.fill(0x20, 20, 20 + jsonLength);
    glb.set(text, 20);
    view.setUint32(20 + jsonLength, binLength, true);
    view.setUint32(24 + jsonLength, 0x004e4942, true);
    glb.set(new Uint8Array(body), 28 + jsonLength);
    return glb;
  }

  // The level the view asks for: the camera's distance to the model, its field of view and the canvas's
  // height through the CLI's level choice; without a camera, the view that frames the core.
  wantedLevel(camera) {
    const { renderer, pixelThreshold } = this.o;
    const height = renderer.domElement.height || 1080;
    if (!camera) return this.scheduler.chooseLevel(0, 45, height, pixelThreshold);
    const sphere = this.refiner.meshes[0]?.mesh.geometry.boundingSphere;
    const center = sphere ? this.refiner.meshes[0].mesh.localToWorld(sphere.center.clone()) : null;
    const distance = center ? camera.getWorldPosition(center.clone()).distanceTo(center) : 0;
    return this.scheduler.chooseLevel(distance, camera.fov ?? 45, height, pixelThreshold);
  }

  // The stream's mesh phase: toward the level the view needs, within the mesh's share of the time left.
  async refineMesh() {
    this.refiner = new LevelRefiner(this.parser, this.o.gltf, this.ext);
    const wanted = Math.max(this.o.level ?? this.wantedLevel(this.o.camera), this.ext.fallbackLevel);
    this.levelReport = { wanted, reached: this.ext.fallbackLevel, steps: [] };
    this.held = new Set([0]);
    this.compressed = this.decodesMeshopt();
    if (!this.compressed) this.keepMeshoptCopiesOffTheNetwork();
    this.samples = coreSamples(this.base);
    const meshEndMs = performance.now() + this.o.meshShare * (this.deadlineMs - performance.now());
    await this.refineTo(wanted, meshEndMs, Math.min(this.deadlineMs, meshEndMs + 0.25 * (this.deadlineMs - meshEndMs)));
    return this.refiner.level;
  }

  // Level by level toward `wanted`, each step the finest the link can carry by `meshEndMs` (the CLI's rule,
  // in C++), no request running past `stepDeadlineMs`; a step's buffers come through our transport and are
  // handed to GLTFLoader's parser, which decodes the blocks. Returns whether `wanted` was reached.
  async refineTo(wanted, meshEndMs, stepDeadlineMs) {
    this.refiner.allocate(wanted);
    const beta0 = this.plannedBeta0();
    while (this.refiner.level < wanted && !this.disposed) {
      const step = this.scheduler.meshStep(this.refiner.level, wanted, [...this.held], this.samples, beta0, (meshEndMs - performance.now()) / 1000, this.compressed);
      if (step.level === null) {
        this.problem(`level ${this.refiner.level + 1} and finer not fetched: the link would need ${step.estimate.toFixed(2)} s, the mesh's share left ${((meshEndMs - performance.now()) / 1000).toFixed(2)} s`);
        return false;
      }
      const began = performance.now();
      let ok = true;
      for (const b of step.buffers) {
        if (this.held.has(b.index)) continue;
        const got = await this.transport.get(b.uri, { deadlineMs: stepDeadlineMs });
        if (got.error) {
          ok = this.problem(`level ${step.level}: ${b.uri}: ${got.error}`);
          break;
        }
        this.samples.push([got.bytes.length, got.seconds]);
        this.held.add(b.index);
        this.parser.cache.add(`buffer:${b.index}`, Promise.resolve(got.bytes.buffer));
      }
      this.levelReport.steps.push({ level: step.level, estimate: step.estimate, seconds: (performance.now() - began) / 1000, complete: ok });
      if (!ok || this.disposed) return false;
      await this.refiner.show(step.level);
      this.levelReport.reached = step.level;
      this.o.onLevel?.({ level: step.level, triangles: this.refiner.drawnTriangles(), timeLeft: Math.max(0, (stepDeadlineMs - performance.now()) / 1000) });
    }
    return this.refiner.level >= wanted;
  }

  // Once the stream is done, a camera that comes closer than the drawn level allows gets the finer levels:
  // checked as the model is drawn (its first mesh's onBeforeRender, the page's own hook kept), each
  // refinement given refineTimeLimit seconds from the move. A page that fixed the level keeps it.
  followCamera() {
    const mesh = this.refiner?.meshes[0]?.mesh;
    if (!mesh || this.o.level !== null || this.disposed) return;
    const pageHook = mesh.onBeforeRender;
    this.attempted = this.levelReport.wanted;
    mesh.onBeforeRender = (renderer, scene, camera, ...rest) => {
      pageHook.call(mesh, renderer, scene, camera, ...rest);
      if (this.refining || this.disposed) return;
      const wanted = this.wantedLevel(this.o.camera ?? camera);
      if (wanted <= Math.max(this.refiner.level, this.attempted)) return;
      this.attempted = wanted; // a level the link could not bring in time is not asked for again and again
      // Not inside the renderer's draw: the geometry changes after it.
      this.refining = new Promise((resolve) => setTimeout(resolve, 0))
        .then(() => {
          const endMs = performance.now() + this.o.refineTimeLimit * 1000;
          this.levelReport.wanted = wanted;
          return this.refineTo(wanted, endMs, endMs);
        })
        .catch((e) => this.o.onError?.(e))
        .finally(() => (this.refining = null));
    };
    this.unfollowCamera = () => (mesh.onBeforeRender = pageHook);
  }

  // Whether the level blocks come as their EXT_meshopt_compression copies: when the bundle has them and the
  // loader was given three's MeshoptDecoder (GLTFLoader then reads those copies, not the plain files).
  decodesMeshopt() {
    const decoder = this.parser.options.meshoptDecoder;
    return Boolean(decoder?.supported) && (this.parser.json.extensionsUsed ?? []).includes('EXT_meshopt_compression');
  }

  // GLTFLoader asks for a view's compressed copy even when it has no decoder and then reads the plain one;
  // an empty stand-in in its cache keeps those copies off the network.
  keepMeshoptCopiesOffTheNetwork() {
    for (const view of this.parser.json.bufferViews ?? []) {
      const copy = view.extensions?.EXT_meshopt_compression?.buffer;
      if (copy !== undefined && !this.parser.cache.get(`buffer:${copy}`)) this.parser.cache.add(`buffer:${copy}`, Promise.resolve(new ArrayBuffer(0)));
    }
  }

  // The tables the plan needs: the byte ranges the C++ side names, or the whole file from a host without Range;
  // by the tiles' deadline, since they serve no purpose after it.
  async fetchTables(level) {
    const want = this.scheduler.tableRanges(level, this.o.policy === 'rd' || this.o.policy === 'progressive', this.readsStream);
    const buffer = new Uint8Array(want.byteLength);
    let whole = false;
    this.tablesBytes = 0;
    for (const [offset, length] of want.ranges) {
      const got = await this.transport.get(want.uri, { offset, length, deadlineMs: this.tileDeadlineMs() });
      if (got.rangeIgnored) {
        whole = true;
        break;
      }
      if (got.error) return this.problem(`no texture tiles: tile tables ${want.uri}: ${got.error}`);
      buffer.set(got.bytes.subarray(0, length), offset);
      this.tablesBytes += got.bytes.length;
    }
    if (whole) {
      const got = await this.transport.get(want.uri, { deadlineMs: this.tileDeadlineMs() });
      if (got.error) return this.problem(`no texture tiles: tile tables ${want.uri}: ${got.error}`);
      buffer.set(got.bytes.subarray(0, want.byteLength));
      this.tablesBytes = got.bytes.length;
    }
    try {
      this.scheduler.setTables(buffer);
    } catch (e) {  // tables a server garbled: the texture stays at its fallback, the mesh is kept
      return this.problem(`no texture tiles: tile tables ${want.uri}: ${e.message}`);
    }
    return true;
  }

  // What kept the stream from its plan (a level or the tiles not fetched), as the CLI's report lists it.
  problem(text) {
    this.problems.push(text);
    return false;
  }

  // Each tiled texture's full-size target, put in place of GLTFLoader's texture on every material using it.
  async makeTargets() {
    for (const [i, tiled] of (this.ext.textures ?? []).entries()) {
      const fallback = await this.parser.getDependency('texture', tiled.texture);
      const target = new TiledTextureTarget(this.o.renderer, fallback, tiled, this.o.memoryBudget ?? 0);
      this.targets.set(i, target);
      target.showOn(this.o.gltf.scene);
    }
    // The first frame with the full-size textures is the costliest (their upload and mipmaps): the page
    // draws it now, before the tiles' time is planned, so that its cost is measured and kept in reserve
    // rather than met at the deadline (a short texture phase ended 0.3 s late when it came with a tile).
    this.o.onTiles?.(0);
    await new Promise((resolve) => (typeof requestAnimationFrame === 'function' ? requestAnimationFrame(() => setTimeout(resolve, 0)) : resolve()));
  }

  async sharedTables(quality, uri, deadlineMs) {
    if (!this.tables.has(quality)) {
      const got = await this.transport.get(uri, { deadlineMs });
      if (got.error) return got;
      this.tables.set(quality, got.bytes);
    }
    return new FetchOutcome(this.tables.get(quality), 0);
  }

  // Seconds the tiles have (T0), or null, with the reason among the problems, when too few for any tile.
  textureTime() {
    const T0 = Math.max(0, (this.tileDeadlineMs() - performance.now()) / 1000);
    if (T0 >= SHORTEST_TEXTURE_PHASE) return T0;
    this.problem(`no texture tiles: the mesh phase left ${T0.toFixed(2)} s`);
    return null;
  }

  async streamTiles(level) {
    const T0 = this.textureTime();
    if (T0 === null) return this.finish(0);
    const beta0 = this.plannedBeta0();
    this.scheduler.start(level, this.o.policy, T0, beta0);
    const startMs = performance.now();
    let delivered = 0;
    const decodes = [];
    const maxRequests = this.ext.textures.reduce((n, t) => n + t.columns * t.rows, 0) * 8 + 16; // as the CLI: no policy needs more
    for (let requests = 0; requests < maxRequests; ++requests) {
      if (this.disposed) return;
      const elapsed = (performance.now() - startMs) / 1000;
      // The tiles' deadline moves earlier as the main thread's lag grows: past it, nothing may start.
      if (elapsed >= T0 || performance.now() >= this.tileDeadlineMs()) break;
      const request = this.scheduler.next(elapsed);
      if (!request) break;
      const cancelMs = Math.min(this.tileDeadlineMs(), request.cancelAt === null ? Infinity : startMs + request.cancelAt * 1000);
      const began = performance.now();
      const tables = await this.sharedTables(request.quality, request.tablesUri, cancelMs);
      const got = tables.error ? tables : await this.transport.tile(request, cancelMs);
      const seconds = (performance.now() - began) / 1000;
      if (got.error) {
        this.scheduler.failed(seconds, got.error);
        continue;
      }
      this.scheduler.completed(seconds);
      if (!request.upgrade) ++delivered;
      const target = this.targets.get(request.texture);
      decodes.push(
        target.decode(spliceJpeg(tables.bytes, got.bytes), request).then(
          (d) => (this.disposed ? d.bitmap.close() : target.add(d)),
          () => ++this.decodeFailures, // a corrupt tile keeps what was there
        ),
      );
      this.scheduleFlush();
      this.o.onProgress?.({ bytes: this.transport.bytesReceived, level, tiles: delivered, timeLeft: Math.max(0, this.secondsLeft()) });
    }
    await Promise.all(decodes);
    clearTimeout(this.flushTimer);
    this.flushTimer = null;
    this.flush();
    this.finish(T0);
  }

  // The texture phase of the progressive stream (progressive_reader.js), reported as the CLI reports it.
  async streamProgressive(level, plan) {
    const T0 = this.textureTime();
    if (T0 === null) return this.finish(0);
    const beta0 = this.plannedBeta0();
    const events = await readStream(this, plan, beta0);
    if (this.disposed) return;
    clearTimeout(this.flushTimer);
    this.flushTimer = null;
    this.flush();
    this.finish(T0, this.scheduler.streamReport(level, T0, beta0, events));
  }

  // Tiles go to the GPU in batches, at most one every FLUSH_INTERVAL_MS: each batch rebuilds the mipmaps
  // once, which on a software renderer costs the main thread a few hundred milliseconds.
  scheduleFlush() {
    if (this.flushTimer) return;
    this.flushTimer = setTimeout(() => {
      this.flushTimer = null;
      this.flush();
    }, FLUSH_INTERVAL_MS);
  }

  flush() {
    if (this.disposed) return;
    const began = performance.now();
    let copied = 0;
    for (const target of this.targets.values()) copied += target.flush();
    if (!copied) return;
    this.o.onTiles?.(copied);
    const ms = performance.now() - began;
    this.flushes.count += 1;
    this.flushes.maxMs = Math.max(this.flushes.maxMs, ms);
    this.flushes.totalMs += ms;
  }

  // When the last tile must have arrived: the deadline less what the final batch's copy will take and
  // the longest the main thread has kept a callback waiting (an abort at the deadline waits as long).
  tileDeadlineMs() {
    return this.deadlineMs - Math.max(MIN_FINISH_RESERVE_MS, 1.5 * (this.flushes.maxMs + this.lag.maxMs));
  }

  finish(T0, streamed = null) {
    this.lag.stop();
    const texture = streamed ?? (T0 > 0 ? this.scheduler.report(T0) : null);
    this.report = {
      level: { ...(this.levelReport ?? { wanted: null, reached: this.ext.fallbackLevel }), steps: [...(this.levelReport?.steps ?? [])], triangles: this.refiner?.drawnTriangles() ?? null },
      policy: this.o.policy === 'progressive' && !this.readsStream ? 'rd' : this.o.policy, // the policy that ran
      timeLimit: this.o.timeLimit,
      finishedAt: (performance.now() - this.o.startedAt) / 1000,
      tables: { bytes: this.tablesBytes ?? 0, byRange: !this.transport.rangeRefused },
      packsRefused: this.transport.rangeRefused,
      bytesReceived: this.transport.bytesReceived,
      requests: this.transport.requests,
      decodeFailures: this.decodeFailures,
      problems: [...this.problems],
      flushes: this.flushes,
      mainThreadLagMs: this.lag.maxMs,
      texture,
    };
    this.o.onComplete?.(this.report);
    this.followCamera();
  }

  /** Stops the stream and frees what it holds: the full-size textures (materials show the core's again) and the scheduler. */
  dispose() {
    this.disposed = true;
    clearTimeout(this.flushTimer);
    this.lag.stop();
    this.unfollowCamera?.();
    for (const target of this.targets.values()) target.dispose();
    this.targets.clear();
    this.scheduler?.dispose();
  }
}

// How late the main thread runs a callback: a timer every LAG_PROBE_MS notes how far past its time it fired
// (a frame drawn by a software renderer, say), since a request's abort at its deadline waits as long.
const LAG_PROBE_MS = 50;
class MainThreadLag {
  constructor() {
    this.maxMs = 0;
    this.timer = null;
  }

  start() {
    const probe = (due) => {
      this.timer = setTimeout(() => {
        this.maxMs = Math.max(this.maxMs, performance.now() - due);
        probe(performance.now() + LAG_PROBE_MS);
      }, LAG_PROBE_MS);
    };
    probe(performance.now() + LAG_PROBE_MS);
  }

  stop() {
    clearTimeout(this.timer);
    this.timer = null;
  }
}

// The browser's timing of every file of the bundle fetched so far (PerformanceResourceTiming).
function bundleEntries(base) {
  return globalThis.performance?.getEntriesByType?.('resource')?.filter((e) => e.name.startsWith(base) && e.encodedBodySize > 0) ?? [];
}

// (bytes, seconds) of each of the core's files as the browser fetched them, for the link model.
function coreSamples(base) {
  return bundleEntries(base).map((e) => [e.encodedBodySize, Math.max(1e-6, (e.responseEnd - e.requestStart) / 1000)]);
}

// Bytes per second the core's own files came at (PerformanceResourceTiming), or null.
function measuredBeta0(base) {
  const entries = bundleEntries(base);
  if (entries.length === 0) return null;
  const bytes = entries.reduce((sum, e) => sum + e.encodedBodySize, 0);
  const span = (Math.max(...entries.map((e) => e.responseEnd)) - Math.min(...entries.map((e) => e.requestStart))) / 1000;
  return span > 0 ? bytes / span : null;
}
