#!/usr/bin/env bash
# Converts every real scan and every edge-case file that converts into bundles for the validator and
# browser tests: <out>/<scan>-gltf/, <out>/<scan>-glb/ (with progressive tiles), every level of every scan as a plain GLB in
# <out>/levels/, and what a client streaming each bundle over a real mobile trace received, in
# <out>/received/, and the GLB scans in <out>/from-glb/. Exit 77 (skip) without ../shared.
set -euo pipefail
cli=$1 data=$2 out=$3
if [ ! -d "$data/meshes" ]; then
  echo "SKIP: needs the shared test data at $data (../shared beside the checkout)"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
for obj in "$data"/meshes/*/*.obj; do
  case "$obj" in *spot_triangulated.obj|*spot_quadrangulated.obj) continue ;; esac
  name=$(basename "$obj" .obj)
  "$cli" -q convert "$obj" -o "$out/$name-gltf"
  "$cli" -q convert "$obj" -o "$out/$name-glb" --glb --progressive
  levels=$("$cli" inspect "$out/$name-gltf/$name.gltf" --json | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).streaming.levels.length))')
  mkdir -p "$out/levels"
  for ((k = 0; k < levels; k++)); do
    "$cli" -q extract "$out/$name-gltf/$name.gltf" --level $k -o "$out/levels/$name-level$k.glb"
  done
  mkdir -p "$out/received"
  "$cli" -q stream "$out/$name-gltf/$name.gltf" --time-limit 20s --trace "$data/traces/hsdpa_norway/norway_bus_11" --trace-offset 60 \
    -o "$out/received/$name.glb" --report "$out/received/$name.json"
  echo "converted $obj ($levels levels), streamed it"
done
# Scans as they ship in glTF (the Smithsonian's Draco GLB with embedded JPEGs): judged by validate and
# the Khronos validator like the rest.
mkdir -p "$out/from-glb"
for glb in "$data"/meshes/*/*.glb; do
  name=$(basename "$glb" .glb)
  "$cli" -q convert "$glb" -o "$out/from-glb/$name"
  echo "converted $glb"
done
# The peer corpus: every file that converts must give a valid bundle too.
mkdir -p "$out/edge-cases"
for obj in "$data"/obj-edge-cases/*.obj; do
  name=$(basename "$obj" .obj)
  if "$cli" -q convert "$obj" -o "$out/edge-cases/$name" 2>/dev/null; then echo "converted $obj"; fi
done
