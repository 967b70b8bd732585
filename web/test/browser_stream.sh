#!/usr/bin/env bash
# ctest browser_stream: the browser runtime in Debian's Chromium over a paced loopback link, every shared
# trace at 50 and 200 KB/s on the tile ladder, two traces on the progressive stream, one run's final frame
# of each compared with what the CLI receives of the same tiles (or steps). Usage: browser_stream.sh BUNDLES_DIR TRACES_DIR OUT_DIR TEXMESH_GLTF
set -euo pipefail
bundles=$1 traces_dir=$2 out=$3 cli=$4
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -f "$bundles/Maria-gltf/Maria.gltf" ] || [ ! -d "$traces_dir" ]; then
  echo "SKIP: no Maria bundle or traces (the shared test data is absent)"
  exit 77
fi
[ -x /usr/bin/chromium ] || { echo "/usr/bin/chromium missing: run scripts/install-deps.sh"; exit 1; }
[ -f "$here/../dist/texmesh_scheduler.wasm" ] || { echo "web/dist/texmesh_scheduler.wasm missing: build the texmesh_wasm target"; exit 1; }
traces=()
# Every shared trace: paced_server.py plays the two-column ones and the Mahimahi delivery logs alike.
for f in "$traces_dir"/*/*; do
  case "$(basename "$f")" in COPYING* | README* | LICENSE*) ;; *) traces+=("$f") ;; esac
done
status=0
# The .gltf form has no progressive stream: the viewer's default runs the tile ladder (rd).
node "$here/browser_stream.mjs" "$bundles/Maria-gltf" Maria.gltf "${traces[@]}" --out "$out" --limit 10 --rates 50000,200000 --cli "$cli" --expect-policy rd || status=1
# The .glb form (its core rebuilt for the C++ reader from the parsed JSON) has one, which the viewer reads
# by default; its final frame is compared with the CLI's fetch of the same steps.
node "$here/browser_stream.mjs" "$bundles/Maria-glb" Maria.glb "${traces[0]}" "${traces[1]}" --out "$out/glb" --limit 10 --rates 50000,200000 --cli "$cli" \
  --expect-policy progressive || status=1
exit $status
