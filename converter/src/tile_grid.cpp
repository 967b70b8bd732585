#include "tile_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "parallel.h"
#include "texmesh/user_error.h"
#include "texmesh/uv_coverage.h"

namespace texmesh {
namespace {

int round_up16(int v) { return (v + 15) / 16 * 16; }

float wrap(float t) {
  const float f = t - std::floor(t);
  return f >= 1.0f ? 0.0f : f;
}

}  // namespace

int TileGrid::tile_of(float u, float v) const {
  const int x = std::min(columns - 1, static_cast<int>(wrap(u) * float(width)) / tileWidth);
  const int y = std::min(rows - 1, static_cast<int>(wrap(v) * float(height)) / tileHeight);
  return y * columns + x;
}

TileGrid plan_tile_grid(int width, int height, const TileGridRequest& r) {
  TileGrid g;
  g.width = width;
  g.height = height;
  if (r.tileSize > 0) {
    g.tileWidth = g.tileHeight = r.tileSize;
  } else if (r.columns > 0 && r.rows > 0) {
    g.tileWidth = round_up16((width + r.columns - 1) / r.columns);
    g.tileHeight = round_up16((height + r.rows - 1) / r.rows);
  } else {
    const int side = std::max(128, round_up16((std::max(width, height) + 15) / 16));
    g.tileWidth = g.tileHeight = side;
  }
  // A texture smaller than a tile is one tile, its nominal size the texture's rounded up to 16.
  g.tileWidth = std::min(g.tileWidth, round_up16(width));
  g.tileHeight = std::min(g.tileHeight, round_up16(height));
  g.columns = (width + g.tileWidth - 1) / g.tileWidth;
  g.rows = (height + g.tileHeight - 1) / g.tileHeight;
  if (g.columns > 16 || g.rows > 16)
    throw UserError("tile size " + std::to_string(g.tileWidth) + " cuts the " + std::to_string(width) + "x" + std::to_string(height) +
                    " texture into " + std::to_string(g.columns) + "x" + std::to_string(g.rows) + " tiles; at most 16x16 are allowed");
  return g;
}

namespace {

// Calls `visit(x, y)` (wrapped into the texture) for every texel a triangle covers: its corners' texels
// and every texel whose centre lies inside it; a triangle spanning many repetitions gives its corners only.
template <typename Visit>
void for_each_texel(int width, int height, const UvTriangle& t, Visit&& visit) {
  // Wrapping is needed only outside the texture; the two 64-bit divisions cost more than the test.
  auto wrapped = [](long v, long size) { return v >= 0 && v < size ? v : ((v % size) + size) % size; };
  auto at = [&](long x, long y) { visit(wrapped(x, width), wrapped(y, height)); };
  double px[3], py[3];
  for (int k = 0; k < 3; ++k) {
    px[k] = t.u[k] * width;
    py[k] = t.v[k] * height;
    at(static_cast<long>(std::floor(px[k])), static_cast<long>(std::floor(py[k])));
  }
  const double area = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
  if (area == 0) return;
  const double orientation = area > 0 ? 1.0 : -1.0;
  const long y0 = static_cast<long>(std::floor(std::min({py[0], py[1], py[2]}))), y1 = static_cast<long>(std::ceil(std::max({py[0], py[1], py[2]})));
  const long x0 = static_cast<long>(std::floor(std::min({px[0], px[1], px[2]}))), x1 = static_cast<long>(std::ceil(std::max({px[0], px[1], px[2]})));
  if ((x1 - x0) * (y1 - y0) > 4l * width * height) return;
  for (long y = y0; y <= y1; ++y)
    for (long x = x0; x <= x1; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      // The centre's barycentric weights are edge / area; their signs are the edges' times the area's,
      // without the three divisions.
      double w[3];
      for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        w[k] = orientation * ((px[b] - px[a]) * (cy - py[a]) - (py[b] - py[a]) * (cx - px[a]));
      }
      if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0) at(x, y);
    }
}

