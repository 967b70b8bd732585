#!/usr/bin/env bash
# three.js GLTFLoader in headless Chromium over every scan bundle: the model must cover the view and its
# textures must change what is seen. Screenshots go to <shots>/.
set -euo pipefail
bundles=$1 shots=$2
here=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -d "$bundles" ] || [ -z "$(ls -A "$bundles" 2>/dev/null)" ]; then
  echo "SKIP: no bundles at $bundles (the shared test data is absent)"
  exit 77
fi
[ -x /usr/bin/chromium ] || { echo "/usr/bin/chromium missing: run scripts/install-deps.sh"; exit 1; }
mkdir -p "$shots"
status=0
for dir in "$bundles"/*-gltf "$bundles"/*-glb; do
  for model in "$dir"/*.gltf "$dir"/*.glb; do
    [ -f "$model" ] || continue
    name=$(basename "$dir")
    node "$here/js/render.mjs" "$model" --screenshot "$shots/$name.png" --expect-textured || status=1
  done
done
exit $status
