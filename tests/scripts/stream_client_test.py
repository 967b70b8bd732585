#!/usr/bin/env python3
"""The stream command end to end on the bundles the convert_scans fixture made: local files, trace replay,
real HTTP servers on 127.0.0.1 (nginx with Range, python3 -m http.server without), injected faults, and
bad arguments. Every report's totals are recomputed from its own per-tile records.

Usage: stream_client_test.py CLI BUNDLES TRACES OUT   (exit 77 = skipped: no bundles)
"""
import filecmp
import glob
import json
import os
import shutil
import sys
import time

from streaming import Checks, check_report, fault_server, free_port, nginx_server, python_http_server, run, stream

cli, bundles, traces, out = sys.argv[1:5]
if not glob.glob(os.path.join(bundles, "*-gltf")):
    print(f"SKIP: no bundles at {bundles} (the shared test data is absent)")
    sys.exit(77)
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
c = Checks()
LIMIT = 10.0


def path(name):
    return os.path.join(out, name)


def all_tiles_at_top(r):
    t = r["texture"]
    return t["delivered"] + t["keptFallback"] == t["tilesInPlan"] and t["dropped"] == 0


# Local files: every scan, both forms; a fast link delivers every tile and leaves time unused.
for bundle in sorted(glob.glob(os.path.join(bundles, "*-gltf", "*.gltf")) + glob.glob(os.path.join(bundles, "*-glb", "*.glb"))):
    name = os.path.basename(os.path.dirname(bundle))
    code, err, r = stream(cli, bundle, path(f"{name}.local.glb"), path(f"{name}.local.json"), ["--time-limit", f"{LIMIT}s"])
    if not c.expect(code == 0 and r is not None, f"local {name}: exit 0 ({err})"):
        continue
    if "tiles" in r["texture"]:
        check_report(c, r, f"local {name}", LIMIT)
        c.expect(all_tiles_at_top(r), f"local {name}: every tile delivered")

maria = os.path.join(bundles, "Maria-gltf", "Maria.gltf")

# Trace replay: deterministic, deadline kept, figures recomputable.
trace = os.path.join(traces, "hsdpa_norway", "norway_bus_11")
reports = []
for run_index in range(2):
    code, err, r = stream(cli, maria, path(f"trace{run_index}.glb"), path(f"trace{run_index}.json"),
                          ["--time-limit", "12s", "--trace", trace, "--trace-offset", "40", "--latency", "0.02"])
    c.expect(code == 0 and r is not None, f"trace replay run {run_index}: exit 0 ({err})")
    reports.append(r)
if all(reports):
    r = reports[0]
    check_report(c, r, "trace replay", 12.0)
    c.expect(r["texture"]["overrunPercent"] == 0, "trace replay: no overrun (deadline policy)")
    c.expect(r["texture"]["delivered"] < r["texture"]["tilesInPlan"] or r["texture"]["minQuality"] < 100, "trace replay: the link is the limit (not every tile at top)")
    c.expect(reports[0] == reports[1] and filecmp.cmp(path("trace0.glb"), path("trace1.glb"), shallow=False), "trace replay: two runs give identical reports and GLBs")
    for policy in ("paper", "static"):
        code, err, rp = stream(cli, maria, path(f"trace-{policy}.glb"), path(f"trace-{policy}.json"),
                               ["--time-limit", "12s", "--trace", trace, "--trace-offset", "40", "--policy", policy])
        c.expect(code == 0 and rp is not None and rp["policy"] == policy, f"trace replay, policy {policy}: exit 0 ({err})")
        if rp:
            check_report(c, rp, f"trace replay, policy {policy}", 12.0)

