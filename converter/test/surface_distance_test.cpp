#include "surface_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

#include <meshoptimizer.h>

#include "level_queue.h"
#include "mesh_fixtures.h"
#include "worker_limit.h"

namespace texmesh {
namespace {

using test::Surface;
using test::wavy_grid_with_degenerates;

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

// A level handed over as two primitives.
std::vector<std::vector<std::uint32_t>> two_primitives(const std::vector<std::uint32_t>& triangles) {
  const std::size_t half = triangles.size() / 6 * 3;
  return {std::vector<std::uint32_t>(triangles.begin(), triangles.begin() + std::ptrdiff_t(half)),
          std::vector<std::uint32_t>(triangles.begin() + std::ptrdiff_t(half), triangles.end())};
}

// A level over the original's own vertices: the vertices it keeps are not searched, and the figures
// are those of the plain measurement, to the bit; another vertex array is refused.
TEST(SurfaceErrorMeter, ALevelOverTheOriginalsVerticesMeasuresAsAnyOtherSurface) {
  const Surface s = wavy_grid_with_degenerates(40);
  const SurfaceErrorMeter meter(s.positions, s.triangles, 3000, 2);
  WorkCrew crew;
  for (std::size_t every : {2, 3, 5}) {
    const std::vector<std::uint32_t> level = thinned(s, every);
    const SurfaceError plain = meter.measure(s.positions, level);
    const SurfaceError nested = meter.measure_level(s.positions, level, crew);
    EXPECT_GT(plain.rms, 0.0);
    EXPECT_EQ(nested.max, plain.max) << "every " << every;
    EXPECT_EQ(nested.rms, plain.rms) << "every " << every;
  }
  std::vector<float> fewer(s.positions.begin(), s.positions.end() - 3);
  EXPECT_THROW(meter.measure_level(fewer, thinned(s, 2), crew), std::invalid_argument);
  crew.close();
}

// The figures a level gets do not depend on when it reached the queue: measured beside decimation with
// one thread, or shared with finish's thread, each is what the meter measures on its own, to the bit;
// and each primitive comes back in the order meshoptimizer gives it.
TEST(LevelQueue, EveryLevelGetsWhatTheMeterAndTheCacheOrderGiveWhenItArrived) {
  const Surface s = wavy_grid_with_degenerates(40);
  const SurfaceErrorMeter meter(s.positions, s.triangles, 3000, 2);
  const std::vector<std::vector<std::uint32_t>> levels = {thinned(s, 2), thinned(s, 3), thinned(s, 5)};
  SilentProgress progress;
  LevelQueue queue(s.positions, s.triangles, 3000, 2);
  for (std::size_t k = 0; k < levels.size(); ++k) queue.add(k + 1, two_primitives(levels[k]));  // some done by the queue's thread alone
  const std::vector<QueuedLevel> done = queue.finish(4, progress);
  ASSERT_EQ(done.size(), 4u);
  EXPECT_EQ(done[0].error.max, 0.0);
  EXPECT_EQ(done[0].error.rms, 0.0);
  EXPECT_TRUE(done[0].cacheOrder.empty());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const SurfaceError alone = meter.measure(s.positions, levels[k]);
    EXPECT_GT(alone.rms, 0.0);
    EXPECT_EQ(done[k + 1].error.max, alone.max) << "level " << k + 1;
    EXPECT_EQ(done[k + 1].error.rms, alone.rms) << "level " << k + 1;
    EXPECT_EQ(meter.measure(s.positions, levels[k], 1).rms, alone.rms) << "one thread sums as many do";
    const auto primitives = two_primitives(levels[k]);
    ASSERT_EQ(done[k + 1].cacheOrder.size(), 2u);
    for (std::size_t p = 0; p < 2; ++p) {
      std::vector<std::uint32_t> expected = primitives[p];
      meshopt_optimizeVertexCache(expected.data(), expected.data(), expected.size(), s.positions.size() / 3);
      EXPECT_EQ(done[k + 1].cacheOrder[p], expected) << "level " << k + 1 << ", primitive " << p;
      EXPECT_NE(done[k + 1].cacheOrder[p], primitives[p]) << "the order changed";
    }
  }
}

// The queue orders a level in the mesh's numbering, and the level is written in another (vertices by
// rank): that is the same order only because meshoptimizer's vertex-cache order does not depend on the
// vertices' numbers. Pinned for a scrambled numbering of a real grid with seams' worth of ties.
TEST(LevelQueue, VertexCacheOrderDoesNotDependOnHowVerticesAreNumbered) {
  const Surface s = wavy_grid_with_degenerates(40);
  const std::size_t nv = s.positions.size() / 3;
  std::vector<std::uint32_t> renumber(nv);
  for (std::uint32_t v = 0; v < nv; ++v) renumber[v] = v;
  std::shuffle(renumber.begin(), renumber.end(), std::mt19937(11));
  for (const std::vector<std::uint32_t>& level : {s.triangles, thinned(s, 3)}) {
    std::vector<std::uint32_t> ordered = level;
    meshopt_optimizeVertexCache(ordered.data(), ordered.data(), ordered.size(), nv);
    std::vector<std::uint32_t> renumbered = level;
    for (std::uint32_t& v : renumbered) v = renumber[v];
    meshopt_optimizeVertexCache(renumbered.data(), renumbered.data(), renumbered.size(), nv);
    for (std::uint32_t& v : ordered) v = renumber[v];
    EXPECT_EQ(renumbered, ordered);
  }
}

// Beside a conversion's texture ladder, which takes ordinary turns of the same limit row after row, the
// queue's thread takes urgent ones: it gets through (the ladder keeps coming back for the turn), and
// the figures are the meter's, as without the ladder.
TEST(LevelQueue, MeasuresBesideWorkThatSharesItsCore) {
  const Surface s = wavy_grid_with_degenerates(40);
  const SurfaceErrorMeter meter(s.positions, s.triangles, 3000, 2);
  WorkerLimit shared(1);
  std::atomic<bool> done{false};
  std::atomic<int> ladder_turns{0};
  std::thread ladder([&] {
    while (!done) {
      const WorkerTurn turn(&shared);
      ++ladder_turns;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  std::vector<QueuedLevel> measured;
  {
    SilentProgress progress;
    LevelQueue queue(s.positions, s.triangles, 3000, 2, &shared);
    for (std::size_t k = 1; k <= 3; ++k) queue.add(k, two_primitives(thinned(s, k + 1)));
    measured = queue.finish(4, progress);
  }
  {
    LevelQueue stopped(s.positions, s.triangles, 3000, 2, &shared);  // ends with levels waiting, the ladder still busy
    for (std::size_t k = 1; k <= 3; ++k) stopped.add(k, two_primitives(thinned(s, k + 1)));
  }
  done = true;
  ladder.join();
  EXPECT_GT(ladder_turns.load(), 0);
  for (std::size_t k = 1; k <= 3; ++k) {
    const SurfaceError alone = meter.measure(s.positions, thinned(s, k + 1));
    EXPECT_EQ(measured[k].error.max, alone.max) << "level " << k;
    EXPECT_EQ(measured[k].error.rms, alone.rms) << "level " << k;
  }
}

// A run that stops during decimation (an error, a Ctrl-C) leaves the queue with levels waiting: it must
// end without doing them all or waiting forever.
TEST(LevelQueue, EndsWithLevelsStillWaiting) {
  const Surface s = wavy_grid_with_degenerates(40);
  for (int i = 0; i < 3; ++i) {
    LevelQueue queue(s.positions, s.triangles, 3000, 2);
    for (std::size_t k = 1; k <= 4; ++k) queue.add(k, two_primitives(thinned(s, k + 1)));
  }
  LevelQueue never_given_a_level(s.positions, s.triangles, 3000, 2);
}

}  // namespace
}  // namespace texmesh
