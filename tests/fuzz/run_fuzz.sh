#!/usr/bin/env bash
# Runs the validate fuzzer for a bounded time: seeds are a small converted bundle's .gltf and .glb (whose
# folder the fuzzer resolves external files in) and tests/fuzz/seeds; crashes land in WORK/artifacts.
# Usage: tests/fuzz/run_fuzz.sh FUZZER CLI MAKE_TEST_SCAN WORK SECONDS
set -euo pipefail
fuzzer=$1 cli=$2 make_scan=$3 work=$4 seconds=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
"$make_scan" -o "$work/scan" --name vase --triangles 600 --texture 128 >/dev/null
"$cli" -q convert "$work/scan/vase.obj" -o "$work/bundle" --tiles 2x2
"$cli" -q convert "$work/scan/vase.obj" -o "$work/bundle-glb" --tiles 2x2 --glb
cp "$work/bundle-glb/vase.glb" "$work/corpus/seed.glb"
cp "$work/bundle/vase.gltf" "$here"/seeds/* "$work/corpus/"
echo "fuzzing validate for $seconds s"
TEXMESH_FUZZ_BUNDLE="$work/bundle" "$fuzzer" "$work/corpus" -dict="$here/gltf.dict" -max_total_time="$seconds" -max_len=262144 \
  -timeout=20 -rss_limit_mb=3072 -artifact_prefix="$work/artifacts/" -print_final_stats=1 2>&1 | grep -v "^#[0-9]*.*\(NEW\|REDUCE\|pulse\)" | tail -25
echo "fuzzing done: no crash, leak, timeout or sanitizer report"
