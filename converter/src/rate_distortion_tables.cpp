#include "rate_distortion_tables.h"

#include <algorithm>
#include <cmath>

#include "texmesh/rate_distortion.h"

namespace texmesh {
namespace {
constexpr double kSmallestShare = 500;
}  // namespace

RateDistortionTables rate_distortion_tables(const std::vector<std::uint32_t>& sizes, const std::vector<double>& distortions,
                                            const std::vector<double>& fallback, const std::vector<std::uint8_t>& used, std::size_t qualities,
                                            std::uint32_t count) {
  const std::size_t tiles = used.size();
  RateDistortionTables r;
  r.distortions.assign(qualities * tiles, 0.0f);
  r.fallbackDistortions.assign(tiles, 0.0f);
  for (std::size_t t = 0; t < tiles; ++t) {
    if (!used[t]) continue;
    r.fallbackDistortions[t] = float(fallback[t]);
    for (std::size_t k = 0; k < qualities; ++k) r.distortions[k * tiles + t] = float(distortions[k * tiles + t]);
  }
  const TileRateDistortion table{r.distortions.data(), sizes.data(), r.fallbackDistortions.data(), qualities, tiles};
  // The range of slopes at which some tile changes its choice: every pairwise trade of bytes for error.
  double lo = INFINITY, hi = 0;
  for (std::size_t t = 0; t < tiles; ++t)
    for (std::size_t a = 0; used[t] && a < qualities; ++a)
      for (std::size_t b = 0; b < qualities; ++b) {
        const double ds = double(sizes[b * tiles + t]) - sizes[a * tiles + t];
        const double dd = double(r.distortions[a * tiles + t]) - r.distortions[b * tiles + t];
        if (ds > 0 && dd > 0) lo = std::min(lo, dd / ds), hi = std::max(hi, dd / ds);
        const double from_fallback = (double(r.fallbackDistortions[t]) - r.distortions[b * tiles + t]) / std::max(1.0, double(sizes[b * tiles + t]));
        if (a == 0 && from_fallback > 0) lo = std::min(lo, from_fallback), hi = std::max(hi, from_fallback);
      }
  auto total_at = [&](double lambda) {
    std::uint64_t total = 0;
    for (std::size_t t = 0; t < tiles; ++t)
      if (used[t]) {
        const std::size_t k = equal_slope_index(table, t, lambda);
        if (k != kKeepFallback) total += sizes[k * tiles + t];
      }
    return total;
  };
  if (!(hi > 0) || count < 2) {
    r.lambdas = {1.0};
  } else {
    lo /= 2, hi *= 2;  // beyond the extremes every tile sits at its end point
    // Rows below a 500th of the whole add nothing a client would choose between.
    const double most = double(total_at(lo)), least = std::max(most / kSmallestShare, std::min(most, double(total_at(hi))));
    for (std::uint32_t g = 0; g < count; ++g) {
      // The smallest slope whose total fits this row's target: bisection in log lambda.
      const double target = most * std::pow(least / most, double(g) / double(count - 1));
      double a = std::log(lo), b = std::log(hi);
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (a + b);
        if (double(total_at(std::exp(mid))) <= target) b = mid;
        else a = mid;
      }
      const double lambda = g == 0 ? lo : g + 1 == count ? hi : std::exp(b);
      // A row that repeats the previous one's choice adds nothing.
      if (r.lambdas.empty() || (lambda > r.lambdas.back() && total_at(lambda) < total_at(r.lambdas.back()))) r.lambdas.push_back(lambda);
    }
  }
  for (double lambda : r.lambdas) {
    std::uint64_t total = 0;
    for (std::size_t t = 0; t < tiles; ++t) {
      const std::size_t k = used[t] ? equal_slope_index(table, t, lambda) : 0;
      r.qualities.push_back(std::uint8_t(k));
      if (used[t] && k != kKeepFallback) total += sizes[k * tiles + t];
    }
    r.totalSizes.push_back(total);
  }
  return r;
}

}  // namespace texmesh
