#!/usr/bin/env bash
# Runs every benchmark and prints Markdown tables (copied into docs/benchmarks.md).
# Usage: bench/run_all.sh BUILD_DIR [SHARED_DATA_DIR]
set -euo pipefail
build=$1 data=${2:-}
gen="$build/bench-data"
mkdir -p "$gen"
[ -f "$gen/vase1m/vase.obj" ] || "$build/tools/make_test_scan/make_test_scan" -o "$gen/vase1m" --name vase --triangles 1000000 --texture 2048 >/dev/null
inputs=("$gen/vase1m/vase.obj")
if [ -n "$data" ] && [ -f "$data/meshes/smithsonian_usnm_1145291/usnm_1145291.obj" ]; then
  inputs=("$data/meshes/smithsonian_usnm_1145291/usnm_1145291.obj" "${inputs[@]}")
fi
echo "## Ingestion ($(date -u +%Y-%m-%d), $(nproc) cores)"
"$build/bench/bench_ingest" --repetitions 5 "${inputs[@]}"

if [ -z "$data" ] || [ ! -f "$data/meshes/smithsonian_usnm_1145291/usnm_1145291.obj" ]; then
  # Without the shared scans, the level chain on the generated scan only; with them, below, every item
  # of issue 14 (conversion_speed.py).
  echo
  echo "## Levels of detail ($(date -u +%Y-%m-%d), $(nproc) cores)"
  "$build/bench/bench_lod" "${inputs[@]}"
fi

echo
echo "## Texel coverage ($(date -u +%Y-%m-%d), $(nproc) cores)"
for input in "${inputs[@]}"; do "$build/bench/bench_tiles" weights "$input" 2048; done

echo
echo "## Tile files ($(date -u +%Y-%m-%d), $(nproc) cores)"
folders=("${TMPDIR:-/tmp}")
[ -d /dev/shm ] && folders+=(/dev/shm)
"$build/bench/bench_tiles" files "${folders[@]}"

echo
echo "## Codec sizes (bytes)"
if [ -n "$data" ] && [ -d "$data/meshes" ]; then
  "$(dirname "$0")/codec_sizes.sh" "$build/cli/texmesh-gltf" "$data"
fi

echo
echo "## Streamer ($(date -u +%Y-%m-%d), $(nproc) cores)"
if [ -n "$data" ] && [ -f "$data/meshes/danish_statue_maria/Maria.obj" ] && [ -f "$data/meshes/ycb_banana/texture_map.png" ]; then
  [ -f "$gen/maria/Maria.gltf" ] || "$build/cli/texmesh-gltf" -q convert "$data/meshes/danish_statue_maria/Maria.obj" -o "$gen/maria"
  "$build/bench/bench_streamer" "$gen/maria/Maria.gltf" "$data/meshes/ycb_banana/texture_map.png"
else
  echo "(needs ../shared/data: the Maria scan and the ycb_banana 4096^2 texture)"
fi

echo
if [ -n "$data" ] && [ -f "$data/meshes/smithsonian_usnm_1145291/usnm_1145291.obj" ]; then
  # Levels beside gltfpack, the whole conversion, the core texture's reduction, the ladder, start-up.
  python3 "$(dirname "$0")/conversion_speed.py" "$build" "$data"
else
  echo "## Start-up"
  python3 "$(dirname "$0")/startup.py" "$build"
fi
