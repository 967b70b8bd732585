// The reference for the texel runs (converter/src/texel_runs.h), for their test and their benchmark:
// the texels a UV triangle covers found by putting every texel centre in its box to the three edge
// tests, one by one, as the converter did before the runs.
#pragma once

#include "texel_runs.h"

namespace texmesh {

// Calls visit(x, y), unwrapped, for the three corners' texels, then every centre covered.
template <typename Visit>
void for_each_texel_by_centre(int width, int height, const UvTriangle& t, Visit&& visit) {
  const TexelTriangle tt = texel_triangle(width, height, t);
  for (int k = 0; k < 3; ++k) visit(tt.corner_x(k), tt.corner_y(k));
  if (!tt.covers_centres) return;
  for (long y = tt.y0; y <= tt.y1; ++y)
    for (long x = tt.x0; x <= tt.x1; ++x)
      if (tt.covers_centre(x, y)) visit(x, y);
}

}  // namespace texmesh
