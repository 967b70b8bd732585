#!/usr/bin/env bash
# JPEG and PNG textures convert without OpenImageIO; every other format loads it as a module
# (cli/images_module.h). With the module present a TIFF or TGA texture converts to a valid bundle; with
# it missing, JPEG and PNG scans still convert and a TIFF scan fails with one line naming the file; a
# broken TIFF fails through the module with one line too.
# Usage: image_formats_module.sh EXECUTABLE MAKE_TEST_SCAN WORK_DIR
set -euo pipefail
exe=$1 make_scan=$2 work=$3
modules=$(dirname "$exe")
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

for format in jpg png tif tga; do
  "$make_scan" -o "$work/$format" --name s --triangles 2000 --texture 256 --texture-format "$format" >/dev/null
  "$exe" --quiet convert "$work/$format/s.obj" -o "$work/$format/bundle" || fail "the $format scan did not convert"
  "$exe" --quiet validate "$work/$format/bundle/s.gltf" >/dev/null || fail "the $format scan's bundle is not valid"
done

# A TIFF cut short: the module's error crosses into the converter as one line naming the file.
cut="$work/tif-cut"
cp -r "$work/tif" "$cut" && rm -rf "$cut/bundle"
head -c $(($(stat -c %s "$cut/s_texture.tif") / 2)) "$work/tif/s_texture.tif" >"$cut/s_texture.tif"
set +e
"$exe" --quiet convert "$cut/s.obj" -o "$cut/bundle" 2>"$work/err"
status=$?
set -e
[ $status -eq 2 ] || fail "a cut TIFF gave exit $status, not 2: $(cat "$work/err")"
[ "$(wc -l <"$work/err")" -eq 1 ] && grep -q "s_texture.tif: corrupt or truncated image" "$work/err" || fail "a cut TIFF said: $(cat "$work/err")"
[ ! -e "$cut/bundle" ] || fail "the failed run left output"

# The executable and its converter module alone (modules are found beside the executable).
lone="$work/without-images-module"
mkdir -p "$lone"
cp "$exe" "$modules/texmesh-convert.so" "$lone/"
for format in jpg png; do
  "$lone/$(basename "$exe")" --quiet convert "$work/$format/s.obj" -o "$work/$format/again" || fail "the $format scan needs the image formats module"
  cmp -s "$work/$format/bundle/s.gltf" "$work/$format/again/s.gltf" || fail "the $format scan converts differently without the module"
done
# A JPEG whose metadata pushes its frame header past the first 64 KiB (three 60 KB APP1 segments, as
# cameras' EXIF thumbnails and colour profiles do) is still TurboJPEG's.
big="$work/jpg-metadata"
cp -r "$work/jpg" "$big" && rm -rf "$big/bundle" "$big/again"
python3 - "$work/jpg/s_texture.jpg" "$big/s_texture.jpg" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
app1 = b"\xff\xe1" + (60002).to_bytes(2, "big") + b"x" * 60000
open(sys.argv[2], "wb").write(data[:2] + app1 * 3 + data[2:])
PY
"$lone/$(basename "$exe")" --quiet convert "$big/s.obj" -o "$big/bundle" || fail "a JPEG with 180 KB of metadata needs the image formats module"
set +e
"$lone/$(basename "$exe")" --quiet convert "$work/tif/s.obj" -o "$work/tif/again" 2>"$work/err"
status=$?
set -e
[ $status -ne 0 ] || fail "a TIFF scan converted without the image formats module"
[ "$(wc -l <"$work/err")" -eq 1 ] || fail "not one line: $(cat "$work/err")"
grep -q "s_texture.tif.*reader of other formats is missing" "$work/err" || fail "the error does not name the file and the cause: $(cat "$work/err")"
[ ! -e "$work/tif/again" ] || fail "the failed run left output"
echo "jpg, png, tif, tga convert; without the module jpg and png still do and tif says: $(cat "$work/err") (exit $status)"
