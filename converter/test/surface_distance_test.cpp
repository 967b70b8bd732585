#include "surface_distance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "level_error_queue.h"

namespace texmesh {
namespace {

// A wavy grid of n x n quads, with degenerate triangles mixed in (a repeated corner, three collinear
// corners), as scans and other simplifiers' outputs have them.
struct Surface {
  std::vector<float> positions;
  std::vector<std::uint32_t> triangles;
};

Surface wavy_grid_with_degenerates(int n) {
  Surface s;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) s.positions.insert(s.positions.end(), {float(x), float(y), float(0.3 * std::sin(x * 0.7) * std::cos(y * 0.5))});
  auto at = [&](int x, int y) { return std::uint32_t(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      s.triangles.insert(s.triangles.end(), {at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y), at(x + 1, y + 1), at(x, y + 1)});
      if ((x + y) % 3 == 0) s.triangles.insert(s.triangles.end(), {at(x, y), at(x, y), at(x + 1, y)});
      if (x + 2 <= n && (x + y) % 4 == 1) s.triangles.insert(s.triangles.end(), {at(x, y), at(x + 1, y), at(x + 2, y)});
    }
  return s;
}

double brute_force_distance(const Surface& s, const double p[3]) {
  double best = INFINITY;
  for (std::size_t t = 0; t + 2 < s.triangles.size(); t += 3) {
    const TriangleBvh one(s.positions, {s.triangles[t], s.triangles[t + 1], s.triangles[t + 2]});
    const double d = one.distance(p);
    if (d < best) best = d;  // a degenerate triangle's NaN counts for nothing
  }
  return best;
}

// Queries chained through the nearest-triangle hint (as the error meter runs them) give the exact
// nearest distance, degenerate triangles or not, and never NaN.
TEST(TriangleBvh, HintedQueriesMatchBruteForceAmongDegenerateTriangles) {
  const Surface s = wavy_grid_with_degenerates(12);
  const TriangleBvh bvh(s.positions, s.triangles);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1.0, 13.0), height(-1.0, 1.0);
  std::uint32_t nearest = TriangleBvh::kNoTriangle;
  for (int i = 0; i < 400; ++i) {
    // Points along a walk, so each hint is near its query, as in Morton order; on the surface's
    // degenerate rows every few steps.
    const double p[3] = {i % 5 == 0 ? double(i % 13) : coord(rng), i % 7 == 0 ? double(i % 11) : coord(rng), i % 5 == 0 ? 0.0 : height(rng)};
    const double hinted = bvh.distance(p, nearest);
    ASSERT_FALSE(std::isnan(hinted)) << "query " << i;
    EXPECT_NEAR(hinted, brute_force_distance(s, p), 1e-12) << "query " << i;
    EXPECT_NEAR(bvh.distance(p), hinted, 1e-12) << "query " << i << " without a hint";
  }
}

TEST(SurfaceErrorMeter, ZeroAgainstItselfAndTheShiftAgainstACopyMovedOffTheSurface) {
  const Surface s = wavy_grid_with_degenerates(16);
  const SurfaceErrorMeter meter(s.positions, s.triangles, 4000, 2);
  const SurfaceError same = meter.measure(s.positions, s.triangles);
  EXPECT_LT(same.max, 1e-9) << "samples lie on the surface, up to float rounding";
  EXPECT_LT(same.rms, 1e-9);
  Surface raised = s;
  for (std::size_t i = 2; i < raised.positions.size(); i += 3) raised.positions[i] += 0.01f;
  const SurfaceError e = meter.measure(raised.positions, raised.triangles);
  EXPECT_FALSE(std::isnan(e.rms));
  EXPECT_LE(e.max, 0.0101);
  EXPECT_GT(e.rms, 0.005) << "most of the surface is nearly flat, so most samples are about 0.01 off";
}

// Coarser "levels" of the grid: every k-th triangle dropped, so each is a different surface.
std::vector<std::uint32_t> thinned(const Surface& s, std::size_t every) {
  std::vector<std::uint32_t> out;
  for (std::size_t t = 0; t + 2 < s.triangles.size(); t += 3)
    if ((t / 3) % every) out.insert(out.end(), s.triangles.begin() + std::ptrdiff_t(t), s.triangles.begin() + std::ptrdiff_t(t + 3));
  return out;
}

// The figures a level gets do not depend on when it reached the queue: measured beside decimation with
// one thread, or left for finish with every core, each is what the meter measures on its own, to the bit.
TEST(LevelErrorQueue, EveryLevelGetsWhatTheMeterMeasuresWhenItArrived) {
  const Surface s = wavy_grid_with_degenerates(40);
  const SurfaceErrorMeter meter(s.positions, s.triangles, 3000, 2);
  const std::vector<std::vector<std::uint32_t>> levels = {thinned(s, 2), thinned(s, 3), thinned(s, 5)};
  SilentProgress progress;
  LevelErrorQueue queue(s.positions, s.triangles, 3000, 2);
  queue.add(1, levels[0]);
  queue.add(2, levels[1]);
  queue.add(3, levels[2]);  // some measured by the queue's thread, the rest by finish
  const std::vector<SurfaceError> errors = queue.finish(4, progress);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].max, 0.0);
  EXPECT_EQ(errors[0].rms, 0.0);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const SurfaceError alone = meter.measure(s.positions, levels[k]);
    EXPECT_GT(alone.rms, 0.0);
    EXPECT_EQ(errors[k + 1].max, alone.max) << "level " << k + 1;
    EXPECT_EQ(errors[k + 1].rms, alone.rms) << "level " << k + 1;
    EXPECT_EQ(meter.measure(s.positions, levels[k], 1).rms, alone.rms) << "one thread sums as many do";
  }
}

// A run that stops during decimation (an error, a Ctrl-C) leaves the queue with levels waiting: it must
// end without measuring them all or waiting forever.
TEST(LevelErrorQueue, EndsWithLevelsStillWaiting) {
  const Surface s = wavy_grid_with_degenerates(40);
  for (int i = 0; i < 3; ++i) {
    LevelErrorQueue queue(s.positions, s.triangles, 3000, 2);
    for (std::size_t k = 1; k <= 4; ++k) queue.add(k, thinned(s, k + 1));
  }
  LevelErrorQueue never_given_a_level(s.positions, s.triangles, 3000, 2);
}

}  // namespace
}  // namespace texmesh