# Real HTTP servers on loopback: Range where nginx has it, whole-file answers from python3 -m http.server.
local = path("Maria-gltf.local.glb")
for label, server, packs in (("nginx", nginx_server, "range requests"), ("python http.server", python_http_server, "range refused: tile files used")):
    port = free_port()
    with server(bundles, port):
        code, err, r = stream(cli, f"http://127.0.0.1:{port}/Maria-gltf/Maria.gltf", path(f"http-{port}.glb"), path(f"http-{port}.json"), ["--time-limit", f"{LIMIT}s"])
    if not c.expect(code == 0 and r is not None, f"{label}: exit 0 ({err})"):
        continue
    check_report(c, r, label, LIMIT)
    c.expect(r["texture"]["packs"] == packs, f"{label}: tiles fetched by {packs} (report: {r['texture']['packs']})")
    c.expect(all_tiles_at_top(r), f"{label}: every tile delivered")
    if all_tiles_at_top(r) and os.path.exists(local):
        c.expect(filecmp.cmp(local, path(f"http-{port}.glb"), shallow=False), f"{label}: received GLB identical to the local stream's")

# The progressive stream (the GLB bundles carry one) over both servers: runs of Range requests from nginx,
# one plain request from http.server; on a fast link it comes whole, the same picture either way.
progressive_glbs = []
for label, server, how in (("nginx", nginx_server, "range requests"), ("python http.server", python_http_server, "range refused: one plain request")):
    port = free_port()
    glb = path(f"progressive-{port}.glb")
    with server(bundles, port):
        code, err, r = stream(cli, f"http://127.0.0.1:{port}/Maria-glb/Maria.glb", glb, path(f"progressive-{port}.json"),
                              ["--time-limit", f"{LIMIT}s", "--policy", "progressive"])
    if not c.expect(code == 0 and r is not None, f"progressive, {label}: exit 0 ({err})"):
        continue
    check_report(c, r, f"progressive, {label}", LIMIT)
    t = r["texture"]
    steps = [e for e in t["tiles"] if "scans" in e and "fault" not in e and not e.get("cancelled")]
    c.expect(r["policy"] == "progressive" and t.get("stream") == how, f"progressive, {label}: the stream read by {how} (report: {t.get('stream')})")
    c.expect(0 < t["streamSteps"] == t["streamStepCount"] == len(steps), f"progressive, {label}: every step of the stream arrived ({t['streamSteps']} of {t['streamStepCount']})")
    progressive_glbs.append(glb)
if len(progressive_glbs) == 2:
    c.expect(filecmp.cmp(*progressive_glbs, shallow=False), "progressive: the same GLB from either server")

# The progressive stream cut by the deadline on a trace: what came is a prefix of the stream, in time.
maria_glb = os.path.join(bundles, "Maria-glb", "Maria.glb")
code, err, r = stream(cli, maria_glb, path("progressive-trace.glb"), path("progressive-trace.json"),
                      ["--time-limit", "6s", "--trace", trace, "--trace-offset", "40", "--latency", "0.02", "--policy", "progressive"])
if c.expect(code == 0 and r is not None, f"progressive over a trace: exit 0 ({err})"):
    check_report(c, r, "progressive over a trace", 6.0)
    t = r["texture"]
    c.expect(0 < t["streamSteps"] < t["streamStepCount"], f"progressive over a trace: the deadline cut the stream ({t['streamSteps']} of {t['streamStepCount']} steps)")