double surface_area(std::span<const float> p, const std::uint32_t* tri) {
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    e1[k] = double(p[3 * std::size_t(tri[1]) + std::size_t(k)]) - p[3 * std::size_t(tri[0]) + std::size_t(k)];
    e2[k] = double(p[3 * std::size_t(tri[2]) + std::size_t(k)]) - p[3 * std::size_t(tri[0]) + std::size_t(k)];
  }
  const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  return 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
}

}  // namespace

std::vector<std::uint8_t> texels_reached(int width, int height, std::span<const float> tc, std::span<const std::uint32_t> tris) {
  std::vector<std::uint8_t> reached(std::size_t(width) * std::size_t(height), 0);
  for (std::size_t i = 0; i + 2 < tris.size(); i += 3)
    for_each_texel(width, height, uv_triangle(tc, &tris[i]), [&](long x, long y) { reached[std::size_t(y) * std::size_t(width) + std::size_t(x)] = 1; });
  return reached;
}

std::vector<float> texel_weights(int width, int height, std::span<const float> tc, std::span<const float> positions, std::span<const std::uint32_t> tris,
                                 bool by_surface, int threads) {
  // One buffer, the weights themselves: a texel no triangle reached stays 0, one reached only by
  // triangles without area is marked with the least normal float (a floor lifts it below).
  constexpr float kReachedWithoutArea = std::numeric_limits<float>::min();
  std::vector<float> weight(std::size_t(width) * std::size_t(height), 0.0f);
  // Each thread owns a band of rows and adds the triangles that reach it, in triangle order: the same
  // sums, to the bit, as one thread adding them all.
  const int bands = std::clamp(hardware_threads(threads), 1, std::max(1, height / 64));
  auto add_band = [&](int band) {
    const std::size_t first = std::size_t(height) * std::size_t(band) / std::size_t(bands) * std::size_t(width),
                      last = std::size_t(height) * std::size_t(band + 1) / std::size_t(bands) * std::size_t(width);
    std::vector<std::size_t> texels;
    for (std::size_t i = 0; i + 2 < tris.size(); i += 3) {
      const UvTriangle t = uv_triangle(tc, &tris[i]);
      // Rows it visits, when it does not wrap: a triangle wholly in another band is that band's.
      const double lo = std::floor(std::min({t.v[0], t.v[1], t.v[2]}) * double(height)), hi = std::ceil(std::max({t.v[0], t.v[1], t.v[2]}) * double(height));
      if (lo >= 0 && hi < height && (std::size_t(hi + 1) * std::size_t(width) <= first || std::size_t(lo) * std::size_t(width) >= last)) continue;
      texels.clear();
      for_each_texel(width, height, t, [&](long x, long y) { texels.push_back(std::size_t(y) * std::size_t(width) + std::size_t(x)); });
      // The triangle's surface spread evenly over the texels it covers.
      const float share = by_surface ? float(surface_area(positions, &tris[i]) / double(texels.size())) : 1.0f;
      for (std::size_t k : texels) {
        if (k < first || k >= last) continue;
        if (!by_surface) weight[k] = 1;
        else if (share > 0) weight[k] += share;
        else weight[k] = std::max(weight[k], kReachedWithoutArea);
      }
    }
  };
  run_side_by_side(std::size_t(bands), [&](std::size_t band) { add_band(int(band)); });
  double total = 0;
  std::size_t covered = 0, reached = 0;
  for (float w : weight) {
    const bool has_area = w > kReachedWithoutArea;
    total += has_area ? double(w) : 0.0;
    covered += has_area;
    reached += w > 0;
  }
  // A texel that the UVs reach but whose triangles have no area still counts a little.
  const double floor_weight = covered && total > 0 ? 1e-3 * total / double(covered) : 1.0;
  double sum = 0;
  for (float& w : weight)
    if (w > 0) {
      w = float(std::max(double(w), floor_weight));
      sum += w;
    }
  if (sum > 0) {
    const float scale = float(double(reached) / sum);
    for (float& w : weight) w *= scale;
  }
  return weight;
}

}  // namespace texmesh
