// What a decoded tile costs the picture: its squared error against the source, texel by texel, weighted
// by how much of the model each texel covers. Run for every used tile at every ladder quality, so it is
// one of the converter's inner loops.
#pragma once

#include <cstdint>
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

// multiscale_squared_error of many decodings of one rectangle (every ladder quality of a tile, every
// prefix of its progressive scans). Each level's block weights are laid out once per rectangle, at full
// resolution with zeros between block origins, so a measurement is a few passes of contiguous arithmetic
// that the compiler vectorises: the rectangle's differences, then each level's block sums from the level
// before (two rows added, then each element and the one half a block to its right), squared and weighted.
// One per thread, reused from rectangle to rectangle (it keeps its buffers); the source and weights must
// outlive it.
class RectangleError {
 public:
  RectangleError(const Pixels& source, const std::vector<float>& weights, int levels = kDistortionMipLevels);
  // The rectangle the next measurements are of (inside the source).
  void select(int x0, int y0, int w, int h);
  // E of `decoded`: the selected rectangle's texels, `pitch` texels a row (0: its width).
  double operator()(const std::uint8_t* decoded, int pitch = 0);

 private:
  const Pixels& source_;
  const std::vector<float>& texel_weights_;
  int levels_;            // of the definition
  int x0_ = 0, y0_ = 0, w_ = 0, h_ = 0;
  int measured_ = 0;      // levels measured block by block; those past it repeat the last one's single block
  int band_ = 1;          // rows measured together: one block of the last measured level
  std::size_t row_ = 0;   // elements of a padded row (whole blocks of the last measured level, times channels)
  std::vector<std::vector<float>> level_weights_;  // per level m, its rows y % 2^m == 0: at each block's origin, weight / count^2
  std::vector<double> level_factors_;        // per level: 4^m over channels and levels
  std::vector<double> level_sums_;
  std::vector<float> block_weight_, count_, next_weight_, next_count_;
  std::vector<std::int32_t> sums_;           // a band's rows at every level
};

}  // namespace texmesh
