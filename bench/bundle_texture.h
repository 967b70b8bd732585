// What the quality benchmarks (texture_quality.cpp, progressive_tiles.cpp) read alike: a file's bytes,
// the original texture as the converter tiled it, the finest level's triangles, a stored tile decoded.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "texmesh/gltf_file.h"
#include "texmesh/image_io.h"
#include "texmesh/image_scale.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/level_reader.h"
#include "texmesh/streaming_bundle_file.h"
#include "texmesh/tile_addressing.h"
#include "texture_tiles.h"

namespace texmesh::bench {

inline std::vector<std::uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot read");
  return {std::istreambuf_iterator<char>(in), {}};
}

// The original texture with alpha dropped and grey kept grey: what the tiles were encoded from.
inline Pixels reference_texture(const std::string& path) { return opaque_pixels(load_pixels(probe_image(path, path, 0))); }

// Every triangle of the level, its primitives one after another.
inline std::vector<std::uint32_t> all_triangles(const LevelGeometry& level) {
  std::vector<std::uint32_t> out;
  for (const auto& part : level.primitives) out.insert(out.end(), part.indices.begin(), part.indices.end());
  return out;
}

// Tile `t` of the first tiled texture at ladder index `k`, spliced with its quality's tables and decoded.
inline std::vector<std::uint8_t> decode_stored_tile(const StreamingBundle& bundle, std::size_t k, std::uint32_t t, int channels, int& w, int& h) {
  const TiledTexture& tex = bundle.ext.textures[0];
  const int q = tex.qualities[k];
  const TileRect r = tile_rect(tex, t);
  return decode_jpeg(splice_jpeg_tables(read_file(bundle.folder / expand_uri_template(tex.jpegTablesUri, q)),
                                        read_file(bundle.folder / expand_uri_template(tex.tileUri, q, r.column, r.row))),
                     channels, w, h);
}

// The first tiled texture's fallback (the core texture) scaled up to the texture's size, as the client
// shows it before any tile arrives.
inline std::vector<std::uint8_t> fallback_shown(const StreamingBundle& bundle, const tinygltf::Model& model, const Pixels& ref) {
  const TiledTexture& tex = bundle.ext.textures[0];
  const tinygltf::Image& image = model.images[std::size_t(model.textures[std::size_t(tex.texture)].source)];
  int w = 0, h = 0;
  const std::vector<std::uint8_t> small = decode_jpeg(read_file(bundle.folder / image.uri), ref.channels, w, h);
  return scale_bilinear(small, w, h, ref.channels, ref.width, ref.height);
}

}  // namespace texmesh::bench
