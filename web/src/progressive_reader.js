// The progressive stream in the page (spec/README.md, "ProgressiveTiles"): the CLI's progressive client
// (streamer/src/progressive_transfer.cpp) with the browser's parts. The file's order is the plan, so
// there is nothing to schedule: runs of whole steps by Range, each sized to about STREAM_RUN_SECONDS of
// the link as measured so far and never past the time left, the first with the header; the run the
// deadline cuts keeps the whole steps that came. After each run the tiles it reached are assembled from
// all their scans and decoded (createImageBitmap reads progressive JPEGs), in order per tile. A host that
// ignores Range gets one plain request for the file, cut at the deadline the same way.
import { CANCELLED } from './tile_transport.js';

export const STREAM_RUN_SECONDS = 0.5; // the CLI's kStreamRunSeconds
const MAX_FAILURES = 3; // the CLI's kMaxTileAttempts, for the stream's requests
const FIRST_BACKOFF_S = 0.1;

/** A tile's progressive JPEG: its strip's frame and, per scan, the strip's markers and the tile's data (all from the spec). */
export function progressiveTileJpeg(header, strip, scans) {
  let size = strip.frame[1] + 2;
  scans.forEach((data, k) => (size += strip.scanMarkers[k][1] + data.length));
  const out = new Uint8Array(size);
  let at = 0;
  const put = (bytes) => {
    out.set(bytes, at);
    at += bytes.length;
  };
  put(header.subarray(strip.frame[0], strip.frame[0] + strip.frame[1]));
  scans.forEach((data, k) => {
    const [offset, length] = strip.scanMarkers[k];
    put(header.subarray(offset, offset + length));
    put(data);
  });
  put(new Uint8Array([0xff, 0xd9]));
  return out;
}

// Whether every strip's shared bytes lie in the header that came.
function headerHoldsStrips(texture, header) {
  const inside = ([offset, length]) => offset + length <= header.length;
  return texture.strips.every((s) => inside(s.frame) && s.scanMarkers.every(inside));
}

/**
 * Reads the stream of every texture of `plan` (tm_stream_plan) into the page's targets until the tiles'
 * deadline; `stream` is the TexmeshStream (its transport, targets, deadline and flushes). Returns the
 * events for the report, in their order.
 */
