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

// Mip levels the distortion tables count (spec/README.md, RateDistortion `mipLevels`): full resolution and
// the two levels below it, where a framed view shows several texels to a pixel (docs/streaming.md,
// "Distortion across mip levels").
constexpr int kDistortionMipLevels = 3;

// The distortion tables' E: the mean over mip levels m = 0 .. levels-1 of 4^m times the level's error,
// which sums, per 2^m x 2^m block of the rectangle (clipped at its edges), the block's summed weight times
// the mean over channels of the squared difference of the block's means. Level 0 is
// weighted_squared_error. An error uncorrelated from texel to texel loses 4x its energy a level, so it
// counts alike at every level (E is then its level-0 figure); what averaging keeps (low frequencies, the
// fallback's blur, a bias) counts up to 4^m times more at level m.
double multiscale_squared_error(const std::uint8_t* decoded, const Pixels& source, const std::vector<float>& weights, int x0, int y0, int w, int h,
                                int pitch = 0, int levels = kDistortionMipLevels);

}  // namespace texmesh
