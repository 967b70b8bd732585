// What the texture schedulers work on: the used tiles of a level as a list sorted by decreasing feature
// density (the paper's F_list), each with its size at every ladder quality and its quality at every
// Gamma of the tables; plus the Gamma whose D_i(Gamma) best fits the budget D_1 = T_0 * beta_0 (eq. 6).
// Built from the bundle's tables alone: constant-time look-ups, no image data.
#pragma once

#include <cstdint>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/rate_distortion.h"
#include "texmesh/tile_tables.h"

namespace texmesh {

struct TileItem {
  int texture = 0;       // index into the extension's textures
  std::uint32_t tile = 0;
  double eta = 0;        // eta_i(x, y)
  std::vector<std::uint32_t> sizes;   // bytes per ladder index
  std::vector<int> qualities;         // the ladder
  std::size_t low = 0, high = 0;      // ladder indices of the scale's bounds
  std::size_t defaultIndex = 0;       // ladder index of Q_i
  std::vector<std::uint8_t> atGamma;  // ladder index at each Gamma of the grid
  // With rate-distortion tables (else empty): distortion per ladder index, the fallback's, and the
  // choice at each lambda of the plan's grid (a ladder index or kKeepFallback).
  std::vector<double> distortions;
  double fallbackDistortion = 0;
  std::vector<std::uint8_t> atLambda;
};

struct TilePlan {
  std::vector<TileItem> items;  // F_list: decreasing eta (ties: texture, then tile index)
  double T0 = 0;                // seconds for the texture
  double beta0 = 0;             // bytes per second, the historic estimate
  double D1 = 0;                // T0 * beta0 (eq. 6)
  std::size_t gamma = 0;        // grid index of the chosen Gamma
  double gammaValue = 0;
  std::uint64_t plannedBytes = 0;  // D(Gamma) over all items
  std::uint64_t defaultBytes = 0;  // every tile at Q_i
  std::uint64_t lowestBytes = 0;   // every tile at its lower bound
  std::size_t gammaCount = 0;
  // The lambda grid every item's atLambda follows: the ascending union of the textures' slopes, each
  // texture at its own row of the greatest slope not above it. 0 when some texture lacks the tables.
  std::size_t lambdaCount = 0;
  std::vector<double> lambdas;      // the grid's slopes, ascending

  // Bytes of `item` at ladder index `q`.
  std::uint32_t size(std::size_t item, std::size_t q) const { return items[item].sizes[q]; }
  // The largest ladder index within the item's bounds whose size is at most `bytes` (the lower bound
  // when none fits).
  std::size_t fit(std::size_t item, double bytes) const;
  // Distortion of `item` at ladder index `q`, or at the fallback for kKeepFallback (rate-distortion plans).
  double distortion(std::size_t item, std::size_t q) const;
};

// `tables[t]` belongs to ext.textures[t]; `level` picks the TileScale. Gamma: the grid point whose total
// D is the largest not above D1 (the smallest D when none fits), the paper's "best fit".
TilePlan plan_tiles(const StreamingExtension& ext, const std::vector<TileTables>& tables, std::size_t level, double T0, double beta0);

}  // namespace texmesh