# Faults: retried while time allows, else the tile keeps the fallback; the deadline holds; all are listed.
FAULTS = [
    ("404", ["--every", "5"], "HTTP 404", False),
    ("500", ["--every", "3", "--once"], "HTTP 500", True),
    ("reset", ["--every", "4", "--once"], "", True),
    ("stall", ["--every", "60", "--once"], "", True),
    ("truncate", ["--every", "4", "--once"], "", True),
    ("corrupt", ["--every", "5"], "", False),
    ("endless", ["--every", "5"], "longer than the declared", False),
]
for fault, args, message, recovers in FAULTS:
    with fault_server(bundles, fault, args) as port:
        code, err, r = stream(cli, f"http://127.0.0.1:{port}/Maria-gltf/Maria.gltf", path(f"fault-{fault}.glb"), path(f"fault-{fault}.json"),
                              ["--time-limit", f"{LIMIT}s", "--stall-timeout", "1"], timeout=60, ok_codes=(4,))
    # Exit 0 when every retry recovered; 4 when some tiles are lost to the source's faults.
    want = 0 if recovers else 4
    if not c.expect(code == want and r is not None, f"fault {fault}: exit {want}, no crash or hang ({code}: {err})"):
        continue
    check_report(c, r, f"fault {fault}", LIMIT)
    t = r["texture"]
    faults = t["faults"]
    c.expect(len(faults) > 0 and all(message in f["fault"] for f in faults), f"fault {fault}: listed in the report ({len(faults)}: {faults[0]['fault'] if faults else '-'})")
    c.expect(r["total"]["seconds"] <= LIMIT * 1.02, f"fault {fault}: the transfer kept the time limit ({r['total']['seconds']:.2f} s)")
    if recovers:
        c.expect(t["dropped"] == 0, f"fault {fault}: every faulty tile delivered on retry")
    else:
        c.expect(0 < t["dropped"] < t["tilesInPlan"] and len(faults) >= 3 * t["dropped"],
                 f"fault {fault}: permanent faults fall back after 3 attempts each ({t['dropped']} dropped, {len(faults)} faults)")

# Faults of the progressive stream's file (this server ignores Range: the client reads the file whole):
# a fault the retry gets past costs nothing (a reset or stall of the first answer, a 200 to a Range
# request, is its refusal: the plain request follows); a permanent one or bytes that do not decode leave
# the tiles at the fallback (or where they were), exit 4, the deadline kept.
STREAM_FAULTS = [("500", ["--once"], True), ("500", [], False), ("reset", ["--once"], True), ("stall", ["--once"], True),
                 ("truncate", [], False), ("corrupt", [], False), ("endless", [], False)]
for fault, args, recovers in STREAM_FAULTS:
    label = f"progressive stream, {fault}{' once' if '--once' in args else ''}"
    with fault_server(bundles, fault, ["--fault-path", "/Maria-glb/tiles/0/stream.bin", *args]) as port:
        code, err, r = stream(cli, f"http://127.0.0.1:{port}/Maria-glb/Maria.glb", path(f"stream-fault-{fault}{len(args)}.glb"), path(f"stream-fault-{fault}{len(args)}.json"),
                              ["--time-limit", f"{LIMIT}s", "--stall-timeout", "1"], timeout=60, ok_codes=(4,))
    want = 0 if recovers else 4
    if not c.expect(code == want and r is not None, f"{label}: exit {want}, no crash or hang ({code}: {err})"):
        continue
    check_report(c, r, label, LIMIT)
    t = r["texture"]
    c.expect(r["total"]["seconds"] <= LIMIT * 1.02, f"{label}: the transfer kept the time limit ({r['total']['seconds']:.2f} s)")
    if recovers:
        c.expect(t["streamSteps"] == t["streamStepCount"], f"{label}: the whole stream after the retry ({t['streamSteps']} of {t['streamStepCount']} steps, {len(t['faults'])} fault(s))")
    else:
        c.expect(r["status"] == "source failed" and r["problems"], f"{label}: the source's failure reported ({r['status']}: {r['problems'][:1]})")
        c.expect(t["delivered"] == 0 and len(t["faults"]) > 0, f"{label}: no tile counted as delivered ({t['delivered']}), the faults listed ({len(t['faults'])})")

with fault_server(bundles, "500", ["--fault-path", "/Maria-gltf/Maria.bin", "--once"]) as port:
    code, err, r = stream(cli, f"http://127.0.0.1:{port}/Maria-gltf/Maria.gltf", path("mesh-500.glb"), path("mesh-500.json"), ["--time-limit", f"{LIMIT}s"])
