#!/usr/bin/env bash
# The Khronos glTF-Validator over every bundle the convert_scans fixture made: 0 errors, 0 warnings but
# one: a normal map on a mesh without TANGENT (glTF then has the client generate MikkTSpace tangents).
# The Smithsonian GLB ships its normal map so and gets the same warning; texmesh keeps the source's choice
# (spec/README.md, Known issues).
set -euo pipefail
bundles=$1
here=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -d "$bundles" ] || [ -z "$(ls -A "$bundles" 2>/dev/null)" ]; then
  echo "SKIP: no bundles at $bundles (the shared test data is absent)"
  exit 77
fi
[ -d "$here/js/node_modules/gltf-validator" ] || { echo "tests/js/node_modules missing: run scripts/install-deps.sh"; exit 1; }
mapfile -t files < <(find "$bundles" -name '*.gltf' -o -name '*.glb' | sort)
echo "validating ${#files[@]} files"
node "$here/js/validate.mjs" --allow-warning MESH_PRIMITIVE_GENERATED_TANGENT_SPACE "${files[@]}"
