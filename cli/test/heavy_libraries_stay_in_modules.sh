#!/usr/bin/env bash
# The executable must not load OpenImageIO or libcurl at start, nor the converter module OpenImageIO:
# they belong to the modules that a texture neither JPEG nor PNG and `stream URL` load
# (cli/module_loader.h). A direct dependency puts their dynamic loading back into every subcommand's
# start-up, or every conversion's (docs/benchmarks.md, Start-up).
# Usage: heavy_libraries_stay_in_modules.sh EXECUTABLE CONVERT_MODULE IMAGES_MODULE HTTP_MODULE
set -euo pipefail
exe=$1 convert_module=$2 images_module=$3 http_module=$4
needed() { readelf -d "$1" | awk '/NEEDED/ {gsub(/[][]/, "", $NF); print $NF}'; }
status=0
for lib in libOpenImageIO libcurl; do
  if needed "$exe" | grep -q "^$lib"; then
    echo "FAIL: $(basename "$exe") needs $lib directly"
    status=1
  fi
done
if needed "$convert_module" | grep -q '^libOpenImageIO'; then
  echo "FAIL: the converter module needs libOpenImageIO directly"
  status=1
fi
needed "$images_module" | grep -q '^libOpenImageIO' || { echo "FAIL: the image formats module does not need libOpenImageIO"; status=1; }
needed "$http_module" | grep -q '^libcurl' || { echo "FAIL: the HTTP module does not need libcurl"; status=1; }
[ $status -eq 0 ] && echo "the executable needs: $(needed "$exe" | tr '\n' ' ')"
exit $status
