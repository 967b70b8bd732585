#!/usr/bin/env bash
# ctest wasm_agrees: the WebAssembly scheduler against its native build over every shared trace.
# Usage: wasm_agrees.sh SCHEDULER_REPLAY BUNDLES_DIR TRACES_DIR
set -euo pipefail
replay=$1 bundles=$2 traces_dir=$3
here=$(cd "$(dirname "$0")" && pwd)
core="$bundles/Maria-gltf/Maria.gltf"
if [ ! -f "$core" ] || [ ! -d "$traces_dir" ]; then
  echo "SKIP: no Maria bundle or traces (the shared test data is absent)"
  exit 77
fi
[ -f "$here/../dist/texmesh_scheduler.wasm" ] || { echo "web/dist/texmesh_scheduler.wasm missing: build the texmesh_wasm target"; exit 1; }
traces=()
for f in "$traces_dir"/*/*; do
  case "$(basename "$f")" in COPYING* | README* | LICENSE*) ;; *) traces+=("$f") ;; esac
done
node "$here/wasm_agrees.mjs" "$replay" "$core" "${traces[@]}"
