// Which texels a UV triangle covers, as runs along the rows: the rasterizer behind the texel weights
// and the reached texels (tile_grid.h).
#pragma once

#include <algorithm>
#include <cmath>

#include "texmesh/uv_coverage.h"

namespace texmesh {

// In texel units, not wrapped into the texture: `corner(x, y)` for each of the three corners' texels,
// then `run(y, x_begin, x_end)` (x_end exclusive, never empty) for each row's texels whose centres lie
// inside the triangle or on its edges. A triangle without area, or whose box spans more than four times
// the texture (many repetitions), gives its corners only.
//
// A centre is inside when its three edge tests (signed areas) are >= 0. Along a row each test is
// monotonic in x, in floating point as in exact arithmetic (every operation on x rounds monotonically),
// so a row's inside texels are one run. Its ends come from solving each edge for x and are then moved
// to where the test itself changes, so the runs hold exactly the texels a test of every centre in the
// box would give, at a few tests a row instead of one per texel.
template <typename Corner, typename Run>
void for_each_texel_run(int width, int height, const UvTriangle& t, Corner&& corner, Run&& run) {
  double px[3], py[3];
  for (int k = 0; k < 3; ++k) {
    px[k] = t.u[k] * width;
    py[k] = t.v[k] * height;
    corner(static_cast<long>(std::floor(px[k])), static_cast<long>(std::floor(py[k])));
  }
  const double area = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
  if (area == 0) return;
  const double orientation = area > 0 ? 1.0 : -1.0;
  const long y0 = static_cast<long>(std::floor(std::min({py[0], py[1], py[2]}))), y1 = static_cast<long>(std::ceil(std::max({py[0], py[1], py[2]})));
  const long x0 = static_cast<long>(std::floor(std::min({px[0], px[1], px[2]}))), x1 = static_cast<long>(std::ceil(std::max({px[0], px[1], px[2]})));
  if ((x1 - x0) * (y1 - y0) > 4l * width * height) return;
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

}  // namespace texmesh
