#include "feature_stats.h"

#include <algorithm>
#include <cmath>

namespace texmesh {

FeatureStats feature_statistics(const TileGrid& grid, std::span<const float> tc, std::span<const std::uint32_t> vertices,
                                const std::vector<std::uint8_t>& used) {
  FeatureStats s;
  s.counts.assign(std::size_t(grid.count()), 0);
  for (std::uint32_t v : vertices) {
    ++s.counts[std::size_t(grid.tile_of(tc[2 * std::size_t(v)], tc[2 * std::size_t(v) + 1]))];
    ++s.points;
  }
  bool first = true;
  for (std::size_t t = 0; t < s.counts.size(); ++t) {
    if (!used[t]) continue;
    s.fMin = first ? s.counts[t] : std::min(s.fMin, s.counts[t]);
    s.fMax = first ? s.counts[t] : std::max(s.fMax, s.counts[t]);
    first = false;
  }
  s.eta.assign(s.counts.size(), 0.0);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t t = 0; t < s.counts.size(); ++t) {
    if (!used[t]) continue;
    // Eq. 4; when every used tile has the same count there is no density difference to follow.
    s.eta[t] = s.fMax > s.fMin ? double(s.counts[t] - s.fMin) / double(s.fMax - s.fMin) : 0.0;
    sum += s.eta[t];
    ++n;
  }
  s.meanEta = n ? sum / double(n) : 0.0;
  return s;
}

std::size_t nearest_ladder_index(double quality, const std::vector<int>& ladder) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < ladder.size(); ++i)
    if (std::fabs(ladder[i] - quality) < std::fabs(ladder[best] - quality)) best = i;
  return best;
}

std::size_t quality_index(double eta, double gamma, const QualityRule& rule, const std::vector<int>& ladder) {
  const double q = std::clamp(rule.defaultQuality + (eta - gamma) * rule.deltaQ, double(rule.low), double(rule.high));  // eq. 5
  std::size_t best = nearest_ladder_index(q, ladder);
  // Stay inside the bounds even when the ladder's nearest entry lies just outside them.
  while (best + 1 < ladder.size() && ladder[best] < rule.low) ++best;
  while (best > 0 && ladder[best] > rule.high) --best;
  return best;
}

GammaLookup gamma_table(const FeatureStats& stats, const QualityRule& rule, const std::vector<int>& ladder,
                       const std::vector<std::uint32_t>& sizes, const std::vector<std::uint8_t>& used, double first, double step,
                       std::uint32_t count) {
  const std::size_t tiles = stats.counts.size();
  GammaLookup g;
  g.totalSizes.resize(count);
  g.qualities.resize(std::size_t(count) * tiles);
  const std::size_t lowest = quality_index(0, 1e9, rule, ladder);
  for (std::uint32_t k = 0; k < count; ++k) {
    const double gamma = first + step * k;
    std::uint64_t total = 0;
    for (std::size_t t = 0; t < tiles; ++t) {
      const std::size_t qi = used[t] ? quality_index(stats.eta[t], gamma, rule, ladder) : lowest;
      g.qualities[std::size_t(k) * tiles + t] = static_cast<std::uint8_t>(qi);
      if (used[t]) total += sizes[qi * tiles + t];
    }
    g.totalSizes[k] = total;
  }
  return g;
}

}  // namespace texmesh
