#include "texmesh/streaming_bundle_file.h"

#include "texmesh/gltf_file.h"
#include "texmesh/user_error.h"

namespace texmesh {

StreamingBundle load_streaming_bundle(const std::filesystem::path& path) {
  const tinygltf::Model model = load_gltf(path);
  StreamingBundle b;
  b.folder = std::filesystem::absolute(path).parent_path();
  b.ext = read_extension(model);
  if (b.ext.textures.empty()) throw UserError(path.string() + ": the bundle has no tiled textures to stream");
  for (std::size_t t = 0; t < b.ext.textures.size(); ++t) {
    b.tables.push_back(read_tile_tables(model, b.ext.textures[t], t));
    if (b.ext.textures[t].progressive) b.tables.back().progressive = read_progressive_tables(model, b.ext.textures[t], t, b.tables.back().used);
  }
  return b;
}

}  // namespace texmesh
