#include "level_writer.h"

#include "gltf_builder.h"

namespace texmesh {
namespace {

std::vector<float> slice(const std::vector<float>& v, std::size_t first, std::size_t count, std::size_t k) {
  return {v.begin() + std::ptrdiff_t(first * k), v.begin() + std::ptrdiff_t((first + count) * k)};
}

}  // namespace

std::vector<Level> add_level_data(tinygltf::Model& model, const LodSet& lods, const std::vector<std::uint32_t>& primitive_materials,
                                  const std::string& stem) {
  GltfBuilder builder(model);
  const TriangleMesh& m = lods.mesh;
  std::vector<Level> out;
  std::uint32_t previous = 0;
  for (std::size_t k = 0; k < lods.levels.size(); ++k) {
    const LodLevelInfo& info = lods.levels[k];
    Level level;
    level.scale = info.scale;
    level.sigma = info.sigma;
    level.vertexCount = info.vertexCount;
    level.triangleCount = info.triangleCount;
    level.featurePointCount = info.featurePointCount;
    level.error = {info.errorMax, info.errorRms};

    const std::string prefix = stem + ".lod" + std::to_string(k);
    const int vertices = builder.add_buffer(prefix + ".vertices.bin");
    const std::size_t added = info.vertexCount - previous;
    level.vertices["POSITION"] = builder.add_float_accessor(vertices, slice(m.positions, previous, added, 3), TINYGLTF_TYPE_VEC3, 3, true);
    level.vertices["NORMAL"] = builder.add_float_accessor(vertices, slice(m.normals, previous, added, 3), TINYGLTF_TYPE_VEC3, 3, false);
    if (!m.texcoords.empty())
      level.vertices["TEXCOORD_0"] = builder.add_float_accessor(vertices, slice(m.texcoords, previous, added, 2), TINYGLTF_TYPE_VEC2, 2, false);
    if (!m.colors.empty())
      level.vertices["COLOR_0"] = builder.add_float_accessor(vertices, slice(m.colors, previous, added, 3), TINYGLTF_TYPE_VEC3, 3, false);

    const int indices = builder.add_buffer(prefix + ".indices.bin");
    for (std::size_t p = 0; p < info.indices.size(); ++p) {
      if (info.indices[p].empty()) continue;
      level.primitives.push_back(
          {static_cast<int>(primitive_materials[p]), builder.add_index_accessor(indices, info.indices[p], info.vertexCount)});
    }
    previous = info.vertexCount;
    out.push_back(std::move(level));
  }
  return out;
}

TriangleMesh level_mesh(const LodSet& lods, std::size_t level, const std::vector<std::uint32_t>& primitive_materials) {
  const LodLevelInfo& info = lods.levels[level];
  const TriangleMesh& m = lods.mesh;
  TriangleMesh out;
  out.positions = slice(m.positions, 0, info.vertexCount, 3);
  out.normals = slice(m.normals, 0, info.vertexCount, 3);
  if (!m.texcoords.empty()) out.texcoords = slice(m.texcoords, 0, info.vertexCount, 2);
  if (!m.colors.empty()) out.colors = slice(m.colors, 0, info.vertexCount, 3);
  for (std::size_t p = 0; p < info.indices.size(); ++p)
    if (!info.indices[p].empty()) out.primitives.push_back({primitive_materials[p], info.indices[p]});
  return out;
}

}  // namespace texmesh
