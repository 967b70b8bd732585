// The meshes a glTF scene shows and where: its node tree walked from the roots, each node's transform
// (matrix, or translation/rotation/scale) composed with its parents', and a node's EXT_mesh_gpu_instancing
// copies each placed as one more instance.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace texmesh {

using Matrix4 = std::array<double, 16>;  // column-major, as glTF stores it

struct MeshInstance {
  std::size_t mesh = 0;
  std::size_t node = 0;
  Matrix4 world{};
};

// The default scene's mesh instances (scene 0 when none is named default; every root node when the file
// has no scenes), in depth-first node order, a node's instances in their order. Throws UserError on a node
// graph that is not a forest (a node reached twice, or a cycle), a malformed transform or instance list.
std::vector<MeshInstance> scene_mesh_instances(const tinygltf::Model& model);

// p' = M p for a point; n' = (M^-1)^T n for a normal (not normalised); the upper 3x3 determinant.
std::array<double, 3> transform_point(const Matrix4& m, const float* p);
std::array<double, 3> transform_normal(const Matrix4& m, const float* n);
double determinant3(const Matrix4& m);

}  // namespace texmesh
