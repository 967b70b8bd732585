// tinygltf's implementation for the WebAssembly build (natively it comes from Debian's libtinygltf.so).
// Image decoding, image writing and external images are compiled out for every file of the build
// (web/wasm/CMakeLists.txt): the scheduler reads JSON and tables only.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
