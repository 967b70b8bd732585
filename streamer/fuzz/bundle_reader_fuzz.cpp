// libFuzzer target: the bundle reader that inspect and extract use, on arbitrary bytes as the core file of
// a real bundle (TEXMESH_FUZZ_BUNDLE, so mutated JSON reaches real buffers, tables and images): the
// summary inspect prints, the extension and its tile tables, and the standalone level extract writes.
// Any outcome but a result or a UserError is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/inspect.h"
#include "texmesh/level_export.h"
#include "texmesh/tile_tables.h"
#include "texmesh/user_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path core = [] {
    const char* dir = std::getenv("TEXMESH_FUZZ_BUNDLE");
    const std::filesystem::path folder = dir ? std::filesystem::path(dir) : std::filesystem::temp_directory_path();
    return folder / ("fuzz-core-" + std::to_string(::getpid()) + ".gltf");
  }();
  { std::ofstream(core, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size)); }
  try {
    const texmesh::BundleSummary summary = texmesh::summarize_bundle(core);
    (void)texmesh::to_json(summary);
    (void)texmesh::to_text(summary);
  } catch (const texmesh::UserError&) {
  }
  try {
    const tinygltf::Model model = texmesh::load_gltf(core);
    const texmesh::StreamingExtension ext = texmesh::read_extension(model);
    for (std::size_t t = 0; t < ext.textures.size(); ++t) (void)texmesh::read_tile_tables(model, ext.textures[t], t);
    (void)texmesh::standalone_level(model, core.parent_path(), ext.levels.size() - 1);
  } catch (const texmesh::UserError&) {
  }
  return 0;
}
