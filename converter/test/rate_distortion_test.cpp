// The rate-distortion half of the tiles: texel weights, and the lambda grid built over measured errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "rate_distortion_tables.h"
#include "texmesh/rate_distortion.h"
#include "tile_grid.h"

namespace texmesh {
namespace {

// Two triangles of equal UV area side by side; the right one is three times larger on the surface.
struct TwoTriangles {
  std::vector<float> uv = {0.0f, 0.0f, 0.5f, 0.0f, 0.0f, 1.0f, 0.5f, 0.0f, 1.0f, 0.0f, 0.5f, 1.0f};
  std::vector<float> xyz = {0, 0, 0, 1, 0, 0, 0, 2, 0, 10, 0, 0, 13, 0, 0, 10, 2, 0};
  std::vector<std::uint32_t> tris = {0, 1, 2, 3, 4, 5};
};

// Weights are positive exactly on the texels the UVs reach, and average 1 there.
void expect_weights_exactly_where_reached_averaging_one(const std::vector<float>& w, const std::vector<std::uint8_t>& reached) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(w[i] > 0, reached[i] != 0) << "texel " << i;
    if (reached[i]) sum += w[i], ++count;
  }
  EXPECT_NEAR(sum / double(count), 1.0, 1e-4);
}

TEST(TexelWeights, FollowTheSurfaceEachTexelCoversAndAverageOne) {
  const TwoTriangles m;
  const std::vector<float> w = texel_weights(64, 64, m.uv, m.xyz, m.tris, true);
  const std::vector<std::uint8_t> reached = texels_reached(64, 64, m.uv, m.tris);
  expect_weights_exactly_where_reached_averaging_one(w, reached);
  // Deep inside each triangle (texel centres, away from the shared edge).
  const float left = w[std::size_t(8 * 64 + 4)], right = w[std::size_t(8 * 64 + 40)];
  EXPECT_NEAR(right / left, 3.0, 0.05);
  const std::vector<float> flat = texel_weights(64, 64, m.uv, m.xyz, m.tris, false);
  EXPECT_FLOAT_EQ(flat[std::size_t(8 * 64 + 4)], flat[std::size_t(8 * 64 + 40)]);
}

TEST(TexelWeights, DoNotDependOnTheNumberOfThreads) {
  // Many small triangles, some wrapping past the texture's edges, so that bands split them every way.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uv(-0.3f, 1.3f), offset(-0.02f, 0.02f), xyz(-1, 1);
  std::vector<float> tc, pos;
  std::vector<std::uint32_t> tris;
  for (std::uint32_t t = 0; t < 3000; ++t) {
    const float u = uv(rng), v = uv(rng);
    for (int k = 0; k < 3; ++k) {
      tc.insert(tc.end(), {u + offset(rng), v + offset(rng) * (t % 7 == 0 ? 40 : 1)});
      pos.insert(pos.end(), {xyz(rng), xyz(rng), xyz(rng)});
      tris.push_back(3 * t + std::uint32_t(k));
    }
  }
  const std::vector<float> one = texel_weights(256, 256, tc, pos, tris, true, 1);
  ASSERT_GT(std::count_if(one.begin(), one.end(), [](float w) { return w > 0; }), 10000);
  for (int threads : {2, 3, 8}) EXPECT_EQ(texel_weights(256, 256, tc, pos, tris, true, threads), one) << threads << " threads";
}

TEST(TexelWeights, TexelsOfTrianglesWithoutAreaCountALittle) {
  // The two triangles on the top half of the texture; a third, collapsed on the surface (its corners in
  // a line), on the bottom half.
  TwoTriangles m;
  for (std::size_t i = 1; i < m.uv.size(); i += 2) m.uv[i] *= 0.5f;
  m.uv.insert(m.uv.end(), {0.0f, 0.6f, 1.0f, 0.6f, 0.5f, 1.0f});
  m.xyz.insert(m.xyz.end(), {0, 5, 0, 1, 5, 0, 2, 5, 0});
  m.tris.insert(m.tris.end(), {6, 7, 8});
  const std::vector<float> w = texel_weights(64, 64, m.uv, m.xyz, m.tris, true);
  const std::vector<std::uint8_t> reached = texels_reached(64, 64, m.uv, m.tris);
  double with_area = 0;  // mean over the texels of the triangles with area (the top half)
  std::size_t top = 0;
  for (std::size_t i = 0; i < 32 * 64; ++i)
    if (reached[i]) with_area += w[i], ++top;
  with_area /= double(top);
  const float without = w[std::size_t(50 * 64 + 32)];
  ASSERT_TRUE(reached[std::size_t(50 * 64 + 32)]);
  EXPECT_GT(without, 0.0f) << "reached, so it counts";
  EXPECT_NEAR(without / with_area, 1e-3, 1e-4) << "a thousandth of a mean texel with area";
  expect_weights_exactly_where_reached_averaging_one(w, reached);
}

