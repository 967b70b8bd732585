// The fragment map (paper, section V-A): the texture cut into columns x rows tiles whose nominal sides
// are multiples of 16 (JPEG's 4:2:0 macroblock), at most 16 x 16; the last column and row are narrower
// when the texture is not a multiple of the tile size. Plus which texels the UVs reach (which tiles:
// texmesh/uv_coverage.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "texmesh/tile_options.h"

namespace texmesh {

struct TileGrid {
  int width = 0, height = 0;          // texture, texels
  int tileWidth = 0, tileHeight = 0;  // nominal tile size, multiples of 16
  int columns = 0, rows = 0;

  int count() const { return columns * rows; }
  // The texel rectangle of tile (x, y): [x0, x0 + w) x [y0, y0 + h).
  int x0(int x) const { return x * tileWidth; }
  int y0(int y) const { return y * tileHeight; }
  int w(int x) const { return std::min(tileWidth, width - x0(x)); }
  int h(int y) const { return std::min(tileHeight, height - y0(y)); }
  // The tile a texture coordinate falls in (glTF orientation, wrapped into [0, 1)).
  int tile_of(float u, float v) const;
};

// Automatic: tiles of at least 128 texels a side and at most 16 x 16 of them (the paper's finding).
// The request is checked by check_convert_options; throws UserError when the tile size it names cuts this
// texture into more than 16 x 16 tiles.
TileGrid plan_tile_grid(int width, int height, const TileGridRequest& request);

// Per texel (row-major, width x height): 1 when some triangle covers the texel's centre or one of its
// corners lies in it; what a renderer can sample, short of filtering across edges.
std::vector<std::uint8_t> texels_reached(int width, int height, std::span<const float> texcoords, std::span<const std::uint32_t> triangles);

// Per texel: how much the picture's error there counts. 0 where the UVs do not reach; where they do,
// the model surface the texel covers (`by_surface`: each triangle's area spread evenly over its texels,
// since texels that cover more surface cover more of the screen) or 1 each; scaled so the weights of
// the reached texels average 1. `threads` (0: one per core) share the rows; the result does not depend
// on how many.
std::vector<float> texel_weights(int width, int height, std::span<const float> texcoords, std::span<const float> positions,
                                 std::span<const std::uint32_t> triangles, bool by_surface, int threads = 0);

}  // namespace texmesh
