// The page's side of the link: fetch with a Range header on packs (falling back to tile files when the
// host answers 200), an AbortController at each request's deadline, and the wall-clock time each request
// took (what the scheduler learns from, as the CLI's transport reports it).

/** The fault of a request aborted at its deadline (the CLI's word for it, which the scheduler's report keeps). */
export const CANCELLED = 'cancelled at the deadline';

/** One fetched resource: its bytes, or why not, and how long it took. */
export class FetchOutcome {
  constructor(bytes, seconds, error = null, rangeIgnored = false) {
    this.cutShort = null; // an answer the deadline cut: the bytes that came (requests with keepPrefix)
    this.bytes = bytes;
    this.seconds = seconds;
    this.error = error;
    this.rangeIgnored = rangeIgnored;
  }
}

export class TileTransport {
  /** @param {string} base the bundle's URL prefix (the core's folder, ending in '/') */
  constructor(base, { fetchImpl = globalThis.fetch.bind(globalThis) } = {}) {
    this.base = base;
    this.fetch = fetchImpl;
    this.rangeRefused = false; // set once a host answers a range request with the whole file
    this.bytesReceived = 0;
    this.requests = 0;
    // PerformanceResourceTiming keeps 250 entries by default; a bundle's tiles are more.
    globalThis.performance?.setResourceTimingBufferSize?.(100000);
  }

  url(uri) {
    return new URL(uri, this.base).href;
  }

  /**
   * GET `uri` (optionally bytes [offset, offset + length)), given up at `deadlineMs` (performance.now()).
   * A range request answered with 200 is aborted at once and reported as rangeIgnored. `keepPrefix`: the
   * body is read as it comes, and an answer the deadline cuts short keeps what came (`cutShort`).
   */
  async get(uri, { offset = null, length = null, deadlineMs = Infinity, keepPrefix = false } = {}) {
    const started = performance.now();
    const controller = new AbortController();
    const wait = deadlineMs - started;
    if (wait <= 0) return new FetchOutcome(null, 0, CANCELLED);
    const timer = Number.isFinite(wait) ? setTimeout(() => controller.abort(), wait) : null;
    const headers = offset !== null ? { Range: `bytes=${offset}-${offset + length - 1}` } : {};
    ++this.requests;
    try {
      const response = await this.fetch(this.url(uri), { headers, signal: controller.signal, cache: 'no-store' });
      if (offset !== null && response.status === 200) {
        controller.abort();
        this.rangeRefused = true;
        return new FetchOutcome(null, (performance.now() - started) / 1000, 'the host ignores Range', true);
      }
      if (!response.ok) return new FetchOutcome(null, (performance.now() - started) / 1000, `HTTP ${response.status}`);
      const bytes = keepPrefix ? await this.#readKeepingPrefix(response, controller, started) : new Uint8Array(await response.arrayBuffer());
      if (bytes instanceof FetchOutcome) return bytes;
      this.bytesReceived += bytes.length;
      if (length !== null && bytes.length !== length) {
        return new FetchOutcome(null, (performance.now() - started) / 1000, `${bytes.length} bytes where ${length} were due`);
      }
      return new FetchOutcome(bytes, (performance.now() - started) / 1000);
    } catch (e) {
      const seconds = (performance.now() - started) / 1000;
      return new FetchOutcome(null, seconds, controller.signal.aborted ? CANCELLED : String(e.message ?? e));
    } finally {
      if (timer !== null) clearTimeout(timer);
    }
  }

  // The body chunk by chunk; at an abort, what came so far, as a failed outcome that keeps it.
  async #readKeepingPrefix(response, controller, started) {
    const chunks = [];
    let size = 0;
    const reader = response.body.getReader();
    try {
      for (;;) {
        const { done, value } = await reader.read();
        if (done) break;
        chunks.push(value);
        size += value.length;
      }
    } catch (e) {
      const outcome = new FetchOutcome(null, (performance.now() - started) / 1000, controller.signal.aborted ? CANCELLED : String(e.message ?? e));
      outcome.cutShort = concatenate(chunks, size);
      this.bytesReceived += size;
      return outcome;
    }
    return concatenate(chunks, size);
  }

  /** A tile as the scheduler's request names it: from its pack by Range while the host honours it, else its own file. */
  async tile(request, deadlineMs) {
    let spent = 0;
    if (request.packUri && !this.rangeRefused) {
      const got = await this.get(request.packUri, { offset: request.offset, length: request.bytes, deadlineMs });
      if (!got.rangeIgnored) return got;
      spent = got.seconds; // the refused range cost this tile time all the same
    }
    if (!request.tileUri) return new FetchOutcome(null, spent, 'the bundle has packs only and the host ignores Range');
    const got = await this.get(request.tileUri, { length: request.bytes, deadlineMs });
    got.seconds += spent;
    return got;
  }
}

function concatenate(chunks, size) {
  const out = new Uint8Array(size);
  let at = 0;
  for (const chunk of chunks) out.set(chunk, at), (at += chunk.length);
  return out;
}
