#include "gltf_scene.h"

#include <cmath>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

constexpr Matrix4 kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Matrix4 multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 r{};
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[std::size_t(k * 4 + row)] * b[std::size_t(c * 4 + k)];
      r[std::size_t(c * 4 + row)] = s;
    }
  return r;
}

Matrix4 local_transform(const tinygltf::Node& node, std::size_t index) {
  const std::string name = "node " + std::to_string(index);
  Matrix4 m = kIdentity;
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) throw UserError(name + ": matrix has " + std::to_string(node.matrix.size()) + " numbers, not 16");
    for (std::size_t i = 0; i < 16; ++i) m[i] = node.matrix[i];
  } else {
    if ((!node.translation.empty() && node.translation.size() != 3) || (!node.rotation.empty() && node.rotation.size() != 4) ||
        (!node.scale.empty() && node.scale.size() != 3))
      throw UserError(name + ": translation, rotation or scale has the wrong number of components");
    double x = 0, y = 0, z = 0, w = 1;
    if (!node.rotation.empty()) {
      x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
      const double len = std::sqrt(x * x + y * y + z * z + w * w);
      if (!(len > 0)) throw UserError(name + ": rotation is not a unit quaternion");
      x /= len, y /= len, z /= len, w /= len;
    }
    const double sx = node.scale.empty() ? 1 : node.scale[0], sy = node.scale.empty() ? 1 : node.scale[1], sz = node.scale.empty() ? 1 : node.scale[2];
    // T * R * S, column-major.
    m = {(1 - 2 * (y * y + z * z)) * sx, (2 * (x * y + z * w)) * sx, (2 * (x * z - y * w)) * sx, 0,
         (2 * (x * y - z * w)) * sy, (1 - 2 * (x * x + z * z)) * sy, (2 * (y * z + x * w)) * sy, 0,
         (2 * (x * z + y * w)) * sz, (2 * (y * z - x * w)) * sz, (1 - 2 * (x * x + y * y)) * sz, 0,
         0, 0, 0, 1};
    if (!node.translation.empty()) m[12] = node.translation[0], m[13] = node.translation[1], m[14] = node.translation[2];
  }
  for (double v : m)
    if (!std::isfinite(v)) throw UserError(name + ": its transform is not finite");
  return m;
}

// Deeper than any real scene, and shallow enough that the recursion stays far from the stack's end.
constexpr int kMaxNodeDepth = 512;

void walk(const tinygltf::Model& model, std::size_t node, const Matrix4& parent, int depth, std::vector<bool>& seen, std::vector<MeshInstance>& out) {
  if (node >= model.nodes.size()) throw UserError("node " + std::to_string(node) + " does not exist");
  if (depth > kMaxNodeDepth) throw UserError("node " + std::to_string(node) + " is nested deeper than " + std::to_string(kMaxNodeDepth) + " levels");
  if (seen[node]) throw UserError("node " + std::to_string(node) + " is reached twice (glTF nodes form a tree)");
  seen[node] = true;
  const tinygltf::Node& n = model.nodes[node];
  const Matrix4 world = multiply(parent, local_transform(n, node));
  if (n.mesh >= 0) {
    if (std::size_t(n.mesh) >= model.meshes.size()) throw UserError("node " + std::to_string(node) + " names mesh " + std::to_string(n.mesh) + ", which does not exist");
    out.push_back({std::size_t(n.mesh), node, world});
  }
  for (int child : n.children) {
    if (child < 0) throw UserError("node " + std::to_string(node) + " has a negative child index");
    walk(model, std::size_t(child), world, depth + 1, seen, out);
  }
}

}  // namespace

std::vector<MeshInstance> scene_mesh_instances(const tinygltf::Model& model) {
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const std::size_t scene = model.defaultScene >= 0 ? std::size_t(model.defaultScene) : 0;
    if (scene >= model.scenes.size()) throw UserError("the default scene " + std::to_string(scene) + " does not exist");
    roots = model.scenes[scene].nodes;
  } else {
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && std::size_t(c) < is_child.size()) is_child[std::size_t(c)] = true;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!is_child[i]) roots.push_back(int(i));
  }
  std::vector<bool> seen(model.nodes.size(), false);
  std::vector<MeshInstance> out;
  for (int root : roots) {
    if (root < 0) throw UserError("a scene names a negative node index");
    walk(model, std::size_t(root), kIdentity, 0, seen, out);
  }
  return out;
}

std::array<double, 3> transform_point(const Matrix4& m, const float* p) {
  std::array<double, 3> r{};
  for (std::size_t row = 0; row < 3; ++row) r[row] = m[row] * p[0] + m[4 + row] * p[1] + m[8 + row] * p[2] + m[12 + row];
  return r;
}

std::array<double, 3> transform_normal(const Matrix4& m, const float* n) {
  // The cofactor matrix is det * (M^-1)^T: the same direction, and defined for singular M too.
  const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], i = m[10];
  const double cof[3][3] = {{e * i - f * h, -(d * i - f * g), d * h - e * g},
                            {-(b * i - c * h), a * i - c * g, -(a * h - b * g)},
                            {b * f - c * e, -(a * f - c * d), a * e - b * d}};
  std::array<double, 3> r{};
  for (std::size_t row = 0; row < 3; ++row) r[row] = cof[row][0] * n[0] + cof[row][1] * n[1] + cof[row][2] * n[2];
  const double det = determinant3(m);
  if (det < 0) r = {-r[0], -r[1], -r[2]};
  return r;
}

double determinant3(const Matrix4& m) {
  return m[0] * (m[5] * m[10] - m[9] * m[6]) - m[4] * (m[1] * m[10] - m[9] * m[2]) + m[8] * (m[1] * m[6] - m[5] * m[2]);
}

}  // namespace texmesh
