// The reference for the texel runs (converter/src/texel_runs.h), for their test and their benchmark:
// the texels a UV triangle covers found by putting every texel centre in its box to the three edge
// tests, one by one, as the converter did before the runs.
#pragma once

#include <algorithm>
#include <cmath>

#include "texmesh/uv_coverage.h"

namespace texmesh {

// Calls visit(x, y), unwrapped, for the three corners' texels, then every centre inside.
template <typename Visit>
void for_each_texel_by_centre(int width, int height, const UvTriangle& t, Visit&& visit) {
  double px[3], py[3];
  for (int k = 0; k < 3; ++k) {
    px[k] = t.u[k] * width;
    py[k] = t.v[k] * height;
    visit(static_cast<long>(std::floor(px[k])), static_cast<long>(std::floor(py[k])));
  }
  const double area = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
  if (area == 0) return;
  const double orientation = area > 0 ? 1.0 : -1.0;
  const long y0 = static_cast<long>(std::floor(std::min({py[0], py[1], py[2]}))), y1 = static_cast<long>(std::ceil(std::max({py[0], py[1], py[2]})));
  const long x0 = static_cast<long>(std::floor(std::min({px[0], px[1], px[2]}))), x1 = static_cast<long>(std::ceil(std::max({px[0], px[1], px[2]})));
  if ((x1 - x0) * (y1 - y0) > 4l * width * height) return;
  for (long y = y0; y <= y1; ++y)
    for (long x = x0; x <= x1; ++x) {
      const double cx = double(x) + 0.5, cy = double(y) + 0.5;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        inside = inside && orientation * ((px[b] - px[a]) * (cy - py[a]) - (py[b] - py[a]) * (cx - px[a])) >= 0;
      }
      if (inside) visit(x, y);
    }
}

}  // namespace texmesh
