// A bandwidth trace of ../shared/data/traces as a piecewise-constant link, for the tests that drive the
// browser runtime's scheduler without a browser: two columns "seconds Mbit/s" (Pensieve style), or
// Mahimahi's one millisecond timestamp per 1500-byte delivery opportunity (binned into 100 ms steps).
import fs from 'node:fs';

export class TraceLink {
  constructor(times, rates) {
    this.times = times; // segment starts, times[0] = 0, the last one the period
    this.rates = rates; // bytes per second of each segment
  }

  static load(path, meanBytesPerSecond) {
    const lines = fs.readFileSync(path, 'utf8').split('\n').map((l) => l.trim()).filter((l) => l && !l.startsWith('#'));
    const cols = lines[0].split(/\s+/).length;
    let times = [], rates = [];
    if (cols >= 2) {
      for (const l of lines) {
        const [t, mbit] = l.split(/\s+/).map(Number);
        times.push(t);
        rates.push((mbit * 1e6) / 8);
      }
      const t0 = times[0];
      times = times.map((t) => t - t0);
      const step = times.length > 1 ? times[times.length - 1] / (times.length - 1) : 1;
      times.push(times[times.length - 1] + step);
    } else {
      const bin = 100; // ms
      const stamps = lines.map(Number);
      const bins = new Array(Math.floor(stamps[stamps.length - 1] / bin) + 1).fill(0);
      for (const s of stamps) bins[Math.floor(s / bin)] += 1500;
      times = bins.map((_, i) => (i * bin) / 1000);
      times.push((bins.length * bin) / 1000);
      rates = bins.map((b) => b / (bin / 1000));
    }
    const link = new TraceLink(times, rates);
    const mean = link.bytesBetween(0, link.period()) / link.period();
    if (!(mean > 0)) throw new Error(`${path}: the trace carries no data`);
    return new TraceLink(times, rates.map((r) => Math.max(r * (meanBytesPerSecond / mean), 1)));
  }

  period() {
    return this.times[this.times.length - 1];
  }

  rateAt(t) {
    return this.rates[this.#segment(t)];
  }

  bytesBetween(from, to) {
    let bytes = 0;
    this.#walk(from, (t, end, rate) => {
      const stop = Math.min(end, to);
      bytes += (stop - t) * rate;
      return stop >= to;
    });
    return bytes;
  }

  /** Seconds `bytes` take to cross the link from `start`. */
  transferSeconds(start, bytes) {
    let left = bytes, finish = start;
    this.#walk(start, (t, end, rate) => {
      const can = (end - t) * rate;
      if (can >= left) {
        finish = t + left / rate;
        return true;
      }
      left -= can;
      return false;
    });
    return finish - start;
  }

  // Calls visit(t, end, rate) for each constant stretch from `from` on, segment by segment (by index, so
  // rounding can never stall it), until visit returns true.
  #walk(from, visit) {
    const period = this.period();
    let lap = Math.floor(from / period);
    let k = this.#segment(from);
    let t = from;
    for (;;) {
      const end = lap * period + this.times[k + 1];
      if (end > t && visit(t, end, this.rates[k])) return;
      t = Math.max(t, end);
      if (++k === this.rates.length) {
        k = 0;
        ++lap;
      }
    }
  }

  // The segment holding time t (looping): the last k with times[k] <= t, by bisection.
  #segment(t) {
    const local = t % this.period();
    let lo = 0, hi = this.rates.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.times[mid] <= local) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }
}
