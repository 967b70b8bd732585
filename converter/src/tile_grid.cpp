#include "tile_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "parallel.h"
#include "texel_runs.h"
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
  auto mark = [&](long x, long y) { reached[wrapped_texel_index(x, y, width, height)] = 1; };
  for (std::size_t i = 0; i + 2 < tris.size(); i += 3)
    for_each_texel_run(width, height, uv_triangle(tc, &tris[i]), mark, [&](long y, long begin, long end) {
      if (y >= 0 && y < height && begin >= 0 && end <= width)
        std::fill_n(&reached[std::size_t(y) * std::size_t(width) + std::size_t(begin)], end - begin, std::uint8_t(1));
      else
        for (long x = begin; x < end; ++x) mark(x, y);
    });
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
    // A triangle's texels: its corners (wrapped) and its runs (unwrapped, as the rasterizer gives them).
    struct Run {
      long y, begin, end;
    };
    std::vector<Run> runs;
    for (std::size_t i = 0; i + 2 < tris.size(); i += 3) {
      const UvTriangle t = uv_triangle(tc, &tris[i]);
      // Rows it visits, when it does not wrap: a triangle wholly in another band is that band's.
      const double lo = std::floor(std::min({t.v[0], t.v[1], t.v[2]}) * double(height)), hi = std::ceil(std::max({t.v[0], t.v[1], t.v[2]}) * double(height));
      if (lo >= 0 && hi < height && (std::size_t(hi + 1) * std::size_t(width) <= first || std::size_t(lo) * std::size_t(width) >= last)) continue;
      std::size_t corners[3];
      int corner_count = 0;
      runs.clear();
      std::size_t count = 0;
      for_each_texel_run(
          width, height, t, [&](long x, long y) { corners[corner_count++] = wrapped_texel_index(x, y, width, height); },
          [&](long y, long begin, long end) {
            runs.push_back({y, begin, end});
            count += std::size_t(end - begin);
          });
      // The triangle's surface spread evenly over the texels it covers (a corner's texel counts again
      // when its centre is inside too).
      const float share = by_surface ? float(surface_area(positions, &tris[i]) / double(count + std::size_t(corner_count))) : 1.0f;
      auto add = [&](std::size_t k) {
        if (!by_surface) weight[k] = 1;
        else if (share > 0) weight[k] += share;
        else weight[k] = std::max(weight[k], kReachedWithoutArea);
      };
      for (int c = 0; c < corner_count; ++c)
        if (corners[c] >= first && corners[c] < last) add(corners[c]);
      for (const Run& r : runs) {
        if (r.y >= 0 && r.y < height && r.begin >= 0 && r.end <= width) {
          const std::size_t row = std::size_t(r.y) * std::size_t(width);
          if (row < first || row >= last) continue;
          for (long x = r.begin; x < r.end; ++x) add(row + std::size_t(x));
        } else {
          for (long x = r.begin; x < r.end; ++x) {
            const std::size_t k = wrapped_texel_index(x, r.y, width, height);
            if (k >= first && k < last) add(k);
          }
        }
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
