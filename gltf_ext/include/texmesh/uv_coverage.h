// Where triangles reach in texture space: the one definition the converter (which tiles it marks used,
// which texels it weighs) and validate (which tiles must be marked used) share. Texture coordinates are
// in glTF orientation; outside [0, 1) the texture repeats (glTF's default wrap).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "texmesh/extension.h"

namespace texmesh {

// A triangle's UV corners, translated by whole repetitions of the texture so the first corner lies in
// [0, 1): a triangle that crosses a wrap boundary is then tested as the texture repeating.
struct UvTriangle {
  double u[3], v[3];
};
// `texcoords`: u, v per vertex; `triangle`: three vertex indices, which the caller has range-checked.
UvTriangle uv_triangle(std::span<const float> texcoords, const std::uint32_t* triangle);

// Separating-axis test of a triangle against the box [x0, x1] x [y0, y1] (UV units).
bool uv_overlaps(const UvTriangle& t, double x0, double y0, double x1, double y1);

// Per tile of `texture`'s grid: 1 when some triangle overlaps it, else 0 (spec, usedTiles).
std::vector<std::uint8_t> tiles_reached(const TiledTexture& texture, std::span<const float> texcoords, std::span<const std::uint32_t> triangles);

}  // namespace texmesh
