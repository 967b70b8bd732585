// The welded surface: vertices at one place become one, numbered in position order (the order ties
// are broken in downstream), with one-rings and boundary flags; and the first-use order the decimator
// works in.
#include "surface_topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <set>

#include "mesh_fixtures.h"

namespace texmesh {
namespace {

std::array<std::uint32_t, 3> bits_of(const SurfaceTopology& s, std::size_t v) {
  std::array<std::uint32_t, 3> b{};
  std::memcpy(b.data(), &s.positions[3 * v], sizeof b);
  return b;
}

TEST(SurfaceTopology, WeldsSeamCopiesAndNumbersVerticesInPositionOrder) {
  // The seam column exists twice in the mesh; the welded surface has it once.
  const TriangleMesh mesh = test::seamed_cylinder(12, 5, [](double, double) { return 1.0; });
  const SurfaceTopology s = build_surface_topology(mesh);
  ASSERT_EQ(s.vertexCount(), std::size_t(12 * 6));
  for (std::size_t m = 0; m < mesh.vertexCount(); ++m)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(s.positions[3 * s.surfaceOf[m] + std::size_t(d)], mesh.positions[3 * m + std::size_t(d)]);
  for (std::size_t v = 1; v < s.vertexCount(); ++v) EXPECT_LT(bits_of(s, v - 1), bits_of(s, v)) << v;
  // Each vertex of the open cylinder: 6 neighbours inside, 4 on the two rims, which are the boundary.
  for (std::size_t v = 0; v < s.vertexCount(); ++v) {
    const bool rim = s.positions[3 * v + 1] == 0.0f || s.positions[3 * v + 1] == 1.0f;
    EXPECT_EQ(s.boundary[v], rim ? 1 : 0) << v;
    EXPECT_EQ(s.offsets[v + 1] - s.offsets[v], rim ? 4u : 6u) << v;
    EXPECT_EQ(s.nonManifold[v], 0);
  }
}

TEST(SurfaceTopology, MinusZeroAndPlusZeroAreOnePlace) {
  TriangleMesh mesh;
  mesh.positions = {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, -0.0f, 0.0f, -0.0f, 1.0f, 1.0f, 0.0f};
  mesh.normals.assign(mesh.positions.size(), 0.0f);
  Primitive p;
  p.indices = {0, 1, 2, 3, 4, 2};
  mesh.primitives.push_back(p);
  const SurfaceTopology s = build_surface_topology(mesh);
  EXPECT_EQ(s.vertexCount(), 4u);
  EXPECT_EQ(s.surfaceOf[0], s.surfaceOf[3]);
}

TEST(SurfaceTopology, FirstUseOrderFollowsTheMeshAndIsAPermutation) {
  const TriangleMesh mesh = test::seamed_cylinder(9, 4, [](double a, double y) { return 1.0 + 0.2 * std::sin(3 * a) * y; });
  const SurfaceTopology s = build_surface_topology(mesh);
  const std::vector<std::uint32_t> order = first_use_order(s);
  ASSERT_EQ(order.size(), s.vertexCount());
  EXPECT_EQ(std::set<std::uint32_t>(order.begin(), order.end()).size(), s.vertexCount());
  // Entry i is the i-th surface vertex the mesh's vertices reach, in their order.
  std::vector<std::uint32_t> expected;
  for (std::uint32_t sv : s.surfaceOf)
    if (std::find(expected.begin(), expected.end(), sv) == expected.end()) expected.push_back(sv);
  EXPECT_EQ(order, expected);
  EXPECT_NE(order[1], 1u);  // the position order differs from the mesh's here, or the test pins nothing
}

}  // namespace
}  // namespace texmesh
