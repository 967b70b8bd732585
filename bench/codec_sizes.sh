#!/usr/bin/env bash
# Bytes of the core and of the level data for every scan, plain and with each codec (--draco for the
# core, --meshopt for the levels). Usage: bench/codec_sizes.sh CLI SHARED_DATA_DIR [OBJ...]
set -euo pipefail
cli=$1 data=$2
shift 2
inputs=("$@")
[ ${#inputs[@]} -gt 0 ] || inputs=("$data"/meshes/spot/spot.obj "$data"/meshes/ycb_banana/*.obj "$data"/meshes/danish_statue_maria/*.obj "$data"/meshes/smithsonian_usnm_1145291/*.obj)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sum() { local t=0 f; for f in "$@"; do [ -f "$f" ] && t=$((t + $(stat -c %s "$f"))); done; echo $t; }
echo "| scan | core .bin | core .bin, --draco | levels | levels, --meshopt (decoded form) | levels, --meshopt (compressed) |"
echo "|---|---|---|---|---|---|"
for obj in "${inputs[@]}"; do
  name=$(basename "$obj" .obj)
  "$cli" -q convert "$obj" -o "$work/plain"
  "$cli" -q convert "$obj" -o "$work/packed" --draco --meshopt
  core=$(sum "$work/plain/$name.bin")
  core_draco=$(sum "$work/packed/$name.bin")
  levels=$(sum "$work"/plain/"$name".lod*.bin)
  decoded=$(sum $(ls "$work"/packed/"$name".lod*.bin | grep -v '\.meshopt\.bin$'))
  packed=$(sum "$work"/packed/"$name".lod*.meshopt.bin)
  echo "| $name | $core | $core_draco ($((100 * core_draco / core))%) | $levels | $decoded | $packed ($((100 * packed / levels))%) |"
  rm -rf "$work/plain" "$work/packed"
done
