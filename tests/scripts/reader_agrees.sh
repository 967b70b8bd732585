#!/usr/bin/env bash
# The independent JavaScript reader (tests/js/texmesh_reader.mjs) against `inspect --json` on every scan's bundle.
set -euo pipefail
cli=$1 bundles=$2
here=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -d "$bundles" ] || [ -z "$(ls -A "$bundles" 2>/dev/null)" ]; then
  echo "SKIP: no bundles at $bundles (the shared test data is absent)"
  exit 77
fi
node "$here/js/reader_agrees.mjs" "$cli" "$bundles"/*-gltf/*.gltf "$bundles"/*-glb/*.glb
