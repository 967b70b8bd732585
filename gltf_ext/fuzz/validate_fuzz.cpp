// libFuzzer target: validate (and through it the extension reader, the table readers and the level
// reader) on arbitrary bytes as a .gltf or .glb. Any outcome but a UserError or a list of violations is a
// bug: a crash, a sanitizer report, a hang or an unexpected exception type.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "texmesh/bundle_validation.h"
#include "texmesh/user_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // External files resolve in TEXMESH_FUZZ_BUNDLE, a real bundle's folder (so that mutated JSON reaches
  // the level and table rules with real buffers behind it), else in a folder that does not exist.
  static const std::filesystem::path folder = [] {
    const char* dir = std::getenv("TEXMESH_FUZZ_BUNDLE");
    return dir ? std::filesystem::path(dir) : std::filesystem::temp_directory_path() / "texmesh-fuzz-nowhere";
  }();
  const std::vector<std::uint8_t> bytes(data, data + size);
  try {
    texmesh::validate_bundle_bytes(bytes, "fuzz.gltf", folder, {false, {}});
  } catch (const texmesh::UserError&) {
  }
  return 0;
}
