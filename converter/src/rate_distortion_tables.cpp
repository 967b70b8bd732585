#include "rate_distortion_tables.h"

#include <algorithm>
#include <cmath>

#include "texmesh/rate_distortion.h"

namespace texmesh {
namespace {
constexpr double kSmallestShare = 500;

// A slope at which one tile's equal-slope choice moves to fewer bytes, and by how many.
struct Step {
  double lambda;
  std::uint64_t drop;
};

// Every step of every used tile: the grid's total is a staircase in lambda, so the slope at which it
// first fits a target is one of these (each tile walks its lower hull from the choice at `lo`).
std::vector<Step> steps_of(const TileRateDistortion& table, const std::vector<std::uint8_t>& used, double lo) {
  const std::size_t tiles = table.tiles;
  auto bytes = [&](std::size_t t, std::size_t k) { return k == kKeepFallback ? 0.0 : double(table.sizes[k * tiles + t]); };
  auto distortion = [&](std::size_t t, std::size_t k) { return equal_slope_cost(table, t, k, 0.0); };
  std::vector<Step> steps;
  for (std::size_t t = 0; t < tiles; ++t) {
    if (!used[t]) continue;
    for (std::size_t at = equal_slope_index(table, t, lo); bytes(t, at) > 0;) {
      // Of the choices with fewer bytes, the one that overtakes `at` at the smallest slope (ties: fewer bytes).
      std::size_t next = at;
      double slope = INFINITY;
      for (std::size_t k = 0; k <= table.qualities; ++k) {
        const std::size_t choice = k == table.qualities ? kKeepFallback : k;
        if (!(bytes(t, choice) < bytes(t, at))) continue;
        const double s = (distortion(t, choice) - distortion(t, at)) / (bytes(t, at) - bytes(t, choice));
        if (s < slope || (s == slope && bytes(t, choice) < bytes(t, next))) slope = s, next = choice;
      }
      if (next == at) break;
      steps.push_back({slope, std::uint64_t(bytes(t, at) - bytes(t, next))});
      at = next;
    }
  }
  std::sort(steps.begin(), steps.end(), [](const Step& a, const Step& b) { return a.lambda < b.lambda; });
  return steps;
}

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
    const std::vector<Step> steps = steps_of(table, used, lo);
    std::size_t step = 0;
    double stepped = most;  // the staircase's total past steps [0, step)
    for (std::uint32_t g = 0; g < count; ++g) {
      // The smallest slope whose total fits this row's target: the step that brings the total under it.
      const double target = most * std::pow(least / most, double(g) / double(count - 1));
      while (stepped > target && step < steps.size()) stepped -= double(steps[step++].drop);
      double lambda = step == 0 ? lo : std::clamp(steps[step - 1].lambda, lo, hi);
      // A slope computed at a breakpoint may round to its near side: nudge it up until the rule agrees.
      for (double nudge = 1e-15; step > 0 && double(total_at(lambda)) > target && nudge < 1e-6; nudge *= 4) lambda = steps[step - 1].lambda * (1 + nudge);
      if (g == 0) lambda = lo;
      if (g + 1 == count) lambda = hi;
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