c.expect(code == 0 and r is not None and any(q.get("fault") == "HTTP 500" for q in r["mesh"]["requests"]), f"a mesh buffer's 500 is retried and reported ({err})")

# A level file that never comes (permanent 500): the core level is written, the report says what is
# missing, and the exit code says the source failed.
with fault_server(bundles, "500", ["--fault-path", "/Maria-gltf/Maria.lod4.vertices.bin"]) as port:
    code, err, r = stream(cli, f"http://127.0.0.1:{port}/Maria-gltf/Maria.gltf", path("level-500.glb"), path("level-500.json"), ["--time-limit", f"{LIMIT}s"],
                          ok_codes=(4,))
c.expect(code == 4 and r is not None and r["status"] == "source failed" and r["level"]["reached"] < r["level"]["wanted"]
         and any("level 4" in p for p in r["problems"]) and os.path.exists(path("level-500.glb")),
         f"a level that cannot be had: exit 4, a coarser level written, the report names it ({code}: {err})")

# The client trusts no server: an answer that never ends (no length, bytes forever) is cut off at the
# size the bundle declares, for a tile (above, with the faults) as for the core buffer, in bounded memory.
with fault_server(bundles, "endless", ["--fault-path", "/Maria-gltf/Maria.bin"]) as port:
    started = time.monotonic()
    code, outp, err = run(["/usr/bin/time", "-f", "peak %M KB", cli, "stream", f"http://127.0.0.1:{port}/Maria-gltf/Maria.gltf", "-o", path("endless.glb"),
                           "--time-limit", f"{LIMIT}s"], timeout=60)
    took = time.monotonic() - started
peak_kb = int(err.strip().splitlines()[-1].split()[1]) if err.strip().splitlines()[-1:] and err.strip().splitlines()[-1].startswith("peak") else 0
c.expect(code == 2 and "longer than the declared" in err and not os.path.exists(path("endless.glb")) and took < 10 and 0 < peak_kb < 300_000,
         f"an endless core buffer: exit 2 naming it, nothing written, {took:.1f} s, peak {peak_kb // 1000} MB ({code}: {err.strip().splitlines()[:1]})")

# The client trusts no server: redirects are followed within the bundle's origin only.
maria_url = lambda port: f"http://127.0.0.1:{port}/Maria-gltf/Maria.gltf"
with fault_server(bundles, "redirect", ["--fault-path", "/Maria-gltf/Maria.bin", "--once", "--location", "/Maria-gltf/Maria.bin"]) as port:
    code, err, r = stream(cli, maria_url(port), path("redirect-same.glb"), path("redirect-same.json"), ["--time-limit", f"{LIMIT}s"])
c.expect(code == 0 and r is not None, f"a redirect within the bundle's origin is followed ({code}: {err})")
for what, location in [("another port", "http://127.0.0.1:9/Maria-gltf/Maria.bin"), ("another scheme", "ftp://127.0.0.1/Maria-gltf/Maria.bin")]:
    target = path("redirect-out.glb")
    with fault_server(bundles, "redirect", ["--fault-path", "/Maria-gltf/Maria.bin", "--location", location]) as port:
        code, outp, err = run([cli, "stream", maria_url(port), "-o", target, "--time-limit", f"{LIMIT}s"], timeout=60)
    c.expect(code == 2 and "leaves the bundle's origin" in err and not os.path.exists(target),
             f"a redirect to {what} is refused: exit 2, nothing written ({code}: {err.strip().splitlines()[-1:]})")

# Bundles that reach outside their folder: a '../' buffer, the same with escapes, a link out, a FIFO.
# Refused by every reader (inspect, extract, validate, stream from disk and over HTTP), quickly.
hostile_root = path("hostile")
shutil.rmtree(hostile_root, ignore_errors=True)
shutil.copytree(os.path.join(bundles, "Maria-gltf"), os.path.join(hostile_root, "Maria-gltf"))
with open(os.path.join(bundles, "Maria-gltf", "Maria.gltf")) as f:
    maria_json = json.load(f)
