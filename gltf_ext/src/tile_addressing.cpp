#include "texmesh/tile_addressing.h"

#include <algorithm>
#include <cstdio>

namespace texmesh {

std::string expand_uri_template(const std::string& uri_template, int quality, std::uint32_t x, std::uint32_t y) {
  char q[8];
  std::snprintf(q, sizeof q, "%03d", quality);
  std::string out;
  for (std::size_t i = 0; i < uri_template.size(); ++i) {
    const std::string_view rest = std::string_view(uri_template).substr(i);
    if (rest.starts_with("{q}")) out += q;
    else if (rest.starts_with("{x}")) out += std::to_string(x);
    else if (rest.starts_with("{y}")) out += std::to_string(y);
    else {
      out += uri_template[i];
      continue;
    }
    i += 2;
  }
  return out;
}

TileRect tile_rect(const TiledTexture& t, std::uint32_t tile) {
  TileRect r;
  r.column = tile % t.columns;
  r.row = tile / t.columns;
  r.x0 = r.column * t.tileWidth;
  r.y0 = r.row * t.tileHeight;
  r.width = std::min(t.tileWidth, t.width - std::min(t.width, r.x0));
  r.height = std::min(t.tileHeight, t.height - std::min(t.height, r.y0));
  return r;
}

std::vector<std::vector<std::uint64_t>> pack_offsets(const TiledTexture& texture, const TileTables& tables) {
  const std::size_t tiles = texture.tileCount();
  std::vector<std::vector<std::uint64_t>> out(texture.qualities.size(), std::vector<std::uint64_t>(tiles + 1, 0));
  for (std::size_t q = 0; q < texture.qualities.size(); ++q)
    for (std::size_t t = 0; t < tiles; ++t) out[q][t + 1] = out[q][t] + tables.size(q, t, tiles);
  return out;
}

}  // namespace texmesh
