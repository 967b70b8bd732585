#!/usr/bin/env bash
# Quality per byte (docs/streaming.md, "Quality per byte"): converts the shared scans, replays every
# shared trace scaled to 50 KB/s with a 20 s texture limit through the client's own loop, and compares the
# delivered texture (rd, eq. 5 and the progressive stream) with uniform quality, the paper's eq. 5 and one whole-image JPEG at equal bytes
# (bench_texture_quality), in screen space too for the progressive client's median and worst run
# (tests/js/screen_quality.mjs, three.js in headless Chromium; needs `npm ci` in tests/js); then
# progressive JPEG tiles against the ladder (bench_progressive_tiles), at full resolution and as a view
# two mip levels down sees them. The bundles' ladder steps by 1 from quality 76 up (by 5 below), so
# that uniform quality, interpolated between ladder steps, is close to measured at any bytes where the
# runs end.
# Usage: bench/quality_per_byte.sh BUILD_DIR SHARED_DATA_DIR [BASE_SHARES]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build=$1 data=$2 shares=${3:-0.3}
out="$build/bench-data/quality"
mkdir -p "$out"
ladder=$(seq -s, 10 5 75),$(seq -s, 76 1 100)
traces=()
for f in "$data"/traces/*/*; do
  case "$(basename "$f")" in COPYING* | README* | LICENSE*) ;; *) traces+=("$f") ;; esac
done
scans=(
  "danish_statue_maria/Maria.obj danish_statue_maria/Maria_occlusion.png"
  "smithsonian_usnm_1145291/usnm_1145291.obj smithsonian_usnm_1145291/usnm_1145291_diffuse.jpg"
  "ycb_banana/textured_simple_reoriented.obj ycb_banana/texture_map.png"
  "spot/spot.obj spot/spot_texture.png"
)
for scan in "${scans[@]}"; do
  read -r obj texture <<<"$scan"
  name=$(dirname "$obj")
  core="$out/$name/$(basename "${obj%.obj}").gltf"
  [ -f "$core" ] || "$build/cli/texmesh-gltf" -q convert "$data/meshes/$obj" -o "$out/$name" --progressive --ladder "$ladder"
  echo "### $name"
  "$build/bench/bench_texture_quality" "$core" "$data/meshes/$texture" "${traces[@]}" --offsets 3 --base-shares "$shares" \
    --json "$out/$name.quality.json" --glbs "$out/$name.glbs" --glbs-policy progressive | sed -n '/^Gain/,$p'
  echo
  # Screen space: the progressive client's median and worst run, rendered from 10 views.
  node "$here/../tests/js/screen_quality.mjs" "$out/$name.glbs/median" "$out/$name.glbs/worst"
  for run in median worst; do echo "$run run: $(tr -d '\n ' <"$out/$name.glbs/$run/run.json")"; done
  echo
  if [ "$name" != spot ]; then
    for mip in 0 2; do "$build/bench/bench_progressive_tiles" "$core" "$data/meshes/$texture" --top 100 --mip "$mip"; done
  fi
  echo
done
