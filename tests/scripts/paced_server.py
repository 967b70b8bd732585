#!/usr/bin/env python3
"""A static HTTP/1.1 server on 127.0.0.1 whose output is paced like a slow link, for the wall-clock tests.

Every byte of every response (all connections together, as one access link) passes one token bucket
filled at --rate bytes per second, or at the rate a bandwidth trace gives at each moment (--trace: two
columns "seconds Mbit/s", or a Mahimahi delivery log, one line per 1500-byte packet opportunity in
milliseconds, taken in 100 ms bins), the trace looping. Range requests are honoured (206), keep-alive
included.

--drip: one byte per second, whatever the rate (a server that holds a client forever).
--die-after S: the process exits S seconds after its first request (a server that goes away).
--no-range: Range headers are ignored (200 and the whole file), as python3 -m http.server does.
--unpaced PREFIX: paths under PREFIX leave at full speed (a page's own scripts, cached or from a CDN).

Writes its port to --port-file once listening.
"""
import argparse
import bisect
import mimetypes
import os
import re
import sys
import threading
import time

from loopback_http import StaticHandler, serve

RANGE = re.compile(r"bytes=(\d+)-(\d*)$")


class Link:
    """A token bucket shared by every connection; `take` blocks until `n` bytes may leave."""

    def __init__(self, rate, trace):
        self.rate, self.trace = rate, trace
        self.lock = threading.Lock()
        self.start = time.monotonic()
        self.sent_until = self.start  # when the link is next free

    def finish_time(self, t, n):
        """When `n` bytes that start leaving at link time `t` have left, the rate changing as the trace does
        (a stretch of rate 0, an outage, carries nothing)."""
        if not self.trace:
            return t + n / self.rate
        times, rates, period = self.trace
        while True:
            base = t - t % period
            k = bisect.bisect_right(times, t - base) - 1
            end = base + (times[k + 1] if k + 1 < len(times) else period)
            rate = rates[k]
            if rate > 0 and n <= rate * (end - t):
                return t + n / rate
            n -= rate * (end - t)
            t = end

    def take(self, n):
        with self.lock:
            now = time.monotonic()
            begin = max(now, self.sent_until)
            self.sent_until = self.start + self.finish_time(begin - self.start, n)
            wait = self.sent_until - now
        if wait > 0:
            time.sleep(wait)


MAHIMAHI_BIN = 0.1  # seconds: a delivery log's packets are counted per bin
MAHIMAHI_PACKET = 1500  # bytes per delivery opportunity


def load_trace(path, mean=None):
    """(segment start times from 0, bytes per second of each, the loop's period), the rates scaled to a
    time-weighted `mean` in bytes per second when given."""
    rows = [line.split() for line in open(path) if line.strip()]
    if rows and all(len(r) == 1 for r in rows):  # Mahimahi: one millisecond timestamp per packet
        stamps = [int(r[0]) / 1000 for r in rows]
        bins = [0] * (int(stamps[-1] / MAHIMAHI_BIN) + 1)
        for s in stamps:
            bins[int(s / MAHIMAHI_BIN)] += 1
        times = [i * MAHIMAHI_BIN for i in range(len(bins))]
        rates = [c * MAHIMAHI_PACKET / MAHIMAHI_BIN for c in bins]
        period = len(bins) * MAHIMAHI_BIN
    else:
        times = [float(r[0]) for r in rows if len(r) >= 2]
        rates = [float(r[1]) * 1e6 / 8 for r in rows if len(r) >= 2]
        times = [t - times[0] for t in times]
        # The last row's rate holds until the loop: as long as the row before it.
        period = times[-1] + (times[-1] - times[-2] if len(times) > 1 else 1.0)
    if mean is not None:
        ends = times[1:] + [period]
        own = sum(r * (e - t) for r, t, e in zip(rates, times, ends)) / period
        if not own > 0:
            sys.exit(f"paced_server: {path}: the trace carries nothing")
        rates = [r * mean / own for r in rates]
    return times, rates, period


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--port-file", required=True)
    ap.add_argument("--rate", type=float, default=50e3, help="bytes per second")
    ap.add_argument("--trace", help="a trace to follow instead of --rate: two columns (seconds, Mbit/s) or a Mahimahi log")
    ap.add_argument("--trace-mean", type=float, help="scale the trace to this time-weighted mean, bytes per second")
    ap.add_argument("--drip", action="store_true")
    ap.add_argument("--die-after", type=float)
    ap.add_argument("--no-range", action="store_true")
    ap.add_argument("--unpaced", action="append", default=[])
    args = ap.parse_args()
    root = os.path.realpath(args.root)
    link = Link(1.0 if args.drip else args.rate, load_trace(args.trace, args.trace_mean) if args.trace else None)
    first_request = []

    class Handler(StaticHandler):
        def do_GET(self):
            if args.die_after is not None and not first_request:
                first_request.append(True)
                threading.Timer(args.die_after, lambda: os._exit(0)).start()
            path = self.request_path()
            body = self.file_bytes(path)
            self.paced = not any(path.startswith(p) for p in args.unpaced)
            self.content_type = mimetypes.guess_type(path)[0] or "application/octet-stream"
            if body is None:
                return self.send_body(404, b"not found", None)
            m = None if args.no_range else RANGE.match(self.headers.get("Range", ""))
            if m:
                first = int(m.group(1))
                last = int(m.group(2)) if m.group(2) else len(body) - 1
                if first >= len(body) or last < first:
                    return self.send_body(416, b"", None)
                last = min(last, len(body) - 1)
                return self.send_body(206, body[first:last + 1], f"bytes {first}-{last}/{len(body)}")
            return self.send_body(200, body, None)

        def send_body(self, status, body, content_range):
            self.send_response(status)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Content-Type", getattr(self, "content_type", "application/octet-stream"))
            if content_range:
                self.send_header("Content-Range", content_range)
            self.end_headers()
            self.wfile.flush()
            chunk = 1 if args.drip else 1460
            try:
                for i in range(0, len(body), chunk):
                    piece = body[i:i + chunk]
                    if getattr(self, "paced", True):
                        link.take(len(piece))
                    self.wfile.write(piece)
                    self.wfile.flush()
            except (BrokenPipeError, ConnectionResetError):
                self.close_connection = True

    Handler.root = root
    serve(Handler, args.port_file)


if __name__ == "__main__":
    sys.exit(main())
