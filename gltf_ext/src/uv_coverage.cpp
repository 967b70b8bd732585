#include "texmesh/uv_coverage.h"

#include <algorithm>
#include <cmath>

#include "texmesh/tile_addressing.h"

namespace texmesh {

UvTriangle uv_triangle(std::span<const float> tc, const std::uint32_t* tri) {
  UvTriangle t;
  const double du = std::floor(tc[2 * std::size_t(tri[0])]), dv = std::floor(tc[2 * std::size_t(tri[0]) + 1]);
  for (int k = 0; k < 3; ++k) {
    t.u[k] = tc[2 * std::size_t(tri[k])] - du;
    t.v[k] = tc[2 * std::size_t(tri[k]) + 1] - dv;
  }
  return t;
}

bool uv_overlaps(const UvTriangle& t, double x0, double y0, double x1, double y1) {
  const double minu = std::min({t.u[0], t.u[1], t.u[2]}), maxu = std::max({t.u[0], t.u[1], t.u[2]});
  const double minv = std::min({t.v[0], t.v[1], t.v[2]}), maxv = std::max({t.v[0], t.v[1], t.v[2]});
  if (maxu < x0 || minu > x1 || maxv < y0 || minv > y1) return false;
  for (int e = 0; e < 3; ++e) {
    const int a = e, b = (e + 1) % 3, c = (e + 2) % 3;
    const double nx = t.v[b] - t.v[a], ny = t.u[a] - t.u[b];  // edge normal
    const double side = nx * (t.u[c] - t.u[a]) + ny * (t.v[c] - t.v[a]);
    double best = -INFINITY;
    for (double x : {x0, x1})
      for (double y : {y0, y1}) best = std::max(best, (side >= 0 ? 1 : -1) * (nx * (x - t.u[a]) + ny * (y - t.v[a])));
    if (best < 0) return false;  // the whole box is outside this edge
  }
  return true;
}

std::vector<std::uint8_t> tiles_reached(const TiledTexture& g, std::span<const float> tc, std::span<const std::uint32_t> tris) {
  const int columns = int(g.columns), rows = int(g.rows);
  const double width = g.width, height = g.height;
  std::vector<std::uint8_t> used(g.tileCount(), 0);
  for (std::size_t i = 0; i + 2 < tris.size(); i += 3) {
    const UvTriangle t = uv_triangle(tc, &tris[i]);
    const double minu = std::min({t.u[0], t.u[1], t.u[2]}), maxu = std::max({t.u[0], t.u[1], t.u[2]});
    const double minv = std::min({t.v[0], t.v[1], t.v[2]}), maxv = std::max({t.v[0], t.v[1], t.v[2]});
    // Tiles in texel units, the triangle possibly spanning the texture's repetition. A cell index is held
    // within 2^20 tiles of the texture (no real UV lies a million tiles away), so a hostile coordinate
    // (1e20) cannot overflow the int it becomes; a NaN counts as cell 0.
    auto cell = [](double x) { return x == x ? static_cast<int>(std::clamp(std::floor(x), -1048576.0, 1048576.0)) : 0; };
    const int x_lo = cell(minu * width / g.tileWidth), x_hi = cell(maxu * width / g.tileWidth);
    const int y_lo = cell(minv * height / g.tileHeight), y_hi = cell(maxv * height / g.tileHeight);
    for (int y = y_lo; y <= std::min(y_hi, y_lo + 2 * rows); ++y)
      for (int x = x_lo; x <= std::min(x_hi, x_lo + 2 * columns); ++x) {
        const int wx = ((x % columns) + columns) % columns, wy = ((y % rows) + rows) % rows;
        const std::size_t tile = std::size_t(wy * columns + wx);
        if (used[tile]) continue;
        // the tile's box in UV units of this repetition
        const TileRect r = tile_rect(g, std::uint32_t(tile));
        const double bx0 = (double(x / columns) * width + double(r.x0)) / width, bx1 = bx0 + double(r.width) / width;
        const double by0 = (double(y / rows) * height + double(r.y0)) / height, by1 = by0 + double(r.height) / height;
        if (uv_overlaps(t, bx0, by0, bx1, by1)) used[tile] = 1;
      }
  }
  return used;
}

}  // namespace texmesh
