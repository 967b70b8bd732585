#!/usr/bin/env bash
# Installs everything texmesh-gltf needs to build and test, from Debian packages and the npm registry.
# Safe to run again: apt-get and `npm ci` skip what is already in place.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"

apt_packages=(
  # build
  build-essential cmake ninja-build pkg-config
  # the six libraries of the design, and what they need
  libtinygltf-dev nlohmann-json3-dev libdraco-dev libopenimageio-dev libturbojpeg0-dev libpng-dev libjpeg62-turbo-dev
  libcli11-dev libmeshoptimizer-dev libcurl4-openssl-dev libeigen3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev libtinyobjloader-dev gltfpack assimp-utils
  clang libclang-rt-14-dev
  # real components the tests drive: a browser, static HTTP servers, traffic shaping
  chromium nginx python3 iproute2
  # the browser runtime's WebAssembly scheduler
  emscripten
)
# Node.js and npm come with the machine; Debian's own packages are the fallback.
command -v npm >/dev/null 2>&1 || apt_packages+=(nodejs npm)

missing=()
for p in "${apt_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: apt-get install ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Test-side JavaScript tools, pinned by tests/js/package-lock.json (no browser download: Debian's chromium is used).
if [ ! -d "$here/tests/js/node_modules" ] || [ "$here/tests/js/package-lock.json" -nt "$here/tests/js/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in tests/js"
  (cd "$here/tests/js" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
fi
# The browser runtime's one dependency, three.js, pinned by web/package-lock.json (`texmesh-gltf view` serves it).
if [ ! -d "$here/web/node_modules" ] || [ "$here/web/package-lock.json" -nt "$here/web/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in web"
  (cd "$here/web" && npm ci --no-audit --no-fund --loglevel=error)
fi
echo "install-deps: done"