export async function readStream(stream, plan, beta0) {
  const streams = plan.map((texture) => ({ texture, header: null, next: 0, data: texture.rects.map(() => []), scans: texture.rects.map(() => 0) }));
  const events = [];
  const chains = new Map(); // tile key -> its last decode: a tile's states land in their order
  const decodes = [];
  const startMs = performance.now();
  let bytesSeen = 0, secondsSeen = 0, failures = 0;
  let plain = false; // the host ignores Range: plain requests for the whole file from now on
  let done = false; // a plain request brought what it could
  const rate = () => (secondsSeen > 0 ? bytesSeen / secondsSeen : beta0);
  while (!stream.disposed && !done) {
    const now = performance.now();
    const deadlineMs = stream.tileDeadlineMs();
    if (now >= deadlineMs) break;
    // The texture whose next step gains the most per byte; its run ends where another's would gain more.
    let which = -1;
    streams.forEach((s, t) => {
      if (s.next < s.texture.steps.length && (which < 0 || s.texture.steps[s.next][4] > streams[which].texture.steps[streams[which].next][4])) which = t;
    });
    if (which < 0) break;
    const s = streams[which];
    const steps = s.texture.steps;
    const rival = Math.max(-Infinity, ...streams.filter((o, t) => t !== which && o.next < o.texture.steps.length).map((o) => o.texture.steps[o.next][4]));
    const budget = rate() * Math.min((deadlineMs - now) / 1000, STREAM_RUN_SECONDS);
    let end = s.next, runBytes = 0;
    while (end < steps.length && (end === s.next || (runBytes + steps[end][3] <= budget && steps[end][4] >= rival))) runBytes += steps[end++][3];
    const from = s.header ? steps[s.next][2] : 0;
    const to = steps[end - 1][2] + steps[end - 1][3];
    const estimate = (to - from) / rate();
    const began = performance.now();
    let got = plain ? null : await stream.transport.get(s.texture.uri, { offset: from, length: to - from, deadlineMs, keepPrefix: true });
    let gotFrom = from;
    if (plain || got.rangeIgnored) {
      plain = true;
      got = await stream.transport.get(s.texture.uri, { deadlineMs, keepPrefix: true });
      gotFrom = 0;
    }
    const seconds = (performance.now() - began) / 1000;
    const bytes = got.bytes ?? got.cutShort ?? new Uint8Array(0);
    const runStart = (began - startMs) / 1000;
    const event = (tile, fields) => events.push({ texture: which, tile, bytes: 0, start: runStart, est: 0, act: 0, ...fields });
    if (bytes.length === 0) {
      event(steps[s.next][0], { est: estimate, act: seconds, fault: got.error === CANCELLED ? CANCELLED : `stream: ${got.error}`, cancelled: got.error === CANCELLED });
      if (got.error === CANCELLED || ++failures >= MAX_FAILURES) break;
      await new Promise((resolve) => setTimeout(resolve, FIRST_BACKOFF_S * 1000 * 2 ** (failures - 1)));
      continue;
    }
    bytesSeen += bytes.length;
    secondsSeen += seconds;
    let at = gotFrom;
    if (!s.header) {
      if (bytes.length < s.texture.headerLength) break; // not even the header came by the deadline
      s.header = bytes.slice(0, s.texture.headerLength);
      at = s.texture.headerLength;
      if (!headerHoldsStrips(s.texture, s.header)) {
        stream.problem(`texture ${which}'s stream: the strips' bytes lie outside its header`);
        break;
      }
    }
    const reached = new Set();
    const runEvents = events.length;
    while (s.next < steps.length && steps[s.next][2] >= at && steps[s.next][2] + steps[s.next][3] <= gotFrom + bytes.length) {
      const [tile, scans, offset, length] = steps[s.next++];
      const data = bytes.subarray(offset - gotFrom, offset - gotFrom + length);
      // The step's data, scan by scan (the tables' sizes).
      let k = s.scans[tile], cut = 0;
      for (; k < scans; ++k) {
        const size = s.texture.scanSizes[tile][k];
        s.data[tile].push(data.subarray(cut, cut + size));
        cut += size;
      }
      // The answer's bytes came in order over the run's time: each step when its bytes did.
      const share = length / bytes.length;
      event(tile, { scans, bytes: length, start: runStart + (seconds * (offset - gotFrom)) / bytes.length, est: estimate * share, act: seconds * share, upgrade: s.scans[tile] > 0 });
      s.scans[tile] = scans;
      reached.add(tile);
    }
    const target = stream.targets.get(which);
    for (const tile of reached) {
      const [x0, y0, width, height] = s.texture.rects[tile];
      const jpeg = progressiveTileJpeg(s.header, s.texture.strips[s.texture.tileStrips[tile]], s.data[tile]);
      const key = `${which}/${tile}`;
      const mine = events.slice(runEvents).filter((e) => e.tile === tile && !e.fault);
      const decoded = (chains.get(key) ?? Promise.resolve()).then(() =>
        target.decode(jpeg, { x0, y0, width, height }).then(
          (d) => (stream.disposed ? d.bitmap.close() : target.add(d)),
          (e) => {
            // Bytes that do not decode keep what was there; the run's steps of the tile did not arrive as a picture.
            ++stream.decodeFailures;
            for (const event of mine) event.fault = `corrupt: ${e?.message ?? e}`;
          },
        ),
      );
      chains.set(key, decoded);
      decodes.push(decoded);
    }
    done = plain;
    stream.scheduleFlush();
    stream.o.onProgress?.({ bytes: stream.transport.bytesReceived, tiles: streams.reduce((n, o) => n + o.scans.filter((c) => c > 0).length, 0), timeLeft: Math.max(0, stream.secondsLeft()) });
    if (!got.bytes) {
      // Cut short: what came of the step begun is lost.
      const left = gotFrom + bytes.length - (s.next < steps.length ? steps[s.next][2] : gotFrom + bytes.length);
      event(s.next < steps.length ? steps[s.next][0] : 0, {
        bytes: Math.max(0, left),
        start: runStart + (seconds * (bytes.length - Math.max(0, left))) / bytes.length,
        est: (estimate * Math.max(0, left)) / (to - from),
        act: (seconds * Math.max(0, left)) / bytes.length,
        fault: CANCELLED,
        cancelled: true,
      });
      break;
    }
  }
  await Promise.all(decodes);
  return events;
}
