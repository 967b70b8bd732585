#include "decimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "mesh_fixtures.h"
#include "scale_space.h"
#include "worker_limit.h"

namespace texmesh {
namespace {

Decimation run(const TriangleMesh& mesh, DecimationOptions options = {}, WorkerLimit* shared_cores = nullptr) {
  SilentProgress progress;
  const SurfaceTopology s = build_surface_topology(mesh);
  const ScaleSpace space = analyze_scale_space(s, {}, progress);
  return decimate(mesh, s, removal_priority(space), options, progress, {}, shared_cores);
}

std::set<std::uint32_t> used_vertices(const DecimatedLevel& level) {
  std::set<std::uint32_t> used;
  for (const auto& p : level.indices) used.insert(p.begin(), p.end());
  return used;
}

const auto kBumps = [](double x, double y) { return 0.05 * std::sin(6 * x) * std::cos(5 * y) + 0.01 * std::sin(23 * x + 7 * y); };

TEST(Decimation, LevelsAreNestedAndReachTheirTargets) {
  const TriangleMesh mesh = test::height_grid(60, kBumps);
  const Decimation d = run(mesh);
  ASSERT_EQ(d.levels.size(), 5u);
  const double initial = double(mesh.triangleCount());
  for (std::size_t k = 1; k < d.levels.size(); ++k) {
    EXPECT_LE(d.levels[k].triangles, d.levels[k].target * initial) << k;
    const auto coarse = used_vertices(d.levels[k]), fine = used_vertices(d.levels[k - 1]);
    for (std::uint32_t v : coarse) ASSERT_TRUE(fine.count(v)) << "level " << k << " uses vertex " << v << " that level " << k - 1 << " does not";
    // levelsUsed agrees with the sets it summarises
    for (std::uint32_t v : coarse) EXPECT_GE(d.levelsUsed[v], k + 1);
  }
}

// Removals off the slabs' borders run on several cores at once. The cut into slabs does not depend on
// the number of threads, so neither may anything decimation gives; and each level is still taken right
// after the removal that reaches its target (one takes at most two triangles).
TEST(Decimation, TheSameLevelsOnAnyNumberOfThreads) {
  const TriangleMesh mesh = test::height_grid(250, kBumps);  // 63,001 vertices: five slabs
  DecimationOptions one, four;
  one.threads = 1;
  four.threads = 4;
  const Decimation a = run(mesh, one), b = run(mesh, four);
  ASSERT_EQ(a.levels.size(), 5u);
  ASSERT_EQ(b.levels.size(), a.levels.size());
  const double initial = double(mesh.triangleCount());
  for (std::size_t k = 1; k < a.levels.size(); ++k) {
    EXPECT_EQ(a.levels[k].indices, b.levels[k].indices) << "level " << k;
    const auto target = static_cast<std::uint32_t>(std::floor(a.levels[k].target * initial));
    EXPECT_LE(a.levels[k].triangles, target) << k;
    EXPECT_GE(a.levels[k].triangles + 1, target) << "level " << k << " overshot its target";
    const auto coarse = used_vertices(a.levels[k]), fine = used_vertices(a.levels[k - 1]);
    for (std::uint32_t v : coarse) ASSERT_TRUE(fine.count(v)) << "level " << k << " uses vertex " << v << " that level " << k - 1 << " does not";
  }
  EXPECT_EQ(a.levelsUsed, b.levelsUsed);
  EXPECT_EQ(a.lastUse, b.lastUse);
}

// Decimation's second worker takes only spare turns of the cores it shares (the level queue measures
// urgently meanwhile). With every turn held for the whole run, decimation still ends, on its own core,
// with the levels it gives on one thread: it does not wait for a turn it no longer needs.
TEST(Decimation, EndsWithoutWaitingForTheCoreItShares) {
  const TriangleMesh mesh = test::height_grid(250, kBumps);
  DecimationOptions one, two;
  one.threads = 1;
  two.threads = 2;
  WorkerLimit shared(1);
  Decimation beside;
  {
    const WorkerTurn measuring(&shared, Turn::Urgent);
    beside = run(mesh, two, &shared);  // hangs if the helper's wait for a turn holds decimation's end
  }
  const Decimation alone = run(mesh, one);
  ASSERT_EQ(beside.levels.size(), alone.levels.size());
  for (std::size_t k = 1; k < alone.levels.size(); ++k) EXPECT_EQ(beside.levels[k].indices, alone.levels[k].indices) << "level " << k;
}

// The slabs' borders are visited after the rest of each pass, not left out: the coarsest level keeps no
// more vertices along the cuts (x = 0.2, 0.4, 0.6, 0.8: five slabs of equal counts across x) than
// between them.
TEST(Decimation, TheSlabsBordersAreDecimatedLikeTheRest) {
  const TriangleMesh mesh = test::height_grid(250, kBumps);
  const Decimation d = run(mesh);
  ASSERT_EQ(d.levels.size(), 5u);
  auto kept_near = [&](const std::vector<double>& xs) {
    std::size_t kept = 0;
    for (std::uint32_t v : used_vertices(d.levels.back()))
      for (double x : xs) kept += std::fabs(mesh.positions[3 * std::size_t(v)] - x) < 0.01;
    return double(kept) / double(xs.size());
  };
  const double on_cuts = kept_near({0.2, 0.4, 0.6, 0.8}), between = kept_near({0.1, 0.3, 0.5, 0.7, 0.9});
  EXPECT_GT(between, 0);
  EXPECT_LT(on_cuts, 2 * between) << "vertices within 0.01 of a cut: " << on_cuts << " a cut, " << between << " elsewhere";
}

// A target the error bound keeps out of reach still gets a level, at the closest count reached (before,
// no coarser level was written at all when the one target asked for could not be met).
TEST(Decimation, AnUnreachableTargetGetsTheClosestLevel) {
  const TriangleMesh mesh = test::height_grid(60, kBumps);
  DecimationOptions tight;
  tight.targets = {0.001};
  tight.maxError = 0.002;  // of the diagonal: far from 0.1% of the triangles
  const Decimation d = run(mesh, tight);
  ASSERT_EQ(d.levels.size(), 2u);
  EXPECT_GT(d.levels[1].triangles, 0.001 * double(mesh.triangleCount()));
  EXPECT_LE(double(d.levels[1].triangles), 0.8 * double(mesh.triangleCount()));
  for (std::uint32_t v : used_vertices(d.levels[1])) EXPECT_GE(d.levelsUsed[v], 2u);
}

TEST(Decimation, NoFaceFlipsAndNoUvFoldsOnAHeightField) {
  const TriangleMesh mesh = test::height_grid(60, kBumps);
  const Decimation d = run(mesh);
  for (const DecimatedLevel& level : d.levels)
    for (std::size_t i = 0; i < level.indices[0].size(); i += 3) {
      const std::uint32_t a = level.indices[0][i], b = level.indices[0][i + 1], c = level.indices[0][i + 2];
      auto p = [&](std::uint32_t v, int k) { return double(mesh.positions[3 * v + std::size_t(k)]); };
      auto t = [&](std::uint32_t v, int k) { return double(mesh.texcoords[2 * v + std::size_t(k)]); };
      const double nz = (p(b, 0) - p(a, 0)) * (p(c, 1) - p(a, 1)) - (p(b, 1) - p(a, 1)) * (p(c, 0) - p(a, 0));
      EXPECT_GT(nz, 0) << "a triangle faces down";
      const double uv = (t(b, 0) - t(a, 0)) * (t(c, 1) - t(a, 1)) - (t(b, 1) - t(a, 1)) * (t(c, 0) - t(a, 0));
      EXPECT_GT(uv, 0) << "a UV triangle folded over";
    }
}

TEST(Decimation, TheBoundaryStaysOnItself) {
  const TriangleMesh mesh = test::height_grid(60, kBumps);
  const Decimation d = run(mesh);
  const DecimatedLevel& coarsest = d.levels.back();
  // Every boundary edge of the coarsest level runs along one side of the unit square.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  const auto& idx = coarsest.indices[0];
  for (std::size_t i = 0; i < idx.size(); i += 3)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = idx[i + std::size_t(k)], b = idx[i + std::size_t((k + 1) % 3)];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  int boundary = 0;
  for (const auto& [e, n] : edges) {
    if (n != 1) continue;
    ++boundary;
    const float xa = mesh.positions[3 * e.first], ya = mesh.positions[3 * e.first + 1];
    const float xb = mesh.positions[3 * e.second], yb = mesh.positions[3 * e.second + 1];
    const bool on_side = (xa == xb && (xa == 0.0f || xa == 1.0f)) || (ya == yb && (ya == 0.0f || ya == 1.0f));
    EXPECT_TRUE(on_side) << "boundary edge (" << xa << "," << ya << ")-(" << xb << "," << yb << ") cuts a corner";
  }
  EXPECT_GE(boundary, 4);
}

TEST(Decimation, UvSeamsAreNeverCut) {
  const TriangleMesh mesh = test::seamed_cylinder(64, 32, [](double a, double y) { return 0.5 + 0.03 * std::sin(5 * a) * std::cos(9 * y); });
  const Decimation d = run(mesh);
  ASSERT_GT(d.levels.size(), 2u);
  for (const DecimatedLevel& level : d.levels)
    for (std::size_t i = 0; i < level.indices[0].size(); i += 3) {
      float lo = 2, hi = -1;
      for (int k = 0; k < 3; ++k) {
        const float u = mesh.texcoords[2 * std::size_t(level.indices[0][i + std::size_t(k)])];
        lo = std::min(lo, u);
        hi = std::max(hi, u);
      }
      ASSERT_LT(hi - lo, 0.5f) << "a triangle spans the seam: it mixes u near 0 and u near 1";
    }
}

TEST(Decimation, NonManifoldVerticesAreKept) {
  TriangleMesh mesh = test::height_grid(20, kBumps);
  // A fin: two extra triangles on the grid's edge between vertices 210 and 211 make it non-manifold.
  const std::uint32_t a = 210, b = 211;
  for (float z : {0.3f, -0.3f}) {
    mesh.positions.insert(mesh.positions.end(), {mesh.positions[3 * a], mesh.positions[3 * a + 1] + 0.02f, z});
    mesh.normals.insert(mesh.normals.end(), {1, 0, 0});
    mesh.texcoords.insert(mesh.texcoords.end(), {0.5f, 0.5f});
    mesh.primitives[0].indices.insert(mesh.primitives[0].indices.end(), {a, b, std::uint32_t(mesh.vertexCount() - 1)});
  }
  const Decimation d = run(mesh);
  const auto kept = used_vertices(d.levels.back());
  EXPECT_TRUE(kept.count(a) && kept.count(b));
}

TEST(Decimation, TooSmallToSimplifyGivesTheOriginalOnly) {
  TriangleMesh tetra;
  tetra.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  tetra.normals = {-1, -1, -1, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  tetra.primitives.push_back({0, {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3}});
  const Decimation d = run(tetra);
  EXPECT_EQ(d.levels.size(), 1u);
}

TEST(Decimation, DisconnectedPartsAllSurviveAndDegenerateInputIsHarmless) {
  TriangleMesh mesh = test::height_grid(30, kBumps);
  const TriangleMesh second = test::height_grid(30, kBumps);
  const auto offset = static_cast<std::uint32_t>(mesh.vertexCount());
  for (std::size_t i = 0; i < second.positions.size(); i += 3) {
    mesh.positions.insert(mesh.positions.end(), {second.positions[i] + 2.0f, second.positions[i + 1], second.positions[i + 2]});
    mesh.normals.insert(mesh.normals.end(), {0, 0, 1});
  }
  mesh.texcoords.insert(mesh.texcoords.end(), second.texcoords.begin(), second.texcoords.end());
  for (std::uint32_t i : second.primitives[0].indices) mesh.primitives[0].indices.push_back(i + offset);
  // A zero-area triangle with three distinct, collinear corners, and a duplicate of an existing vertex.
  mesh.primitives[0].indices.insert(mesh.primitives[0].indices.end(), {0, 1, 2});
  mesh.positions.insert(mesh.positions.end(), {mesh.positions[3], mesh.positions[4], mesh.positions[5]});
  mesh.normals.insert(mesh.normals.end(), {0, 0, 1});
  mesh.texcoords.insert(mesh.texcoords.end(), {mesh.texcoords[2], mesh.texcoords[3]});
  const Decimation d = run(mesh);
  ASSERT_GT(d.levels.size(), 2u);
  bool left = false, right = false;
  for (std::uint32_t v : used_vertices(d.levels.back())) (mesh.positions[3 * v] > 1.5f ? right : left) = true;
  EXPECT_TRUE(left && right);
}

}  // namespace
}  // namespace texmesh
