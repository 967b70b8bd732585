#!/usr/bin/env bash
# three.js GLTFLoader in headless Chromium over every scan bundle, every extracted level and every
# streamed result: each must
# cover the view and its textures must change what is seen; for .gltf bundles the loader must fetch
# exactly the core files. Screenshots go to <shots>/.
set -euo pipefail
bundles=$1 shots=$2
here=$(cd "$(dirname "$0")/.." && pwd)
if [ ! -d "$bundles" ] || [ -z "$(ls -A "$bundles" 2>/dev/null)" ]; then
  echo "SKIP: no bundles at $bundles (the shared test data is absent)"
  exit 77
fi
[ -x /usr/bin/chromium ] || { echo "/usr/bin/chromium missing: run scripts/install-deps.sh"; exit 1; }
status=0
node "$here/js/render.mjs" "$bundles"/*-gltf/*.gltf --screenshots "$shots" --expect-textured --expect-core-only || status=1
node "$here/js/render.mjs" "$bundles"/*-glb/*.glb "$bundles"/levels/*.glb "$bundles"/received/*.glb --screenshots "$shots" --expect-textured || status=1
exit $status
