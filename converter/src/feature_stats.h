// Per-scale feature statistics of a tiled texture and the quality rule (paper, section V-A, eq. 4 and
// 5): f_i(x, y) = feature points of scale i (the vertices of level i) whose texture coordinates fall in
// tile (x, y), seam copies counted once per UV; eta_i = (f - f_min) / (f_max - f_min) over the used
// tiles; q_i(x, y) = Q_i + (eta_i(x, y) - Gamma) * dQ, clamped to the scale's bounds and snapped to the
// ladder. Plain functions, no I/O.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tile_grid.h"

namespace texmesh {

struct FeatureStats {
  std::vector<std::uint32_t> counts;  // f_i per tile
  std::vector<double> eta;            // eta_i per tile (0 for unused tiles)
  double meanEta = 0;                 // over used tiles: the paper's default Gamma
  std::uint32_t fMin = 0, fMax = 0;   // over used tiles
  std::uint32_t points = 0;           // feature points counted
};

// `vertices`: the level's vertices that belong to this texture; `texcoords`: uv per vertex.
FeatureStats feature_statistics(const TileGrid& grid, std::span<const float> texcoords, std::span<const std::uint32_t> vertices,
                                const std::vector<std::uint8_t>& used);

struct QualityRule {
  int defaultQuality = 80;  // Q_i
  int low = 40, high = 100;  // bounds, both ladder entries
  double deltaQ = 60;
};

// The ladder index for a tile of feature density `eta` at threshold `gamma` (nearest ladder entry to
// eq. 5's value within the bounds; ties go to the lower quality).
std::size_t quality_index(double eta, double gamma, const QualityRule& rule, const std::vector<int>& ladder);

// The ladder entry nearest to `quality` (ties to the lower).
std::size_t nearest_ladder_index(double quality, const std::vector<int>& ladder);

struct GammaLookup {
  std::vector<std::uint64_t> totalSizes;  // D_i(Gamma) over used tiles, per Gamma
  std::vector<std::uint8_t> qualities;    // [gamma][tile], ladder index; unused tiles get the lowest bound
};

GammaLookup gamma_table(const FeatureStats& stats, const QualityRule& rule, const std::vector<int>& ladder,
                       const std::vector<std::uint32_t>& sizes, const std::vector<std::uint8_t>& used, double first, double step,
                       std::uint32_t count);

}  // namespace texmesh
