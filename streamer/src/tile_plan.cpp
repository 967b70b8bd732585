#include "texmesh/tile_plan.h"

#include <algorithm>
#include <cmath>

#include "texmesh/rate_distortion.h"
#include "texmesh/user_error.h"

namespace texmesh {

std::size_t TilePlan::fit(std::size_t item, double bytes) const {
  const TileItem& it = items[item];
  std::size_t best = it.low;
  for (std::size_t q = it.low; q <= it.high; ++q)
    if (it.sizes[q] <= bytes) best = q;
  return best;
}

double TilePlan::distortion(std::size_t item, std::size_t q) const {
  const TileItem& it = items[item];
  return q == kKeepFallback ? it.fallbackDistortion : it.distortions[q];
}

namespace {

// The union of the textures' lambda grids, and for each item its texture's row at each union slope.
void merge_lambda_grids(TilePlan& plan, const StreamingExtension& ext, const std::vector<TileTables>& tables) {
  std::vector<double> grid;
  for (std::size_t t = 0; t < ext.textures.size(); ++t) {
    if (!tables[t].rd) return;
    grid.insert(grid.end(), tables[t].rd->lambdas.begin(), tables[t].rd->lambdas.end());
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  for (TileItem& it : plan.items) {
    const RateDistortionTables& rd = *tables[std::size_t(it.texture)].rd;
    const std::size_t tiles = ext.textures[std::size_t(it.texture)].tileCount();
    std::size_t row = 0;
    for (double lambda : grid) {
      while (row + 1 < rd.lambdas.size() && rd.lambdas[row + 1] <= lambda) ++row;
      it.atLambda.push_back(rd.qualities[row * tiles + it.tile]);
    }
  }
  plan.lambdaCount = grid.size();
  plan.lambdas = std::move(grid);
}

}  // namespace

TilePlan plan_tiles(const StreamingExtension& ext, const std::vector<TileTables>& tables, std::size_t level, double T0, double beta0) {
  if (!(T0 > 0)) throw UserError("the texture's time budget must be positive (is the time limit shorter than the mesh took?)");
  if (!(beta0 > 0)) throw UserError("the bandwidth estimate must be positive");
  TilePlan plan;
  plan.T0 = T0;
  plan.beta0 = beta0;
  plan.D1 = T0 * beta0;
  std::size_t grid = 0;
  for (std::size_t t = 0; t < ext.textures.size(); ++t) {
    const TiledTexture& tex = ext.textures[t];
    const TileTables& tab = tables[t];
    if (level >= tex.scales.size()) throw UserError("texture " + std::to_string(t) + " has no tables for level " + std::to_string(level));
    const TileScale& s = tex.scales[level];
    const ScaleTables& st = tab.scales[level];
    if (grid && s.gamma.count != grid) throw UserError("the textures' Gamma grids differ");
    grid = s.gamma.count;
    const std::size_t tiles = tex.tileCount();
    auto index_of = [&](int q) { return std::size_t(std::find(tex.qualities.begin(), tex.qualities.end(), q) - tex.qualities.begin()); };
    std::uint32_t fmin = ~0u, fmax = 0;
    for (std::size_t k = 0; k < tiles; ++k)
      if (tab.used[k]) fmin = std::min(fmin, st.featureCounts[k]), fmax = std::max(fmax, st.featureCounts[k]);
    for (std::size_t k = 0; k < tiles; ++k) {
      if (!tab.used[k]) continue;
      TileItem item;
      item.texture = int(t);
      item.tile = std::uint32_t(k);
      item.eta = fmax > fmin ? double(st.featureCounts[k] - fmin) / double(fmax - fmin) : 0.0;  // eq. 4
      item.qualities = tex.qualities;
      for (std::size_t q = 0; q < tex.qualities.size(); ++q) item.sizes.push_back(tab.sizes[q * tiles + k]);
      item.low = index_of(s.qualityRange[0]);
      item.high = index_of(s.qualityRange[1]);
      item.defaultIndex = index_of(s.defaultQuality);
      for (std::size_t g = 0; g < s.gamma.count; ++g) item.atGamma.push_back(st.qualities[g * tiles + k]);
      if (tab.rd) {
        for (std::size_t q = 0; q < tex.qualities.size(); ++q) item.distortions.push_back(tab.rd->distortions[q * tiles + k]);
        item.fallbackDistortion = tab.rd->fallbackDistortions[k];
      }
      plan.defaultBytes += item.sizes[item.defaultIndex];
      plan.lowestBytes += item.sizes[item.low];
      plan.items.push_back(std::move(item));
    }
  }
  if (plan.items.empty()) throw UserError("the bundle has no used texture tiles to stream");
  std::stable_sort(plan.items.begin(), plan.items.end(), [](const TileItem& a, const TileItem& b) { return a.eta > b.eta; });
  plan.gammaCount = grid;
  // D(Gamma) over every texture at each grid point: the first row that fits (totals usually fall with
  // Gamma, but need not: a JPEG at a lower quality can be larger).
  std::size_t best = grid - 1;
  for (std::size_t g = 0; g < grid; ++g) {
    std::uint64_t total = 0;
    for (const TileItem& it : plan.items) total += it.sizes[it.atGamma[g]];
    if (double(total) <= plan.D1) {
      best = g;
      break;
    }
  }
  plan.gamma = best;
  plan.gammaValue = ext.textures[0].scales[level].gamma.first + ext.textures[0].scales[level].gamma.step * double(best);
  for (const TileItem& it : plan.items) plan.plannedBytes += it.sizes[it.atGamma[best]];
  merge_lambda_grids(plan, ext, tables);
  return plan;
}

}  // namespace texmesh
