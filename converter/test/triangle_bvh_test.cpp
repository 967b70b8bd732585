#include "triangle_bvh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "mesh_fixtures.h"

namespace texmesh {
namespace {

using test::Surface;
using V = std::array<double, 3>;

V sub(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V cross(const V& a, const V& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

double segment_distance(const V& p, const V& a, const V& b) {
  const V ab = sub(b, a);
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(sub(p, a), ab) / len2, 0.0, 1.0) : 0.0;
  const V d = sub(p, {a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]});
  return std::sqrt(dot(d, d));
}

// Where the nearest point of a triangle lies: inside, on an edge, or at a corner.
enum class Region { kInside, kEdge, kCorner };

// The distance from p to triangle abc by another route than the hierarchy's (Ericson's regions): the
// projection onto the plane when it falls inside, else the nearest of the three edges. Degenerate
// triangles are their edges.
double reference_distance(const V& p, const V& a, const V& b, const V& c, Region* region = nullptr) {
  const V n = cross(sub(b, a), sub(c, a));
  const double nn = dot(n, n);
  if (nn > 0) {
    const double t = dot(sub(p, a), n) / nn;
    const V q = {p[0] - t * n[0], p[1] - t * n[1], p[2] - t * n[2]};
    if (dot(cross(sub(b, a), sub(q, a)), n) >= 0 && dot(cross(sub(c, b), sub(q, b)), n) >= 0 && dot(cross(sub(a, c), sub(q, c)), n) >= 0) {
      if (region) *region = Region::kInside;
      return std::abs(t) * std::sqrt(nn);
    }
  }
  const double edges[3] = {segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)};
  const double best = *std::min_element(edges, edges + 3);
  if (region) {
    const double corners[3] = {std::sqrt(dot(sub(p, a), sub(p, a))), std::sqrt(dot(sub(p, b), sub(p, b))), std::sqrt(dot(sub(p, c), sub(p, c)))};
    *region = *std::min_element(corners, corners + 3) <= best * (1 + 1e-12) ? Region::kCorner : Region::kEdge;
  }
  return best;
}

V corner(const Surface& s, std::uint32_t v) { return {s.positions[3 * v], s.positions[3 * v + 1], s.positions[3 * v + 2]}; }

double reference_surface_distance(const Surface& s, const V& p) {
  double best = INFINITY;
  for (std::size_t t = 0; t + 2 < s.triangles.size(); t += 3)
    best = std::min(best, reference_distance(p, corner(s, s.triangles[t]), corner(s, s.triangles[t + 1]), corner(s, s.triangles[t + 2])));
  return best;
}

// Queries chained through the nearest-triangle hint (as the error meter runs them) give the exact
// nearest distance, degenerate triangles or not, and never NaN.
TEST(TriangleBvh, HintedQueriesMatchAReferenceAmongDegenerateTriangles) {
  const Surface s = test::wavy_grid_with_degenerates(12);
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
    EXPECT_NEAR(hinted, reference_surface_distance(s, {p[0], p[1], p[2]}), 1e-9) << "query " << i;
    EXPECT_EQ(bvh.distance(p), hinted) << "query " << i << " without a hint";
  }
}

// Each of a triangle's four lanes of a leaf (the hierarchy tests a leaf's triangles together) gives
// the distance its own triangle has, wherever the nearest point lies: inside, on an edge, at a corner.
TEST(TriangleBvh, EveryLaneOfALeafGivesItsTrianglesDistanceInEveryRegion) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int regions[3] = {0, 0, 0};
  for (int round = 0; round < 300; ++round) {
    Surface s;  // four separate random triangles: one leaf
    for (int k = 0; k < 12; ++k) s.positions.insert(s.positions.end(), {float(unit(rng)), float(unit(rng)), float(unit(rng))});
    for (std::uint32_t v = 0; v < 12; ++v) s.triangles.push_back(v);
    const TriangleBvh bvh(s.positions, s.triangles);
    for (int q = 0; q < 8; ++q) {
      const V p = {2 * unit(rng), 2 * unit(rng), 2 * unit(rng)};
      for (std::uint32_t t = 0; t < 4; ++t) {
        // One triangle alone, so the answer is that triangle's distance.
        const Surface one{s.positions, {3 * t, 3 * t + 1, 3 * t + 2}};
        Region region{};
        const double expected = reference_distance(p, corner(s, 3 * t), corner(s, 3 * t + 1), corner(s, 3 * t + 2), &region);
        ++regions[int(region)];
        EXPECT_NEAR(TriangleBvh(one.positions, one.triangles).distance(p.data()), expected, 1e-12 * (1 + expected)) << "round " << round;
      }
      EXPECT_NEAR(bvh.distance(p.data()), reference_surface_distance(s, p), 1e-12) << "round " << round;
    }
  }
  for (int r = 0; r < 3; ++r) EXPECT_GT(regions[r], 200) << "region " << r << " was hardly tried";
}

// Clusters of triangles at sizes halving 40 times: the codes' splits peel one cluster off at a time,
// so the hierarchy is far deeper than a balanced one (and its stack deepest). The answers stay exact
// at every scale. (The sanitizer build would catch a search that ran off its stack.)
TEST(TriangleBvh, AnUnbalancedHierarchyAnswersExactlyAtEveryScale) {
  Surface s;
  for (int k = 0; k < 40; ++k) {
    const double size = std::ldexp(1.0, -k);
    for (int j = 0; j < 5; ++j) {
      const auto base = static_cast<std::uint32_t>(s.positions.size() / 3);
      const double x = size * (1 + 0.1 * j), y = size, z = size * (1 - 0.05 * j);
      s.positions.insert(s.positions.end(), {float(x), float(y), float(z), float(x + 0.1 * size), float(y), float(z), float(x), float(y + 0.1 * size), float(z + 0.01 * size)});
      s.triangles.insert(s.triangles.end(), {base, base + 1, base + 2});
    }
  }
  const TriangleBvh bvh(s.positions, s.triangles);
  std::uint32_t nearest = TriangleBvh::kNoTriangle;
  for (int k = 0; k < 40; ++k) {
    const double size = std::ldexp(1.0, -k);
    const V p = {size * 1.05, size * 1.02, size * 1.3};
    const double expected = reference_surface_distance(s, p);
    EXPECT_NEAR(bvh.distance(p.data(), nearest), expected, 1e-6 * expected) << "scale 2^-" << k;
    EXPECT_NEAR(bvh.distance(p.data()), expected, 1e-6 * expected) << "scale 2^-" << k << " without a hint";
  }
}

TEST(TriangleBvh, NoSurfaceAndNoPointAreAtNoDistance) {
  const double origin[3] = {0, 0, 0}, undefined[3] = {0, NAN, 0};
  EXPECT_EQ(TriangleBvh({}, {}).distance(origin), INFINITY);
  const Surface s = test::wavy_grid_with_degenerates(4);
  const TriangleBvh bvh(s.positions, s.triangles);
  EXPECT_EQ(bvh.distance(undefined), INFINITY) << "a NaN coordinate is inside no box";
  std::uint32_t stale = 1u << 30;  // a hint from some other hierarchy
  EXPECT_NEAR(bvh.distance(origin, stale), reference_surface_distance(s, {0, 0, 0}), 1e-12);
}

}  // namespace
}  // namespace texmesh
