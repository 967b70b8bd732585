#include "mesh_builder.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "triangulate.h"

namespace texmesh {
namespace {

struct Vec3 {
  double x, y, z;
};
Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double length(const Vec3& a) { return std::sqrt(dot(a, a)); }

Vec3 vec(const std::vector<float>& p, std::uint32_t i) { return {p[3 * std::size_t(i)], p[3 * std::size_t(i) + 1], p[3 * std::size_t(i) + 2]}; }

// A corner's normal comes from the file (kind 0, the vn index) or from a computed slot (kind 1).
std::uint64_t normal_key(std::uint32_t kind, std::uint32_t id) { return (std::uint64_t(kind) << 32) | id; }

struct VertexKey {
  std::uint32_t position, texcoord;
  std::uint64_t normal;
  bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint64_t h = k.position * 0x9E3779B97F4A7C15ull;
    h ^= (k.texcoord + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= (k.normal + 0x165667B19E3779F9ull) * 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

bool usable_file_normal(const ObjData& obj, std::uint32_t n) {
  if (n == kNoIndex) return false;
  const Vec3 v = vec(obj.normals, n);
  const double len = length(v);
  return std::isfinite(len) && len > 1e-20;
}

}  // namespace

TriangleMesh build_triangle_mesh(const ObjData& obj, const std::vector<std::uint32_t>& materialOf,
                                 const MeshBuildOptions& options, Progress& progress, MeshBuildStats& stats) {
  // 1. Triangles as triples of corner indices, degenerate ones (a repeated vertex) dropped.
  progress.begin("triangulating", obj.faces.size());
  std::vector<std::uint32_t> tri_corners;
  std::vector<std::uint32_t> tri_material;
  tri_corners.reserve(obj.corners.size() * 3 / 2);
  std::vector<std::uint32_t> polygon, local;
  for (std::size_t fi = 0; fi < obj.faces.size(); ++fi) {
    const ObjFace& f = obj.faces[fi];
    polygon.clear();
    local.clear();
    for (std::uint32_t i = 0; i < f.cornerCount; ++i) polygon.push_back(obj.corners[f.firstCorner + i].position);
    if (f.cornerCount > 3) ++stats.polygonsTriangulated;
    const std::size_t made = triangulate_polygon(polygon, obj.positions, local);
    if (made == 0) ++stats.degenerateTrianglesDropped;  // fewer than 3 distinct corners
    else if (made + 2 < f.cornerCount) ++stats.polygonsWithRepeatedCorners;
    for (std::size_t t = 0; t < made; ++t) {
      const std::uint32_t c[3] = {f.firstCorner + local[3 * t], f.firstCorner + local[3 * t + 1], f.firstCorner + local[3 * t + 2]};
      const std::uint32_t p0 = obj.corners[c[0]].position, p1 = obj.corners[c[1]].position, p2 = obj.corners[c[2]].position;
      if (p0 == p1 || p1 == p2 || p0 == p2) {
        ++stats.degenerateTrianglesDropped;
        continue;
      }
      tri_corners.insert(tri_corners.end(), c, c + 3);
      tri_material.push_back(materialOf[f.material]);
    }
    if ((fi & 0xFFFF) == 0) progress.advance(fi);
  }
  progress.end();
  const std::size_t triangle_count = tri_material.size();

  // 2. Normal keys per triangle corner; computed slots are shared by a position within one smoothing group.
  progress.begin("normals", triangle_count);
  std::vector<std::uint64_t> corner_normal(tri_corners.size());
  std::vector<double> slot_sum;  // xyz per computed slot
  std::unordered_map<std::uint64_t, std::uint32_t> smooth_slot;
  auto new_slot = [&]() {
    slot_sum.insert(slot_sum.end(), {0.0, 0.0, 0.0});
    return static_cast<std::uint32_t>(slot_sum.size() / 3 - 1);
  };
  // Each triangle remembers its face for the smoothing group; recover it from the corner's face by a walk.
  std::vector<std::uint32_t> corner_face(obj.corners.size());
  for (std::uint32_t fi = 0; fi < obj.faces.size(); ++fi)
    for (std::uint32_t i = 0; i < obj.faces[fi].cornerCount; ++i) corner_face[obj.faces[fi].firstCorner + i] = fi;
  std::unordered_map<std::uint64_t, std::uint32_t> flat_slot;  // (face, position) -> slot for faceted faces
  for (std::size_t t = 0; t < triangle_count; ++t) {
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) p[k] = vec(obj.positions, obj.corners[tri_corners[3 * t + k]].position);
    const Vec3 n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    const double area2 = length(n);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t ci = tri_corners[3 * t + k];
      const ObjCorner& c = obj.corners[ci];
      if (usable_file_normal(obj, c.normal)) {
        corner_normal[3 * t + k] = normal_key(0, c.normal);
        continue;
      }
      const ObjFace& f = obj.faces[corner_face[ci]];
      std::uint32_t slot;
      if (f.smoothing != 0) {
        const auto [it, inserted] = smooth_slot.try_emplace((std::uint64_t(f.smoothing) << 32) | c.position, 0);
        if (inserted) it->second = new_slot();
        slot = it->second;
      } else {
        const auto [it, inserted] = flat_slot.try_emplace((std::uint64_t(corner_face[ci]) << 32) | c.position, 0);
        if (inserted) it->second = new_slot();
        slot = it->second;
      }
      corner_normal[3 * t + k] = normal_key(1, slot);
      if (area2 > 0) {  // angle-weighted face normal
        const Vec3 e1 = sub(p[(k + 1) % 3], p[k]), e2 = sub(p[(k + 2) % 3], p[k]);
        const double l1 = length(e1), l2 = length(e2);
        if (l1 > 0 && l2 > 0) {
          const double angle = std::acos(std::clamp(dot(e1, e2) / (l1 * l2), -1.0, 1.0));
          slot_sum[3 * slot] += n.x / area2 * angle;
          slot_sum[3 * slot + 1] += n.y / area2 * angle;
          slot_sum[3 * slot + 2] += n.z / area2 * angle;
        }
      }
    }
  }
  progress.end();

