#include "gltf_scene.h"

#include <algorithm>
#include <cmath>

#include "texmesh/accessor_data.h"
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

// T * R * S, column-major; `q` a quaternion (x, y, z, w), normalised here.
Matrix4 trs_matrix(const double t[3], const double q[4], const double sc[3], const std::string& name) {
  const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(len > 0) || !std::isfinite(len)) throw UserError(name + ": rotation is not a unit quaternion");
  const double x = q[0] / len, y = q[1] / len, z = q[2] / len, w = q[3] / len;
  const double sx = sc[0], sy = sc[1], sz = sc[2];
  Matrix4 m = {(1 - 2 * (y * y + z * z)) * sx, (2 * (x * y + z * w)) * sx, (2 * (x * z - y * w)) * sx, 0,
               (2 * (x * y - z * w)) * sy, (1 - 2 * (x * x + z * z)) * sy, (2 * (y * z + x * w)) * sy, 0,
               (2 * (x * z + y * w)) * sz, (2 * (y * z - x * w)) * sz, (1 - 2 * (x * x + y * y)) * sz, 0,
               t[0], t[1], t[2], 1};
  for (double v : m)
    if (!std::isfinite(v)) throw UserError(name + ": its transform is not finite");
  return m;
}

Matrix4 local_transform(const tinygltf::Node& node, std::size_t index) {
  const std::string name = "node " + std::to_string(index);
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) throw UserError(name + ": matrix has " + std::to_string(node.matrix.size()) + " numbers, not 16");
    Matrix4 m{};
    for (std::size_t i = 0; i < 16; ++i) m[i] = node.matrix[i];
    for (double v : m)
      if (!std::isfinite(v)) throw UserError(name + ": its transform is not finite");
    return m;
  }
  if ((!node.translation.empty() && node.translation.size() != 3) || (!node.rotation.empty() && node.rotation.size() != 4) ||
      (!node.scale.empty() && node.scale.size() != 3))
    throw UserError(name + ": translation, rotation or scale has the wrong number of components");
  double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, sc[3] = {1, 1, 1};
  std::copy(node.translation.begin(), node.translation.end(), t);
  std::copy(node.rotation.begin(), node.rotation.end(), q);
  std::copy(node.scale.begin(), node.scale.end(), sc);
  return trs_matrix(t, q, sc, name);
}

// More copies of one mesh than any scan needs; the scene's vertex total is checked again by the reader.
constexpr std::size_t kMaxInstancesPerNode = std::size_t(1) << 16;

// EXT_mesh_gpu_instancing: the node's mesh drawn once per instance, each at the node's transform times
// the instance's own translation, rotation and scale (accessors of equal count; a missing one is the
// identity's part). An empty list when the node has no such extension.
std::vector<Matrix4> instance_transforms(const tinygltf::Model& model, const tinygltf::Node& node, std::size_t index) {
  const auto ext = node.extensions.find("EXT_mesh_gpu_instancing");
  if (ext == node.extensions.end()) return {};
  const std::string name = "node " + std::to_string(index) + " (EXT_mesh_gpu_instancing)";
  const tinygltf::Value& attributes = ext->second.Get("attributes");
  if (!attributes.IsObject()) throw UserError(name + ": no attributes object");
  std::size_t count = 0;
  bool any = false;
  auto read = [&](const char* attribute, std::size_t components) {
    const tinygltf::Value& a = attributes.Get(attribute);
    if (!a.IsInt()) return std::vector<float>{};
    std::vector<float> v = read_accessor_values(model, a.GetNumberAsInt());  // checks the index and the bytes
    const tinygltf::Accessor& accessor = model.accessors[std::size_t(a.GetNumberAsInt())];
    if (tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type)) != int(components))
      throw UserError(name + ": " + attribute + " is not a " + (components == 3 ? "VEC3" : "VEC4") + " accessor");
    const std::size_t n = v.size() / components;
    if (any && n != count)
      throw UserError(name + ": " + attribute + " has " + std::to_string(n) + " instances, the other attributes " + std::to_string(count));
    if (n > kMaxInstancesPerNode) throw UserError(name + ": " + std::to_string(n) + " instances, at most " + std::to_string(kMaxInstancesPerNode));
    count = n;
    any = true;
    return v;
  };
  const std::vector<float> translation = read("TRANSLATION", 3), rotation = read("ROTATION", 4), scale = read("SCALE", 3);
  if (!any || count == 0) throw UserError(name + ": no instances (it needs TRANSLATION, ROTATION or SCALE)");
  std::vector<Matrix4> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, sc[3] = {1, 1, 1};
    if (!translation.empty()) std::copy_n(&translation[3 * i], 3, t);
    if (!rotation.empty()) std::copy_n(&rotation[4 * i], 4, q);
    if (!scale.empty()) std::copy_n(&scale[3 * i], 3, sc);
    out[i] = trs_matrix(t, q, sc, name + ", instance " + std::to_string(i));
  }
  return out;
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
    const std::vector<Matrix4> instances = instance_transforms(model, n, node);
    if (instances.empty()) out.push_back({std::size_t(n.mesh), node, world});
    for (const Matrix4& instance : instances) out.push_back({std::size_t(n.mesh), node, multiply(world, instance)});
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
