// The equal-slope rule behind the rateDistortion tables (spec/README.md): at slope lambda, each tile takes
// the choice that minimises its distortion + lambda * its bytes, among the ladder's qualities and keeping
// the fallback image the client already has (no bytes). Minimising that sum tile by tile minimises the
// texture's total distortion for the bytes the choice costs, and only points on a tile's lower convex
// hull of (bytes, distortion) are ever chosen. Writers and validators share this one rule.
#pragma once

#include <cstddef>
#include <cstdint>

namespace texmesh {

// The choice "fetch nothing, keep the fallback" in lambda.qualities.
inline constexpr std::uint8_t kKeepFallback = 255;

struct TileRateDistortion {
  const float* distortions = nullptr;      // [quality][tiles]
  const std::uint32_t* sizes = nullptr;    // [quality][tiles]
  const float* fallbackDistortions = nullptr;  // [tiles]
  std::size_t qualities = 0, tiles = 0;
};

// The choice of least distortion + lambda * bytes for `tile`: a ladder index, or kKeepFallback (ties: the
// fallback, then the lower index).
std::size_t equal_slope_index(const TileRateDistortion& t, std::size_t tile, double lambda);

// distortion + lambda * bytes of choice `k` (a ladder index or kKeepFallback).
double equal_slope_cost(const TileRateDistortion& t, std::size_t tile, std::size_t k, double lambda);

}  // namespace texmesh
