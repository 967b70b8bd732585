#!/usr/bin/env python3
"""The time limit on the user's clock: `texmesh-gltf stream` against a paced HTTP server on 127.0.0.1,
timed from outside the process with the wall clock, from the process's start to its exit (by then the GLB
and the report are on disk). Every GLB written, partial ones included, must pass the Khronos validator.

Cases: constant 25 KB/s and 50 KB/s with a 10 s limit (exit within the limit plus 2%); the server killed
at 3 s (a valid GLB of what arrived, exit 4); a server that drips one byte per second (exit by the limit);
SIGINT during the mesh phase (exit 130 with a valid GLB); the progressive stream at 50 and 100 KB/s (a
prefix of it by the limit).

Usage: deadline_test.py CLI BUNDLES OUT [--table FILE TRACES]   (exit 77 = skipped: no bundles)
With --table it also streams at 25/50/100/200/1000 KB/s and over every two-column trace scaled to a
50 KB/s mean, and writes the Markdown table of docs/streaming.md to FILE.
"""
import glob
import json
import re
import os
import shutil
import signal
import subprocess
import sys
import time

from streaming import Checks, script_server, validate_glb

cli, bundles, out = sys.argv[1:4]
table_file = sys.argv[sys.argv.index("--table") + 1] if "--table" in sys.argv else None
traces = sys.argv[sys.argv.index("--table") + 2] if "--table" in sys.argv else None
root = os.path.join(bundles, "Maria-gltf")
if not os.path.isdir(root):
    print(f"SKIP: no bundles at {bundles} (the shared test data is absent)")
    sys.exit(77)
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
c = Checks()
LIMIT = 10.0


def paced_server(*args):
    return script_server("paced_server.py", bundles, args)


def timed_stream(port, name, limit=LIMIT, extra=(), interrupt_at=None, core="Maria-gltf/Maria.gltf"):
    """Runs the client; returns (exit code, wall seconds from its start to its exit, report or None, stderr)."""
    glb, report = os.path.join(out, f"{name}.glb"), os.path.join(out, f"{name}.json")
    cmd = [cli, "stream", f"http://127.0.0.1:{port}/{core}", "-o", glb, "--report", report, "--time-limit", f"{limit}s", *extra]
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if interrupt_at is not None:
        time.sleep(interrupt_at)
        proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=limit * 3 + 10)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        return "hang", time.monotonic() - start, None, err
    wall = time.monotonic() - start
    data = None
    if os.path.exists(report):
        with open(report) as f:
            data = json.load(f)
    return proc.returncode, wall, data, err.strip()


def check_glb(name, what):
    ok, summary = validate_glb(os.path.join(out, f"{name}.glb"))
    c.expect(ok, f"{what}: the written GLB passes the Khronos validator ({summary})")


rows = []
for rate in (25e3, 50e3):
    name = f"rate-{int(rate / 1000)}"
    with paced_server("--rate", str(rate)) as (port, _):
        code, wall, r, err = timed_stream(port, name)
    c.expect(code == 0 and r is not None, f"{rate / 1000:.0f} KB/s: exit 0 ({code}: {err[-300:]})")
    c.expect(wall <= LIMIT * 1.02, f"{rate / 1000:.0f} KB/s: wall clock {wall:.2f} s within the {LIMIT:.0f} s limit + 2%")
    if r:
        check_glb(name, f"{rate / 1000:.0f} KB/s")

