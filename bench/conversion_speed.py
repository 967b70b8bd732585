#!/usr/bin/env python3
"""Issue 14 (conversion speed): every item measured in one run, each beside its reference, and a summary of
which targets hold. Markdown on stdout (docs/benchmarks.md, "Conversion speed: where each target stands").

The other benchmarks do the measuring (bench_lod, bench_resize, bench_tiles ladder, startup.py); this
script adds the whole conversion as the user runs it (spawn to exit, the wall clock outside the process,
peak RSS from wait4), runs them all on the same inputs and reads their figures back for the summary.

Usage: bench/conversion_speed.py BUILD_DIR SHARED_DATA_DIR [--runs N]
"""
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

if len(sys.argv) < 3:
    sys.exit("usage: bench/conversion_speed.py BUILD_DIR SHARED_DATA_DIR [--runs N]")
build, data = sys.argv[1], sys.argv[2]
runs = int(sys.argv[sys.argv.index("--runs") + 1]) if "--runs" in sys.argv else 7
cli = os.path.join(build, "cli", "texmesh-gltf")
usnm = os.path.join(data, "meshes", "smithsonian_usnm_1145291", "usnm_1145291.obj")
usnm_texture = os.path.join(data, "meshes", "smithsonian_usnm_1145291", "usnm_1145291_diffuse.jpg")
banana_texture = os.path.join(data, "meshes", "ycb_banana", "texture_map.png")
spot_texture = os.path.join(data, "meshes", "spot", "spot_texture.png")  # 1024^2, nearly flat: it decodes fast
ladder_image = os.path.join(data, "images", "NE2_ps_bath.jpg")
for f in (usnm, banana_texture, spot_texture, ladder_image):
    if not os.path.isfile(f):
        sys.exit(f"conversion_speed: {f} is missing (needs ../shared/data)")
if not shutil.which("gltfpack"):
    sys.exit("conversion_speed: gltfpack is not installed (scripts/install-deps.sh installs it)")
gen = os.path.join(build, "bench-data")
vase = os.path.join(gen, "vase1m-4096", "vase.obj")  # issue 14's 1M-triangle scan with a 4096^2 texture
if not os.path.isfile(vase):
    subprocess.run([os.path.join(build, "tools", "make_test_scan", "make_test_scan"), "-o", os.path.dirname(vase), "--name", "vase",
                    "--triangles", "1000000", "--texture", "4096"], check=True, stdout=subprocess.DEVNULL)
out_dir = os.path.join(gen, "conversion-speed-out")
summary = []  # (item, target, measured, holds)


def run(cmd, env=None):
    """Runs a benchmark, echoes its output and returns it."""
    text = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    print(text)
    return text


