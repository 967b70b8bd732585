#!/usr/bin/env bash
# The main job on a fresh machine: installs what it needs, builds, generates a textured test scan
# (build/demo/scan/vase.obj), converts it into a streaming glTF bundle with the progressive stream
# (build/demo/bundle/) and inspects it.
# Pass an OBJ to convert that instead: scripts/demo.sh path/to/scan.obj
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build/release -j "$(nproc)"
input=${1:-}
if [ -z "$input" ]; then
  build/release/tools/make_test_scan/make_test_scan -o build/demo/scan --name vase --triangles 200000 --texture 2048
  input=build/demo/scan/vase.obj
fi
build/release/cli/texmesh-gltf convert "$input" -o build/demo/bundle --force --progressive
build/release/cli/texmesh-gltf inspect build/demo/bundle/"$(basename "$input" .obj)".gltf
echo "bundle written to $root/build/demo/bundle (serve that folder from any static host)"
