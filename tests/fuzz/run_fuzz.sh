#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time, its corpus seeded with what it reads in practice:
#   validate_fuzz, bundle_reader_fuzz   a small converted bundle's .gltf and .glb (the fuzzer resolves
#                                       external files in its folder) and tests/fuzz/seeds
#   stream_response_fuzz                responses to the first requests of a stream of that bundle
#   obj_mtl_fuzz                        the generated scan's OBJ and MTL and, when SHARED is given, the
#                                       peer corpus of malformed OBJ files in SHARED/obj-edge-cases
#   gltf_scan_fuzz                      the generated scan as gltfpack exports it (quantized, meshopt
#                                       compressed, plain; GLB with the texture inside) and tests/fuzz/seeds
#   ply_fuzz                            the generated scan as assimp exports it (ASCII and binary PLY)
# Crashes land in WORK/artifacts; any crash, leak, timeout or sanitizer report fails the run.
# Usage: tests/fuzz/run_fuzz.sh TARGET FUZZER CLI MAKE_TEST_SCAN WORK SECONDS [SHARED]
set -euo pipefail
target=$1 fuzzer=$2 cli=$3 make_scan=$4 work=$5 seconds=$6 shared=${7:-}
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
"$make_scan" -o "$work/scan" --name vase --triangles 600 --texture 128 >/dev/null
"$cli" -q convert "$work/scan/vase.obj" -o "$work/bundle" --tiles 2x2
dict="$here/gltf.dict"
case "$target" in
  validate_fuzz|bundle_reader_fuzz)
    "$cli" -q convert "$work/scan/vase.obj" -o "$work/bundle-glb" --tiles 2x2 --glb
    cp "$work/bundle-glb/vase.glb" "$work/corpus/seed.glb"
    cp "$work/bundle/vase.gltf" "$here"/seeds/* "$work/corpus/" ;;
  stream_response_fuzz)
    # A seed per early request: its number, mode 0 (answer with these bytes), a real file's bytes.
    python3 - "$work/bundle" "$work/corpus" <<'PY'
import os, sys
bundle, corpus = sys.argv[1:]
files = ["vase.gltf", "vase.bin", "vase.tables.bin", "tiles/0/q050/tables.jpg", "tiles/0/q050/0_0.jpg"]
for request in range(12):
    for name in files:
        path = os.path.join(bundle, name)
        if os.path.exists(path):
            with open(path, "rb") as f, open(os.path.join(corpus, f"r{request:02d}-{os.path.basename(name)}"), "wb") as out:
                out.write(bytes([request, 0]) + f.read()[:65536])
PY
    ;;
  obj_mtl_fuzz)
    dict="$here/obj.dict"
    cp "$work/scan/vase.obj" "$work/scan/vase.mtl" "$work/corpus/"
    if [ -n "$shared" ] && [ -d "$shared/obj-edge-cases" ]; then
      find "$shared/obj-edge-cases" -maxdepth 1 \( -name '*.obj' -o -name '*.mtl' \) -size -256k -exec cp {} "$work/corpus/" \;
    else
      echo "obj_mtl_fuzz: no shared obj-edge-cases corpus; seeding with the generated scan only"
    fi ;;
  gltf_scan_fuzz)
    for flags in "" "-c" "-noq"; do
      gltfpack -i "$work/scan/vase.obj" -o "$work/corpus/vase${flags}.glb" $flags >/dev/null
    done
    cp "$here"/seeds/* "$work/corpus/" ;;
  ply_fuzz)
    dict="$here/ply.dict"
    assimp export "$work/scan/vase.obj" "$work/corpus/vase-ascii.ply" -fply >/dev/null
    assimp export "$work/scan/vase.obj" "$work/corpus/vase-binary.ply" -fplyb >/dev/null ;;
  *) echo "run_fuzz.sh: unknown target '$target'" >&2; exit 2 ;;
esac
echo "fuzzing $target for $seconds s ($(ls "$work/corpus" | wc -l) seeds)"
status=0
TEXMESH_FUZZ_BUNDLE="$work/bundle" "$fuzzer" "$work/corpus" -dict="$dict" -max_total_time="$seconds" -max_len=262144 \
  -timeout=20 -rss_limit_mb=3072 -artifact_prefix="$work/artifacts/" -print_final_stats=1 > "$work/fuzz.log" 2>&1 || status=$?
grep -v "^#[0-9]*.*\(NEW\|REDUCE\|pulse\)" "$work/fuzz.log" | tail -12
if [ "$status" -ne 0 ]; then
  # The report last, where a log cut to its tail still shows it: what went wrong, where, and the input.
  echo "== $target failed (exit $status); the report, from $work/fuzz.log:"
  grep -m1 -A45 "ERROR: \|runtime error: \|deadly signal\|out-of-memory\|Timeout" "$work/fuzz.log" |
    grep -v "^  [A-Z][a-z].*: *[0-9a-f ]*$\|^\(=>\|  \)0x[0-9a-f]*: \| in fuzzer::\| in __libc_start\| in _start \| in main (" || true
  for crash in "$work"/artifacts/*; do
    [ -f "$crash" ] || continue
    echo "input $crash ($(stat -c %s "$crash") bytes)$([ "$(stat -c %s "$crash")" -le 4096 ] && echo ", base64:")"
    [ "$(stat -c %s "$crash")" -le 4096 ] && base64 -w0 "$crash" && echo
  done
  exit 1
fi
echo "fuzzing $target done: no crash, leak, timeout or sanitizer report"
