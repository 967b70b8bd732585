// Where a tile lives on a static host (spec/README.md, "Addressing on a static host"): the URI templates
// of a TiledTexture expanded for one quality and tile, and a tile's byte range inside its quality's pack.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/tile_tables.h"

namespace texmesh {

// `{q}` becomes the quality in three digits, `{x}` and `{y}` the column and row in decimal.
std::string expand_uri_template(const std::string& uri_template, int quality, std::uint32_t x = 0, std::uint32_t y = 0);

// The texels tile `t` covers: [x0, x0 + width) by [y0, y0 + height); edge tiles are narrower or lower.
struct TileRect {
  std::uint32_t column = 0, row = 0, x0 = 0, y0 = 0, width = 0, height = 0;
};
// Tile `tile` (row-major, 0 <= tile < columns * rows; beyond that the rectangle is empty).
TileRect tile_rect(const TiledTexture& texture, std::uint32_t tile);

// Byte offset of every tile in every quality's pack, [quality][tiles + 1]: tile t spans
// [offsets[q][t], offsets[q][t + 1]).
std::vector<std::vector<std::uint64_t>> pack_offsets(const TiledTexture& texture, const TileTables& tables);

}  // namespace texmesh
