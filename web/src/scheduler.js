// The scheduler the CLI uses, compiled to WebAssembly (web/wasm/scheduler_api.cpp), behind a small class.
// Every decision (level, table ranges, the tile plan, which tile at which quality next) is made in C++;
// this file only moves bytes and JSON across the boundary.
import createTexmeshScheduler from '../dist/texmesh_scheduler.mjs';

let modulePromise = null;

/** Loads the WebAssembly module once per page (or Node.js process). */
export function loadSchedulerModule(options = {}) {
  modulePromise ??= createTexmeshScheduler(options);
  return modulePromise;
}

export class TexmeshScheduler {
  /** @param {object} wasm the module from loadSchedulerModule() @param {Uint8Array} coreBytes the .gltf or .glb */
  constructor(wasm, coreBytes, name = 'the bundle') {
    this.wasm = wasm;
    this.handle = this.#withBytes(coreBytes, (ptr, len) => this.#withString(name, (n) => wasm._tm_open(ptr, len, n)));
    if (!this.handle) throw new Error(this.#error());
  }

  /** The coarsest level whose geometric error projects below `pixelThreshold` pixels at `distance` (<= 0: framing the core). */
  chooseLevel(distance, fovYDegrees, viewportHeight, pixelThreshold) {
    return this.wasm._tm_choose_level(this.handle, distance, fovYDegrees, viewportHeight, pixelThreshold);
  }

  /**
   * The next mesh step (the CLI's rule): {level (or null), estimate, buffers: [{index, uri, byteLength}]}.
   * `compressed`: the page decodes EXT_meshopt_compression, so the step names the compressed copies.
   */
  meshStep(current, wanted, held, samples, beta0, seconds, compressed = false) {
    return this.#withString(JSON.stringify(held), (h) =>
      this.#withString(JSON.stringify(samples), (sm) =>
        this.#json(this.wasm._tm_mesh_step(this.handle, current, wanted, h, sm, beta0, seconds, compressed ? 1 : 0)),
      ),
    );
  }

  /**
   * {uri, byteLength, ranges: [[offset, length]]}: what to fetch of the tables buffer for `level`;
   * `progressive`: also the progressive stream's tables, when every texture has the stream.
   */
  tableRanges(level, rateDistortion, progressive = false) {
    return this.#json(this.wasm._tm_table_ranges(this.handle, level, rateDistortion ? 1 : 0, progressive ? 1 : 0));
  }

  /** The progressive stream of every texture (web/wasm/scheduler_api.cpp, tm_stream_plan), or null without one. */
  streamPlan() {
    return this.#json(this.wasm._tm_stream_plan(this.handle));
  }

  /** The report of a read of the stream, from its events: the fields `texmesh-gltf stream` writes under "texture". */
  streamReport(level, T0, beta0, events) {
    return this.#withString(JSON.stringify(events), (e) => this.#json(this.wasm._tm_stream_report(this.handle, level, T0, beta0, e)));
  }

  /** The tables buffer at its declared length, the ranges above filled in. */
  setTables(bytes) {
    if (!this.#withBytes(bytes, (ptr, len) => this.wasm._tm_set_tables(this.handle, ptr, len))) throw new Error(this.#error());
  }

  /** Plans the texture phase: `T0` seconds, `beta0` bytes per second. Returns the number of tiles planned. */
  start(level, policy, T0, beta0) {
    const n = this.#withString(policy, (p) => this.wasm._tm_start(this.handle, level, p, T0, beta0));
    if (n < 0) throw new Error(this.#error());
    return n;
  }

  /** The next request `elapsed` seconds into the texture phase, or null when the texture is done. */
  next(elapsed) {
    return this.#json(this.wasm._tm_next(this.handle, elapsed));
  }

  /** The pending tile arrived after `actualSeconds`. */
  completed(actualSeconds) {
    if (!this.wasm._tm_completed(this.handle, actualSeconds)) throw new Error(this.#error());
  }

  /** The pending tile failed, or was cancelled ("cancelled at the deadline"), after `spentSeconds`. */
  failed(spentSeconds, reason) {
    if (!this.#withString(reason, (r) => this.wasm._tm_failed(this.handle, spentSeconds, r))) throw new Error(this.#error());
  }

  /** The texture phase's report: the fields `texmesh-gltf stream` writes under "texture". */
  report(T0) {
    return this.#json(this.wasm._tm_report(this.handle, T0));
  }

  dispose() {
    if (this.handle) this.wasm._tm_close(this.handle);
    this.handle = 0;
  }

  #error() {
    return this.wasm.UTF8ToString(this.wasm._tm_last_error());
  }

  #json(ptr) {
    const text = this.wasm.UTF8ToString(ptr);
    if (text === 'null') {
      const why = this.#error();
      if (why) throw new Error(why);
      return null;
    }
    return JSON.parse(text);
  }

  #withBytes(bytes, use) {
    const ptr = this.wasm._malloc(Math.max(1, bytes.length));
    try {
      this.wasm.HEAPU8.set(bytes, ptr);
      return use(ptr, bytes.length);
    } finally {
      this.wasm._free(ptr);
    }
  }

  #withString(text, use) {
    const size = this.wasm.lengthBytesUTF8(text) + 1;
    const ptr = this.wasm._malloc(size);
    try {
      this.wasm.stringToUTF8(text, ptr, size);
      return use(ptr);
    } finally {
      this.wasm._free(ptr);
    }
  }
}