def hostile(name, buffer_uri, make=None):
    """A copy of the Maria bundle whose core buffer is `buffer_uri`: the one thing wrong with it."""
    folder = os.path.join(hostile_root, name)
    shutil.copytree(os.path.join(bundles, "Maria-gltf"), folder, ignore=shutil.ignore_patterns("Maria.bin"))
    doc = json.loads(json.dumps(maria_json))
    doc["buffers"][0]["uri"] = buffer_uri
    with open(os.path.join(folder, "Maria.gltf"), "w") as f:
        json.dump(doc, f)
    if make:
        make(folder)
    return os.path.join(folder, "Maria.gltf")
# (what, the core, whether an HTTP host could serve it too: links and FIFOs are the disk's)
cases = [
    ("a '../' buffer", hostile("dotdot", "../Maria-gltf/Maria.bin"), True),
    ("a '%2e%2e/' buffer", hostile("escaped", "%2e%2e/Maria-gltf/Maria.bin"), True),
    ("a link out of the bundle", hostile("link", "Maria.bin", lambda d: os.symlink(os.path.join(hostile_root, "Maria-gltf", "Maria.bin"), os.path.join(d, "Maria.bin"))), False),
    ("a FIFO", hostile("fifo", "Maria.bin", lambda d: os.mkfifo(os.path.join(d, "Maria.bin"))), False),
]
glb = path("hostile.glb")
with fault_server(hostile_root, "none") as port:
    for what, core, over_http in cases:
        commands = [["inspect", core], ["extract", core, "--level", "0", "-o", glb], ["validate", core], ["stream", core, "-o", glb]]
        if over_http:
            commands.append(["stream", f"http://127.0.0.1:{port}/{os.path.relpath(core, hostile_root)}", "-o", glb])
        for command in commands:
            started = time.monotonic()
            code, outp, err = run([cli, *command], timeout=30)
            took = time.monotonic() - started
            said = (outp + err).lower()
            named = any(k in said for k in ("leaves the bundle", "outside the bundle", "not a regular file"))
            c.expect(code in (1, 2) and named and not os.path.exists(glb) and took < 10,
                     f"{what}: {command[0]}{' over HTTP' if 'http' in command[1] else ''} refuses it, saying why (exit {code} in {took:.1f} s: {err.strip().splitlines()[-1:]})")

# Bundles that declare more than a reader holds (texmesh/reader_limits.h): buffers of 4 GiB and more in
# all (behind them a real 5 GB sparse file), a byteLength of 2^64-1, a texture of 40000x40000 texels.
# Refused by every reader, from what the JSON declares, before anything is allocated or fetched.
def oversized(name, change, make=None):
    folder = os.path.join(hostile_root, name)
    shutil.copytree(os.path.join(bundles, "Maria-gltf"), folder)
    doc = json.loads(json.dumps(maria_json))
    change(doc)
    with open(os.path.join(folder, "Maria.gltf"), "w") as f:
        json.dump(doc, f)
    if make:
        make(folder)
    return os.path.join(folder, "Maria.gltf")
def sparse_file(folder, size):
    with open(os.path.join(folder, "unused.bin"), "wb") as f:
        f.truncate(size)
def texture_of(doc):
    return doc["extensions"]["TEXMESH_adaptive_streaming"]["textures"][0]
