#!/usr/bin/env bash
# Every test, on a fresh machine: installs what it needs, builds, runs the whole ctest suite (unit,
# integration, Khronos validator, browser, network), then an ASan+UBSan build of the unit and integration
# tests, then the libFuzzer targets for a bounded time each.
#
# --quick: the everyday tier, a few minutes on a built tree: the release build and every C++ test and
# command-line check that needs neither the shared scans' bundles (label scans) nor a browser, Node.js or a network
# (unit tests, the reader and converter integration tests, the conformance suite, the installed
# package's consumer). The full run is what CI runs.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
jobs=$(nproc)

scripts/install-deps.sh

if [ "${1:-}" = "--quick" ]; then
  echo "== release build and the quick tier"
  cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build build/release -j "$jobs"
  ctest --test-dir build/release --output-on-failure -j "$jobs" -LE "js|network|browser|scans"
  echo "== quick tier passed (the full suite: scripts/test.sh)"
  exit 0
fi

echo "== release build and all tests"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build/release -j "$jobs"
ctest --test-dir build/release --output-on-failure -j "$jobs"

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build, unit and integration tests"
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTEXMESH_SANITIZE=ON -DTEXMESH_BUILD_BENCH=OFF -DTEXMESH_WASM=OFF >/dev/null
cmake --build build/asan -j "$jobs"
# detect_odr_violation=0: the CLI's modules (cli/module_loader.h) carry their own copies of the static
# libraries beside the executable's, by design; none exports them, so no symbol is interposed.
# intercept_tls_get_addr=0: the module's libraries keep thread-locals in dynamic TLS, whose scan crashes
# LeakSanitizer's tracer now and then at exit (google/sanitizers#1322); leaks are still checked.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_odr_violation=0:intercept_tls_get_addr=0 LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j "$jobs" -L "unit|integration|scans" -LE js

echo "== libFuzzer (clang, ASan+UBSan), 60 s each: validate, the bundle reader of inspect/extract, the stream client's handling of responses, the OBJ/MTL, PLY and glTF scan readers"
CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTEXMESH_FUZZ=ON -DTEXMESH_BUILD_TESTS=OFF -DTEXMESH_BUILD_BENCH=OFF -DTEXMESH_WASM=OFF >/dev/null
cmake --build build/fuzz -j "$jobs" --target validate_fuzz bundle_reader_fuzz stream_response_fuzz obj_mtl_fuzz ply_fuzz gltf_scan_fuzz
for fuzzer in build/fuzz/gltf_ext/validate_fuzz build/fuzz/streamer/bundle_reader_fuzz build/fuzz/streamer/stream_response_fuzz build/fuzz/converter/obj_mtl_fuzz build/fuzz/converter/ply_fuzz build/fuzz/converter/gltf_scan_fuzz; do
  name=$(basename "$fuzzer")
  tests/fuzz/run_fuzz.sh "$name" "$fuzzer" build/release/cli/texmesh-gltf build/release/tools/make_test_scan/make_test_scan "build/fuzz/run-$name" 60 "$root/../shared/data"
done

echo "== all tests passed"
