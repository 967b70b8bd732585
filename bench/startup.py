#!/usr/bin/env python3
"""Start-up of the texmesh-gltf binary, timed from outside (spawn to exit, the user's clock), interleaved
with its references in one run: a trivial C++ program linked against libc only, and the version line of a
program that links the converter's image stack (the binary before `convert` became a module). Each round
runs the commands in a fresh random order, so none always follows the 0.3 s of the heavy one.
Median of N rounds and peak RSS per command; Markdown on stdout.

Usage: bench/startup.py BUILD_DIR [ROUNDS]
"""
import os
import random
import statistics
import sys
import tempfile
import time

build = sys.argv[1]
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 30
cli = os.path.join(build, "cli", "texmesh-gltf")
with tempfile.TemporaryDirectory() as d:
    stream_args = [cli, "-q", "stream", os.path.join(d, "missing.gltf"), "-o", os.path.join(d, "x.glb"), "--time-limit", "0.1s"]
    commands = [
        ("trivial C++ program (libc only)", [os.path.join(build, "bench", "bench_startup_trivial")]),
        ("before: version line with the image stack linked", [os.path.join(build, "bench", "bench_startup_linked")]),
        ("texmesh-gltf --version", [cli, "--version"]),
        ("texmesh-gltf stream (missing bundle, exit 2)", stream_args),
    ]
    times = {name: [] for name, _ in commands}
    rss = {name: 0 for name, _ in commands}
    order = list(commands)
    shuffle = random.Random(1).shuffle
    for _ in range(rounds):
        shuffle(order)
        for name, cmd in order:
            t0 = time.perf_counter()
            pid = os.posix_spawn(cmd[0], cmd, os.environ, file_actions=[(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
                                                                          (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)])
            _, _, usage = os.wait4(pid, 0)
            times[name].append(time.perf_counter() - t0)
            rss[name] = max(rss[name], usage.ru_maxrss / 1024)
ref = statistics.median(times[commands[0][0]])
print(f"Start-up, median of {rounds} interleaved rounds ({time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores):\n")
print("| command | median ms | vs trivial | peak RSS MB |\n|---|---|---|---|")
for name, _ in commands:
    m = statistics.median(times[name])
    print(f"| {name} | {m * 1000:.1f} | {m / ref:.1f}x | {rss[name]:.0f} |")
