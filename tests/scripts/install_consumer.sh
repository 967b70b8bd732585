#!/usr/bin/env bash
# The installable library as another project meets it: `cmake --install` of this build into a fresh
# prefix, tests/install_consumer configured against that prefix alone (find_package(texmesh)), built with
# warnings as errors, and run: it converts, validates and streams a scan it writes. The consumer's first
# needed library must be libtinygltf (the link-order fix travelling with texmesh::gltf_ext).
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/tests/install_consumer" -B "$work/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
first=$(readelf -d "$work/consumer/texmesh_consumer" | awk '/NEEDED/ {print $NF; exit}')
case "$first" in
  "[libtinygltf.so"*) ;;
  *) echo "install_consumer: the consumer loads $first before libtinygltf; tinygltf calls may bind to libdraco's copy"; exit 1 ;;
esac
"$work/consumer/texmesh_consumer" "$work/run"
