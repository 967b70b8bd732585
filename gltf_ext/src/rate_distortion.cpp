#include "texmesh/rate_distortion.h"

namespace texmesh {

double equal_slope_cost(const TileRateDistortion& t, std::size_t tile, std::size_t k, double lambda) {
  if (k == kKeepFallback) return double(t.fallbackDistortions[tile]);
  return double(t.distortions[k * t.tiles + tile]) + lambda * double(t.sizes[k * t.tiles + tile]);
}

std::size_t equal_slope_index(const TileRateDistortion& t, std::size_t tile, double lambda) {
  std::size_t best = kKeepFallback;
  double best_cost = equal_slope_cost(t, tile, kKeepFallback, lambda);
  for (std::size_t k = 0; k < t.qualities; ++k) {
    const double c = equal_slope_cost(t, tile, k, lambda);
    if (c < best_cost) best = k, best_cost = c;
  }
  return best;
}

}  // namespace texmesh