cases = [
    ("an unused 5 GB buffer", oversized("huge-buffer", lambda d: d["buffers"].append({"uri": "unused.bin", "byteLength": 5 * 10**9}),
                                        lambda f: sparse_file(f, 5 * 10**9)), "more than a reader holds"),
    ("a byteLength of 2^64-1", oversized("max-buffer", lambda d: d["buffers"].append({"uri": "unused.bin", "byteLength": 2**64 - 1}),
                                         lambda f: sparse_file(f, 100)), "more than a reader holds"),
    ("a 40000x40000 texture", oversized("huge-texture", lambda d: texture_of(d).update(width=40000, height=40000)), "more than a reader holds"),
]
with fault_server(hostile_root, "none") as port:
    for what, core, needle in cases:
        http = f"http://127.0.0.1:{port}/{os.path.relpath(core, hostile_root)}"
        for command in [["inspect", core], ["extract", core, "--level", "0", "-o", glb], ["validate", core], ["stream", core, "-o", glb], ["stream", http, "-o", glb]]:
            started = time.monotonic()
            code, outp, err = run([cli, *command], timeout=60)
            took = time.monotonic() - started
            c.expect(code in (1, 2) and needle in outp + err and not os.path.exists(glb) and took < 5,
                     f"{what}: {command[0]}{' over HTTP' if 'http' in command[1] else ''} refuses it before allocating (exit {code} in {took:.1f} s: {(outp + err).strip().splitlines()[-1:]})")
# A buffer's file may be longer than its byteLength (glTF allows it): a reader reads the declared bytes only.
core = oversized("long-file", lambda d: d["buffers"].append({"uri": "unused.bin", "byteLength": 100}), lambda f: sparse_file(f, 5 * 10**9))
for command in [["inspect", core], ["validate", core], ["extract", core, "--level", "0", "-o", glb]]:
    started = time.monotonic()
    code, outp, err = run([cli, *command], timeout=60)
    took = time.monotonic() - started
    c.expect(code == 0 and took < 5, f"a 100-byte buffer in a 5 GB file: {command[0]} reads its 100 bytes (exit {code} in {took:.1f} s: {err.strip().splitlines()[-1:]})")
    if os.path.exists(glb):
        os.remove(glb)

# Errors: exit 2, one line, and no output written.
garbage = path("garbage.trace")
with open(garbage, "w") as f:
    f.write("this is not\na bandwidth trace\n")
cases = [
    ("the core file answers 404", None, "HTTP 404"),
    ("zero bandwidth", [maria, "--bandwidth", "0KB/s"], "bandwidth"),
    ("negative bandwidth", [maria, "--bandwidth", "-5KB/s"], "bandwidth"),
    ("zero time limit", [maria, "--time-limit", "0s"], "time"),
    ("negative time limit", [maria, "--time-limit", "-3s"], "time"),
    ("missing trace", [maria, "--trace", path("no-such-trace")], "no-such-trace"),
    ("unreadable trace", [maria, "--trace", garbage], "garbage.trace"),
    ("bundle without the extension", [os.path.join(bundles, "levels", "Maria-level0.glb")], "TEXMESH_adaptive_streaming"),
    ("missing bundle", [path("nope.gltf")], "nope.gltf"),
    ("unknown policy", [maria, "--policy", "fastest"], "policy"),
    ("trace with a URL", ["http://127.0.0.1:9/a/b.gltf", "--trace", trace], "trace"),
]
for i, (what, args, needle) in enumerate(cases):
    target = path(f"error{i}.glb")
    if args is None:
        with fault_server(bundles, "404", ["--fault-path", "/Maria-gltf/Maria.gltf"]) as port:
            args = [f"http://127.0.0.1:{port}/Maria-gltf/Maria.gltf"]
            code, outp, err = run([cli, "stream", *args, "-o", target], timeout=60)
    else:
        code, outp, err = run([cli, "stream", *args, "-o", target], timeout=60)
    lines = err.strip().splitlines()
    c.expect(code == 2 and len(lines) == 1 and needle in lines[0] and not os.path.exists(target),
             f"error, {what}: exit 2 with one line naming it ({code}: {lines[:2]})")

print(json.dumps({"failures": c.failures}))
c.exit()
