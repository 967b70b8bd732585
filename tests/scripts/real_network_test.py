#!/usr/bin/env python3
"""The stream command over a real, shaped network: a private network namespace whose loopback is shaped
by Linux tc (a token bucket whose rate follows a bandwidth trace, changed at every trace step), a real
static server inside it (nginx with Range support, then python3 -m http.server without), and the CLI
streaming a converted bundle from it. Expectations: |Pi|/T0 at most 2 %, the time limit kept, the
report's totals recomputable, and received.glb valid for the Khronos glTF-Validator. The namespace, the
shaper and the servers are removed whatever happens.

Usage: real_network_test.py CLI BUNDLES TRACES OUT   (exit 77 = skipped: no bundles, or no namespaces here)
"""
import contextlib
import os
import shutil
import subprocess
import sys
import threading
import time

from streaming import Checks, check_report, nginx_server, python_http_server, stream, validate_glb

cli, bundles, traces, out = sys.argv[1:5]
bundle = "Maria-gltf/Maria.gltf"
if not os.path.exists(os.path.join(bundles, bundle)):
    print(f"SKIP: no bundle {bundle} in {bundles} (the shared test data is absent)")
    sys.exit(77)
TRACE = os.path.join(traces, "fcc", "trace_7289_http---www.yahoo.com")
LIMIT = 20.0
PORT = 8080  # inside the private namespace: nothing else listens there


def sh(*cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def load_trace(path):
    """Two-column traces: seconds, Mbit/s."""
    steps = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2:
                steps.append((float(parts[0]), float(parts[1])))
    return steps


def tbf(ns, verb, mbps):
    rate_bytes = mbps * 1e6 / 8
    burst = max(3200, int(rate_bytes * 0.005))  # a few packets: the shape shows at tile scale
    return sh("ip", "netns", "exec", ns, "tc", "qdisc", verb, "dev", "lo", "root", "tbf", "rate", f"{int(mbps * 1e6)}bit",
              "burst", str(burst), "latency", "2s")


class Shaper(threading.Thread):
    """Changes the token bucket's rate at each step of the trace, looping it, until stopped."""

    def __init__(self, ns, steps):
        super().__init__(daemon=True)
        self.ns, self.steps, self.stop = ns, steps, threading.Event()
        self.errors = []

    def run(self):
        period = self.steps[-1][0] + (self.steps[-1][0] - self.steps[-2][0] if len(self.steps) > 1 else 1.0)
        start = time.monotonic()
        lap = 0
        while not self.stop.is_set():
            for t, mbps in self.steps:
                wait = start + lap * period + t - time.monotonic()
                if wait > 0 and self.stop.wait(wait):
                    return
                r = tbf(self.ns, "change", max(mbps, 0.01))
                if r.returncode != 0:
                    self.errors.append(r.stderr.strip())
            lap += 1


@contextlib.contextmanager
def shaped_namespace(name, first_mbps):
    made = sh("ip", "netns", "add", name)
    if made.returncode != 0:
        raise PermissionError(made.stderr.strip())
    try:
        for cmd in (["ip", "link", "set", "lo", "mtu", "1500"], ["ip", "link", "set", "lo", "up"]):
            r = sh("ip", "netns", "exec", name, *cmd)
            if r.returncode != 0:
                raise RuntimeError(r.stderr.strip())
        r = tbf(name, "add", first_mbps)
        if r.returncode != 0:
            raise PermissionError("tc: " + r.stderr.strip())
        yield ["ip", "netns", "exec", name]
    finally:
        sh("ip", "netns", "del", name)


steps = load_trace(TRACE)
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
c = Checks()
for label, server in (("nginx", nginx_server), ("python http.server", python_http_server)):
    ns = f"texmesh-{os.getpid()}-{label.split()[0]}"
    try:
        with shaped_namespace(ns, steps[0][1]) as inside:
            with server(bundles, PORT, prefix=inside):
                shaper = Shaper(ns, steps)
                shaper.start()
                try:
                    glb, report = os.path.join(out, f"{label.split()[0]}.glb"), os.path.join(out, f"{label.split()[0]}.json")
                    code, err, r = stream(cli, f"http://127.0.0.1:{PORT}/{bundle}", glb, report, ["--time-limit", f"{LIMIT}s"], prefix=inside, timeout=120)
                finally:
                    shaper.stop.set()
                    shaper.join()
    except PermissionError as e:
        print(f"SKIP: cannot make a shaped network namespace here ({e}); needs root with ip netns and tc")
        sys.exit(77)
    c.expect(not shaper.errors, f"{label}: tc followed the trace ({len(steps)} steps{'; ' + shaper.errors[0] if shaper.errors else ''})")
    if not c.expect(code == 0 and r is not None, f"{label}: stream exit 0 ({err})"):
        continue
    check_report(c, r, label, LIMIT)
    t = r["texture"]
    print(f"     {label}: mesh {r['mesh']['seconds']:.2f} s, T0 {t['T0']:.2f} s, beta0 {t['beta0'] / 1000:.1f} KB/s, {t['delivered']}/{t['tilesInPlan']} tiles, "
          f"mean quality {t['meanQuality']:.1f}, Pi {t['Pi']:+.3f} s ({t['PiPercent']:+.2f} %), packs: {t['packs']}")
    c.expect(abs(t["PiPercent"]) <= 2.0, f"{label}: |Pi|/T0 = {abs(t['PiPercent']):.2f} % <= 2 %")
    c.expect(r["total"]["seconds"] <= LIMIT * 1.005, f"{label}: transfer done in {r['total']['seconds']:.2f} s of the {LIMIT:.0f} s limit")
    ok, summary = validate_glb(glb)
    c.expect(ok, f"{label}: received.glb passes the Khronos glTF-Validator ({summary})")
c.exit()