def timed_convert(obj, flags=(), convert_flags=()):
    """One `convert` as the user runs it: wall seconds from spawn to exit, peak RSS MB, stderr."""
    shutil.rmtree(out_dir, ignore_errors=True)
    t0 = time.perf_counter()
    p = subprocess.Popen([cli, *flags, "convert", obj, "-o", out_dir, *convert_flags], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err = p.stderr.read()
    _, status, usage = os.wait4(p.pid, 0)
    seconds = time.perf_counter() - t0
    if status != 0:
        sys.exit(f"conversion_speed: convert {obj} failed: {err.strip()}")
    return seconds, usage.ru_maxrss / 1024, err


def figure(pattern, text, what):
    """The number a benchmark printed, or a clear exit when it printed none."""
    found = re.search(pattern, text)
    if not found:
        sys.exit(f"conversion_speed: no {what} in the benchmark's output (see above)")
    return float(found.group(1))


print(f"# Conversion speed ({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} cores)\n")

print("## 1. The level chain beside gltfpack -si 0.05\n")
lod = run([os.path.join(build, "bench", "bench_lod"), "--repeat", "5", usnm, vase])
for name, block in zip(("usnm_1145291", "vase (1M)"), lod.split("### ")[1:]):
    started = figure(r"as started .*?takes ([\d.]+)x", block, "ratio to gltfpack")
    huge = figure(r"huge pages too .*?takes ([\d.]+)x", block, "ratio to gltfpack on huge pages")
    above_mesh = figure(r"\(([-\d]+) bytes a triangle\)", block, "chain memory")
    above_gltfpack = figure(r"the chain ([-\d]+) bytes a triangle above it", block, "chain memory against gltfpack")
    summary.append((f"1. level chain, {name}", "<= 3x gltfpack", f"{started:.2f}x as each tool starts; {huge:.2f}x with both on huge pages",
                    started <= 3))
    # The baseline is gltfpack's run, the item's reference; above the process that has read the mesh
    # (freed memory of the reading kept for reuse, so it undercounts) is printed beside it.
    summary.append((f"1. chain memory, {name}", "<= 200 B a triangle above gltfpack's peak",
                    f"{above_gltfpack:.0f} B a triangle above gltfpack's; {above_mesh:.0f} B above the process with the mesh read",
                    above_gltfpack <= 200))

print("## 2. The whole conversion on the user's clock\n")
times = {usnm: [], vase: []}
rss = {usnm: 0.0, vase: 0.0}
for _ in range(runs):  # the inputs alternate, so a noisy minute hits both
    for obj in times:
        s, m, _ = timed_convert(obj, ["-q"])
        times[obj].append(s)
        rss[obj] = max(rss[obj], m)
print(f"`texmesh-gltf -q convert FILE -o OUT`, {runs} runs each, alternating:\n")
print("| input | median s | fastest | slowest | peak RSS MB | target |\n|---|---|---|---|---|---|")
for obj, name, bound in ((usnm, "usnm_1145291 (100k triangles, 2048^2)", 1.0), (vase, "vase (1M triangles, 4096^2)", 6.0)):
    t = times[obj]
    median = statistics.median(t)
    print(f"| {name} | {median:.3f} | {min(t):.3f} | {max(t):.3f} | {rss[obj]:.0f} | < {bound:g} s |")
    summary.append((f"2. convert, {name}", f"< {bound:g} s", f"{median:.3f} s median, {sum(x < bound for x in t)} of {runs} runs under", median < bound))
for obj in (usnm, vase):
    _, _, err = timed_convert(obj, ["-v"])
    steps = err[err.find("time per step:"):]
    print(f"\n`--verbose`, {os.path.basename(obj)}:\n\n```\n{steps.rstrip()}\n```")

print("\n## 3. The core texture's reduction beside one TurboJPEG decode\n")
reductions = {}  # source image: (worst cost in decodes, worst dB under Lanczos, sides)
for side in (1024, 1000):  # the default --fallback-size, and a factor that is not whole
    text = run([os.path.join(build, "bench", "bench_resize"), str(side), usnm_texture, banana_texture, spot_texture])
    for image, cost, ours, lanczos in re.findall(r"\| ([^|]+) \| \d+x\d+ \|[^\n]*?\| ([\d.]+)x \| [\d.]+x \| ([\d.]+) / ([\d.]+) \|", text):
        worst = reductions.get(image, (0.0, 0.0, []))
        reductions[image] = (max(worst[0], float(cost)), max(worst[1], float(lanczos) - float(ours)), worst[2] + [side])
for image, (cost, psnr, sides) in reductions.items():
    summary.append((f"3. core texture's reduction, {image} to {' and '.join(map(str, sides))}", "<= 1 decode, within 0.5 dB of Lanczos",
                    f"at most {cost:.2f}x a decode, at most {psnr:.2f} dB under Lanczos", cost <= 1 and psnr <= 0.5))

print("## 4. The JPEG ladder beside TurboJPEG's per-core rate\n")
ratios = {}
for label, env in (("tile files and packs (the default)", None), ("packs only (--tile-files packed)", {**os.environ, "TEXMESH_BENCH_PACKS_ONLY": "1"})):
    print(f"{label}:\n")
    text = run([os.path.join(build, "bench", "bench_tiles"), "ladder", ladder_image, "2048", "4096", "8192"], env)
    ratios[label] = [(int(side), float(r)) for side, r in re.findall(r"\| (\d+)\^2 \| [\d.]+ \| [\d.]+ \| [\d.]+ \| ([\d.]+)x", text)]
for label, rows in ratios.items():
    summary.append((f"4. ladder, {label}", ">= 0.8x at 128, 256, 512 px tiles",
                    ", ".join(f"{r:.2f}x at {side // 16}" for side, r in rows), all(r >= 0.8 for _, r in rows)))

print("## 5. Start-up\n")
text = run([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "startup.py"), build, "60"])
version = figure(r"\| texmesh-gltf --version \| [\d.]+ \| ([\d.]+)x", text, "start-up of --version")
stream = figure(r"\| texmesh-gltf stream [^|]* \| [\d.]+ \| ([\d.]+)x", text, "start-up of stream")
summary.append(("5. start-up", "<= 3x a libc-only program", f"--version {version:.1f}x, stream {stream:.1f}x", version <= 3))

print("## 6. A level that cannot reach its target\n")
_, _, err = timed_convert(usnm, convert_flags=["--levels", "0.05"])
notice = next((line for line in err.splitlines() if "notice:" in line), "")
wrote = re.search(r"in (\d+) level\(s\) \(the core shows (\d+)\)", err)
print(f"`convert usnm_1145291.obj --levels 0.05`:\n\n```\n{err.strip()}\n```\n")
written = wrote is not None and int(wrote.group(1)) == 2
summary.append(("6. unreachable level", "written at the closest count, with a notice",
                f"{wrote.group(1) if wrote else '?'} levels, the core {wrote.group(2) if wrote else '?'} triangles; notice: {'yes' if notice else 'no'}",
                written and bool(notice)))
shutil.rmtree(out_dir, ignore_errors=True)

print("## Where each target stands\n")
print("| item | target | measured | holds |\n|---|---|---|---|")
for item, target, measured, holds in summary:
    print(f"| {item} | {target} | {measured} | {'yes' if holds else '**no**'} |")
