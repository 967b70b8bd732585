// Which texels a UV triangle covers, as runs along the rows: the rasterizer behind the texel weights
// and the reached texels (tile_grid.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "texmesh/uv_coverage.h"

namespace texmesh {

// A UV triangle in texel units, not wrapped into the texture: its corners, its orientation and the box
// of texels whose centres it may cover.
struct TexelTriangle {
  double px[3], py[3];
  double orientation = 0;  // the sign of its area; 0: it has none
  long x0 = 0, x1 = -1, y0 = 0, y1 = -1;
  bool covers_centres = false;  // false without area, or when the box spans more than four textures

  long corner_x(int k) const { return static_cast<long>(std::floor(px[k])); }
  long corner_y(int k) const { return static_cast<long>(std::floor(py[k])); }
  // Whether texel (x, y)'s centre is inside or on an edge: its three edge tests (signed areas) >= 0.
  bool covers_centre(long x, long y) const {
    const double cx = double(x) + 0.5, cy = double(y) + 0.5;
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      if (orientation * ((px[b] - px[a]) * (cy - py[a]) - (py[b] - py[a]) * (cx - px[a])) < 0) return false;
    }
    return true;
  }
};

inline TexelTriangle texel_triangle(int width, int height, const UvTriangle& t) {
  TexelTriangle tt;
  for (int k = 0; k < 3; ++k) tt.px[k] = t.u[k] * width, tt.py[k] = t.v[k] * height;
  const double* px = tt.px;
  const double* py = tt.py;
  const double area = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
  if (area == 0) return tt;
  tt.orientation = area > 0 ? 1.0 : -1.0;
  tt.y0 = static_cast<long>(std::floor(std::min({py[0], py[1], py[2]}))), tt.y1 = static_cast<long>(std::ceil(std::max({py[0], py[1], py[2]})));
  tt.x0 = static_cast<long>(std::floor(std::min({px[0], px[1], px[2]}))), tt.x1 = static_cast<long>(std::ceil(std::max({px[0], px[1], px[2]})));
  tt.covers_centres = (tt.x1 - tt.x0) * (tt.y1 - tt.y0) <= 4l * width * height;
  return tt;
}

// In texel units, not wrapped into the texture: `corner(x, y)` for each of the three corners' texels,
// then, unless the triangle covers no centres at all (TexelTriangle::covers_centres), `run(y, x_begin,
// x_end)` (x_end exclusive, never empty) for each row's texels whose centres it covers
// (TexelTriangle::covers_centre).
//
// Along a row each edge test is monotonic in x, in floating point as in exact arithmetic (every
// operation on x rounds monotonically), so a row's covered centres are one run. Its ends come from
// solving each edge for x and are then moved to where the test itself changes, so the runs hold exactly
// the texels a test of every centre in the box would give, at a few tests a row instead of one per texel.
template <typename Corner, typename Run>
void for_each_texel_run(int width, int height, const UvTriangle& t, Corner&& corner, Run&& run) {
  const TexelTriangle tt = texel_triangle(width, height, t);
  for (int k = 0; k < 3; ++k) corner(tt.corner_x(k), tt.corner_y(k));
  if (!tt.covers_centres) return;
  const double* px = tt.px;
  const double* py = tt.py;
  const double orientation = tt.orientation;
  const long x0 = tt.x0, x1 = tt.x1, y0 = tt.y0, y1 = tt.y1;
  // Per edge k (from corner a to corner b): its test at a texel centre, and a guess of where it
  // crosses a row, linear in the row.
  struct Edge {
    double ax, ay, dx, dy, guess0, guess_step;
    bool inside_below;  // inside towards smaller x
  } edges[3];
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    Edge& e = edges[k];
    e = {px[a], py[a], px[b] - px[a], py[b] - py[a], 0, 0, orientation * (py[b] - py[a]) > 0};
    if (e.dy != 0) {
      e.guess_step = e.dx / e.dy;
      e.guess0 = e.ax - 0.5 + e.guess_step * (0.5 - e.ay);
    }
  }
  for (long y = y0; y <= y1; ++y) {
    const double cy = double(y) + 0.5;
    long first = x0, last = x1;  // inclusive
    for (int k = 0; k < 3 && first <= last; ++k) {
      const Edge& e = edges[k];
      const double across = e.dx * (cy - e.ay);
      auto inside = [&](long x) { return orientation * (across - e.dy * (double(x) + 0.5 - e.ax)) >= 0; };
      if (e.dy == 0) {
        if (!inside(first)) first = last + 1;
        continue;
      }
      const double guess = std::clamp(e.guess0 + e.guess_step * double(y), double(first - 1), double(last + 1));
      long x = static_cast<long>(guess);  // towards zero: one either side of the crossing is as good a start
      if (e.inside_below) {  // the run's last texel
        x = std::min(x, last);
        while (x < last && inside(x + 1)) ++x;
        while (x >= first && !inside(x)) --x;
        last = x;
      } else {  // the run's first texel
        x = std::max(x, first);
        while (x > first && inside(x - 1)) --x;
        while (x <= last && !inside(x)) ++x;
        first = x;
      }
    }
    if (first <= last) run(y, first, last + 1);
  }
}

// A coordinate wrapped into [0, size), as a texture repeats. Wrapping is needed only outside the
// texture; the two 64-bit divisions cost more than the test.
inline long wrap_texel(long v, long size) { return v >= 0 && v < size ? v : ((v % size) + size) % size; }

// Texel (x, y)'s place in a row-major texture, wrapped into it.
inline std::size_t wrapped_texel_index(long x, long y, int width, int height) {
  return std::size_t(wrap_texel(y, height)) * std::size_t(width) + std::size_t(wrap_texel(x, width));
}

}  // namespace texmesh
