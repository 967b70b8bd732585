// libFuzzer target: convert's glTF/GLB scan reader on arbitrary bytes, written as scan.glb (when they
// start with the GLB magic) or scan.gltf in a private folder: loading within the readers' bounds,
// meshopt and Draco decoding, accessors, the node tree, images. Any outcome but a Scan or an InputError
// is a bug: a crash, a sanitizer report, a hang, another exception type.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "texmesh/gltf_reader.h"
#include "texmesh/user_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path folder = fs::temp_directory_path() / ("texmesh-gltf-scan-fuzz-" + std::to_string(getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const fs::path file = folder / (glb ? "scan.glb" : "scan.gltf");
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  try {
    texmesh::SilentProgress quiet;
    texmesh::ScanReadOptions options;
    options.imageLimits.maxPixels = 1 << 22;  // keeps decoding a forged image's pixels out of the timeouts
    (void)texmesh::read_gltf(file, options, quiet, folder / "scratch");
  } catch (const texmesh::InputError&) {
  }
  return 0;
}
