// What a decoded tile costs the picture: its squared error against the source, texel by texel, weighted
// by how much of the model each texel covers. Run for every used tile at every ladder quality, so it is
// one of the converter's inner loops.
#pragma once

#include <vector>

#include "texmesh/image_io.h"

namespace texmesh {

// Sum over the rectangle of weight * mean-over-channels squared difference. `decoded` points at the
// rectangle's top-left texel, `pitch` texels a row (0: w, tightly packed); `source` and `weights` cover
// the whole image.
double weighted_squared_error(const std::uint8_t* decoded, const Pixels& source, const std::vector<float>& weights, int x0, int y0, int w, int h,
                              int pitch = 0);

}  // namespace texmesh