  // 3. Weld corners into vertices; a vertex is one (position, uv, normal) combination.
  progress.begin("welding", triangle_count);
  TriangleMesh mesh;
  const bool with_uv = options.keepTexcoords && !obj.texcoords.empty();
  const bool with_color = !obj.colors.empty();
  std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> vertex_of;
  vertex_of.reserve(obj.positions.size() / 3 * 2);
  std::vector<std::uint32_t> corner_vertex(tri_corners.size());
  for (std::size_t i = 0; i < tri_corners.size(); ++i) {
    const ObjCorner& c = obj.corners[tri_corners[i]];
    const VertexKey key{c.position, with_uv ? c.texcoord : kNoIndex, corner_normal[i]};
    const auto [it, inserted] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size() / 3));
    if (inserted) {
      for (int k = 0; k < 3; ++k) mesh.positions.push_back(obj.positions[3 * std::size_t(c.position) + k]);
      if (with_color)
        for (int k = 0; k < 3; ++k) mesh.colors.push_back(obj.colors[3 * std::size_t(c.position) + k]);
      if (with_uv) {
        const bool has = c.texcoord != kNoIndex;
        mesh.texcoords.push_back(has ? obj.texcoords[2 * std::size_t(c.texcoord)] : 0.0f);
        mesh.texcoords.push_back(has ? 1.0f - obj.texcoords[2 * std::size_t(c.texcoord) + 1] : 0.0f);  // glTF's v points down
      }
      const std::uint64_t nk = corner_normal[i];
      const bool from_file = (nk >> 32) == 0;
      const std::uint32_t id = static_cast<std::uint32_t>(nk & 0xFFFFFFFFu);
      Vec3 n = from_file ? vec(obj.normals, id) : Vec3{slot_sum[3 * id], slot_sum[3 * id + 1], slot_sum[3 * id + 2]};
      const double len = length(n);
      if (!(len > 1e-30) || !std::isfinite(len)) {
        n = {0, 1, 0};  // every face around it is degenerate: any unit vector will do
      } else {
        n = {n.x / len, n.y / len, n.z / len};
      }
      if (!from_file) ++stats.normalsComputed;
      mesh.normals.insert(mesh.normals.end(), {float(n.x), float(n.y), float(n.z)});
    }
    corner_vertex[i] = it->second;
    if ((i & 0x3FFFF) == 0) progress.advance(i / 3);
  }
  progress.end();

  // 4. One primitive per output material, in material order.
  std::uint32_t material_count = 0;
  for (std::uint32_t m : materialOf) material_count = std::max(material_count, m + 1);
  std::vector<std::size_t> per_material(material_count, 0);
  for (std::uint32_t m : tri_material) ++per_material[m];
  std::vector<std::int64_t> primitive_of(material_count, -1);
  for (std::uint32_t m = 0; m < material_count; ++m) {
    if (!per_material[m]) continue;
    primitive_of[m] = static_cast<std::int64_t>(mesh.primitives.size());
    mesh.primitives.push_back({m, {}});
    mesh.primitives.back().indices.reserve(per_material[m] * 3);
  }
  for (std::size_t t = 0; t < triangle_count; ++t) {
    auto& indices = mesh.primitives[static_cast<std::size_t>(primitive_of[tri_material[t]])].indices;
    indices.insert(indices.end(), {corner_vertex[3 * t], corner_vertex[3 * t + 1], corner_vertex[3 * t + 2]});
  }
  return mesh;
}

}  // namespace texmesh