// Tiles whose error halves every few qualities, with sizes that grow; one tile whose fallback is perfect.
struct Ladder {
  std::size_t qualities = 10, tiles = 24;
  std::vector<std::uint32_t> sizes;
  std::vector<double> distortions, fallback;
  std::vector<std::uint8_t> used;
  Ladder() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    sizes.assign(qualities * tiles, 0);
    distortions.assign(qualities * tiles, 0);
    fallback.assign(tiles, 0);
    used.assign(tiles, 1);
    used[5] = 0;
    for (std::size_t t = 0; t < tiles; ++t) {
      const double detail = u(rng), cost = u(rng);
      for (std::size_t k = 0; k < qualities; ++k) {
        sizes[k * tiles + t] = std::uint32_t(1000 * cost * (1 + double(k) * 0.4));
        distortions[k * tiles + t] = 1e6 * detail * std::pow(0.6, double(k));
      }
      fallback[t] = 2e6 * detail;
    }
    fallback[7] = 0;  // nothing improves on it
  }
};

TEST(RateDistortionTables, EveryRowIsTheEqualSlopeChoiceAndTotalsFallWithLambda) {
  const Ladder l;
  const RateDistortionTables r = rate_distortion_tables(l.sizes, l.distortions, l.fallback, l.used, l.qualities, 40);
  ASSERT_GE(r.lambdas.size(), 10u);
  ASSERT_EQ(r.qualities.size(), r.lambdas.size() * l.tiles);
  for (std::size_t g = 0; g < r.lambdas.size(); ++g) {
    if (g) {
      EXPECT_GT(r.lambdas[g], r.lambdas[g - 1]);
      EXPECT_LT(r.totalSizes[g], r.totalSizes[g - 1]) << "rows that repeat are merged";
    }
    std::uint64_t total = 0;
    for (std::size_t t = 0; t < l.tiles; ++t) {
      const std::size_t q = r.qualities[g * l.tiles + t];
      if (!l.used[t]) {
        EXPECT_EQ(q, 0u);
        continue;
      }
      // Brute force over the fallback and the ladder, on the stored (float) values.
      double best = r.fallbackDistortions[t];
      for (std::size_t k = 0; k < l.qualities; ++k) best = std::min(best, double(r.distortions[k * l.tiles + t]) + r.lambdas[g] * l.sizes[k * l.tiles + t]);
      const double chosen = q == kKeepFallback ? r.fallbackDistortions[t] : double(r.distortions[q * l.tiles + t]) + r.lambdas[g] * l.sizes[q * l.tiles + t];
      EXPECT_LE(chosen, best * (1 + 1e-12)) << "row " << g << " tile " << t;
      if (q != kKeepFallback) total += l.sizes[q * l.tiles + t];
    }
    EXPECT_EQ(total, r.totalSizes[g]);
    EXPECT_EQ(r.qualities[g * l.tiles + 7], kKeepFallback) << "a perfect fallback is never replaced";
  }
  // The rows span the whole: every used tile at its best down to a few hundredths of it.
  std::uint64_t best_total = 0;
  for (std::size_t t = 0; t < l.tiles; ++t)
    if (l.used[t] && t != 7) best_total += l.sizes[(l.qualities - 1) * l.tiles + t];
  EXPECT_EQ(r.totalSizes.front(), best_total);
  EXPECT_LT(double(r.totalSizes.back()), 0.05 * double(best_total));
}

TEST(RateDistortionTables, AtEqualBytesTheEqualSlopeRowBeatsOneUniformQuality) {
  const Ladder l;
  const RateDistortionTables r = rate_distortion_tables(l.sizes, l.distortions, l.fallback, l.used, l.qualities, 96);
  for (std::size_t k = 0; k < l.qualities; ++k) {
    std::uint64_t bytes = 0;
    double uniform = 0;
    for (std::size_t t = 0; t < l.tiles; ++t)
      if (l.used[t]) bytes += l.sizes[k * l.tiles + t], uniform += r.distortions[k * l.tiles + t];
    double best = INFINITY;
    for (std::size_t g = 0; g < r.lambdas.size(); ++g) {
      if (r.totalSizes[g] > bytes) continue;
      double d = 0;
      for (std::size_t t = 0; t < l.tiles; ++t) {
        if (!l.used[t]) continue;
        const std::size_t q = r.qualities[g * l.tiles + t];
        d += q == kKeepFallback ? r.fallbackDistortions[t] : r.distortions[q * l.tiles + t];
      }
      best = std::min(best, d);
    }
    EXPECT_LT(best, uniform) << "quality index " << k;
  }
}

TEST(RateDistortionTables, NoSlopesWithoutATrade) {
  // One quality only: nothing to choose between but the tile and its fallback.
  const RateDistortionTables r = rate_distortion_tables({100, 200}, {5.0, 0.0}, {50.0, 0.0}, {1, 0}, 1, 64);
  ASSERT_GE(r.lambdas.size(), 1u);
  EXPECT_EQ(r.qualities.size(), r.lambdas.size() * 2);
  EXPECT_EQ(r.qualities[0], 0u);
  EXPECT_EQ(r.totalSizes[0], 100u);
}

}  // namespace
}  // namespace texmesh
