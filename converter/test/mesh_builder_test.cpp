#include "mesh_builder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace texmesh {
namespace {

const char* kCube =
    "v -1 -1 1\nv -1 -1 -1\nv -1 1 -1\nv -1 1 1\nv 1 -1 1\nv 1 -1 -1\nv 1 1 -1\nv 1 1 1\n"
    "f 4 3 2 1\nf 2 6 5 1\nf 3 7 6 2\nf 8 7 3 4\nf 5 8 4 1\nf 6 7 8 5\n";

TriangleMesh build(const std::string& text, MeshBuildStats* stats_out = nullptr, bool keep_uv = true) {
  const ObjData obj = parse_obj(text, "in.obj");
  std::vector<std::uint32_t> material_of(obj.materialNames.size());
  for (std::size_t i = 0; i < material_of.size(); ++i) material_of[i] = std::uint32_t(i);
  SilentProgress progress;
  MeshBuildStats stats;
  MeshBuildOptions options;
  options.keepTexcoords = keep_uv;
  TriangleMesh mesh = build_triangle_mesh(obj, material_of, options, progress, stats);
  if (stats_out) *stats_out = stats;
  return mesh;
}

double length(const float* n) { return std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]); }

TEST(BuildMesh, SmoothCubeSharesVerticesWithDiagonalNormals) {
  const TriangleMesh m = build(kCube);
  EXPECT_EQ(m.vertexCount(), 8u);
  EXPECT_EQ(m.triangleCount(), 12u);
  for (std::size_t v = 0; v < 8; ++v) {
    const float* n = &m.normals[3 * v];
    EXPECT_NEAR(length(n), 1.0, 1e-6);
    for (int k = 0; k < 3; ++k) {  // outward, along the corner's diagonal
      EXPECT_NEAR(std::fabs(n[k]), 1 / std::sqrt(3.0), 1e-5);
      EXPECT_GT(n[k] * m.positions[3 * v + std::size_t(k)], 0);
    }
  }
}

TEST(BuildMesh, FacetedCubeSplitsAtEveryCreaseWithFaceNormals) {
  const TriangleMesh m = build(std::string("s off\n") + kCube);
  EXPECT_EQ(m.vertexCount(), 24u);
  for (std::size_t v = 0; v < 24; ++v) {
    const float* n = &m.normals[3 * v];
    int axis_aligned = 0;
    for (int k = 0; k < 3; ++k) axis_aligned += std::fabs(std::fabs(n[k]) - 1.0f) < 1e-6f;
    EXPECT_EQ(axis_aligned, 1);
  }
}

TEST(BuildMesh, UvSeamSplitsAVertexAndVIsFlipped) {
  // Two triangles share the edge 2-3 in space, but the second maps it elsewhere in the texture.
  const TriangleMesh m = build("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.5 0.25\nvt 0 1\n"
                               "f 1/1 2/2 3/3\nf 1/1 3/4 4/5\n");
  EXPECT_EQ(m.vertexCount(), 5u);  // position 3 appears with two UVs
  ASSERT_EQ(m.texcoords.size(), 10u);
  EXPECT_FLOAT_EQ(m.texcoords[2 * 3 + 1], 0.75f);  // 1 - 0.25
}

TEST(BuildMesh, FileNormalsAreNormalisedAndZeroOnesReplaced) {
  const TriangleMesh m = build("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 5\nvn 0 0 0\nf 1//1 2//1 3//2\n");
  ASSERT_EQ(m.vertexCount(), 3u);
  EXPECT_FLOAT_EQ(m.normals[2], 1.0f);
  EXPECT_NEAR(m.normals[8], 1.0f, 1e-6);  // computed from the face instead of the zero vector
}

TEST(BuildMesh, DegenerateTrianglesAreDroppedAndCounted) {
  MeshBuildStats stats;
  const TriangleMesh m = build("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\nf 2 3 3\n", &stats);
  EXPECT_EQ(m.triangleCount(), 1u);
  EXPECT_EQ(stats.degenerateTrianglesDropped, 2u);
}

TEST(BuildMesh, OnePrimitivePerMaterialInFirstUseOrder) {
  const TriangleMesh m = build("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl b\nf 1 2 3\nusemtl a\nf 2 4 3\nusemtl b\nf 1 2 4\n");
  ASSERT_EQ(m.primitives.size(), 2u);
  EXPECT_EQ(m.primitives[0].material, 1u);  // "b" was used first (0 is the implicit default)
  EXPECT_EQ(m.primitives[0].indices.size(), 6u);
  EXPECT_EQ(m.primitives[1].material, 2u);
}

TEST(BuildMesh, TexcoordsDroppedWhenNotWanted) {
  const TriangleMesh m = build("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n", nullptr, false);
  EXPECT_TRUE(m.texcoords.empty());
}

}  // namespace
}  // namespace texmesh
