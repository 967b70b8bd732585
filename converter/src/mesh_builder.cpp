#include "mesh_builder.h"

#include <algorithm>
#include <cmath>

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

// Finds or adds an entry keyed by (position, key). Most positions carry one or two entries (one more per
// seam through them), so a short chain per position beats hashing.
template <typename Key>
class PerPositionIndex {
 public:
  explicit PerPositionIndex(std::size_t positions) : head_(positions, kNoIndex) {}
  // Returns the entry's id and whether it was just added; ids are dense, in order of first sight.
  std::pair<std::uint32_t, bool> find_or_add(std::uint32_t position, const Key& key) {
    for (std::uint32_t e = head_[position]; e != kNoIndex; e = next_[e])
      if (keys_[e] == key) return {e, false};
    const auto id = static_cast<std::uint32_t>(keys_.size());
    keys_.push_back(key);
    next_.push_back(head_[position]);
    head_[position] = id;
    return {id, true};
  }

 private:
  std::vector<std::uint32_t> head_, next_;
  std::vector<Key> keys_;
};

struct VertexKey {
  std::uint32_t texcoord;
  std::uint64_t normal;
  bool operator==(const VertexKey&) const = default;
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
  // A slot is shared by a position's corners within one smoothing group; a faceted face has its own.
  PerPositionIndex<std::uint64_t> slots(obj.positions.size() / 3);
  std::vector<std::uint32_t> corner_face(obj.corners.size());
  for (std::uint32_t fi = 0; fi < obj.faces.size(); ++fi)
    for (std::uint32_t i = 0; i < obj.faces[fi].cornerCount; ++i) corner_face[obj.faces[fi].firstCorner + i] = fi;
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
      const std::uint32_t face = corner_face[ci];
      const std::uint32_t group = obj.faces[face].smoothing;
      const std::uint64_t slot_key = group != 0 ? group : (std::uint64_t(1) << 32) | face;
      const auto [slot, added] = slots.find_or_add(c.position, slot_key);
      if (added) slot_sum.insert(slot_sum.end(), {0.0, 0.0, 0.0});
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
  PerPositionIndex<VertexKey> vertex_of(obj.positions.size() / 3);
  std::vector<std::uint32_t> corner_vertex(tri_corners.size());
  for (std::size_t i = 0; i < tri_corners.size(); ++i) {
    const ObjCorner& c = obj.corners[tri_corners[i]];
    const auto [vertex, inserted] = vertex_of.find_or_add(c.position, VertexKey{with_uv ? c.texcoord : kNoIndex, corner_normal[i]});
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
    corner_vertex[i] = vertex;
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