# The progressive stream (the GLB bundle has one), cut by the deadline: its runs are sized to the time
# left, and the one the deadline cuts keeps its whole steps (at 25 KB/s the core alone takes the limit).
for rate in (50e3, 100e3):
    name = f"progressive-{int(rate / 1000)}"
    with paced_server("--rate", str(rate)) as (port, _):
        code, wall, r, err = timed_stream(port, name, extra=("--policy", "progressive"), core="Maria-glb/Maria.glb")
    c.expect(code == 0 and r is not None and r["policy"] == "progressive", f"progressive at {rate / 1000:.0f} KB/s: exit 0 ({code}: {err[-300:]})")
    c.expect(wall <= LIMIT * 1.02, f"progressive at {rate / 1000:.0f} KB/s: wall clock {wall:.2f} s within the {LIMIT:.0f} s limit + 2%")
    if r:
        t = r["texture"]
        c.expect(0 < t.get("streamSteps", 0) < t.get("streamStepCount", 0), f"progressive at {rate / 1000:.0f} KB/s: a prefix of the stream ({t.get('streamSteps')} of {t.get('streamStepCount')} steps)")
        check_glb(name, f"progressive at {rate / 1000:.0f} KB/s")

with paced_server("--rate", "100000", "--die-after", "3") as (port, _):
    code, wall, r, err = timed_stream(port, "killed")
c.expect(code == 4 and r is not None and r["status"] == "source failed" and r["problems"],
         f"server gone at 3 s: exit 4 and a report of what is missing ({code}: {err[-300:]})")
c.expect(wall <= LIMIT * 1.02, f"server gone at 3 s: wall clock {wall:.2f} s within the limit")
if r:
    check_glb("killed", "server gone at 3 s")

with paced_server("--drip") as (port, _):
    code, wall, r, err = timed_stream(port, "drip")
c.expect(code == 2 and r is None and not os.path.exists(os.path.join(out, "drip.glb")), f"1 byte/s server: exit 2, nothing written (no core) ({code}: {err[-200:]})")
c.expect(wall <= LIMIT * 1.02, f"1 byte/s server: the client gave up by the limit ({wall:.2f} s)")

# At 50 KB/s the core (240 KB) is in after about 5 s; with a 30 s limit the finer levels follow until ~12 s.
with paced_server("--rate", "50000") as (port, _):
    code, wall, r, err = timed_stream(port, "interrupted", limit=30, interrupt_at=7.0)
c.expect(code == 130 and r is not None and r["status"] == "interrupted" and "texture" in r,
         f"SIGINT at 7 s (mesh phase): exit 130 with what arrived ({code}: {err[-300:]})")
c.expect(wall < 8.5, f"SIGINT: the client stopped at once ({wall:.2f} s)")
if r:
    check_glb("interrupted", "SIGINT")


def row(label, code, wall, r):
    if not r:
        return f"| {label} | exit {code} | {wall:.2f} | - | - | - | - |"
    t = r["texture"]
    return (f"| {label} | {code} | {wall:.2f} ({(wall - LIMIT) / LIMIT * 100:+.1f}%) | {r['mesh']['seconds'] / LIMIT * 100:.0f}% | "
            f"{r['level']['reached']} of {r['level']['wanted']} | {t.get('bytes', 0) / 1000:.0f} | {t.get('delivered', 0)} / {t.get('tilesInPlan', '-')} |")


if table_file:
    lines = ["| link | exit | wall s (vs limit) | mesh share | level reached | texture KB | tiles |", "|---|---|---|---|---|---|---|"]
    for rate in (25e3, 50e3, 100e3, 200e3, 1000e3):
        with paced_server("--rate", str(rate)) as (port, _):
            code, wall, r, _ = timed_stream(port, f"table-{int(rate)}")
        lines.append(row(f"{rate / 1000:.0f} KB/s", code, wall, r))
    for trace in sorted(glob.glob(os.path.join(traces, "*", "*"))):
        if re.match(r"(README|COPYING|LICENSE)", os.path.basename(trace)):
            continue
        with paced_server("--trace", trace, "--trace-mean", "50000") as (port, _):
            code, wall, r, _ = timed_stream(port, f"table-{os.path.basename(trace)}")
        lines.append(row(f"{os.path.basename(trace)} at 50 KB/s mean", code, wall, r))
    with open(table_file, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))

print(json.dumps({"failures": c.failures}))
c.exit()
