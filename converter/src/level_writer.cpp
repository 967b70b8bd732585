#include "level_writer.h"

#include "gltf_builder.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <stdexcept>

namespace texmesh {
namespace {

std::vector<float> slice(const std::vector<float>& v, std::size_t first, std::size_t count, std::size_t k) {
  return {v.begin() + std::ptrdiff_t(first * k), v.begin() + std::ptrdiff_t((first + count) * k)};
}

}  // namespace

std::vector<Level> add_level_data(tinygltf::Model& model, const LodSet& lods, const std::vector<std::uint32_t>& primitive_materials,
                                  const std::string& stem, const LevelDataOptions& options) {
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
    const int packed_vertices = options.meshopt ? builder.add_buffer(prefix + ".vertices.meshopt.bin") : -1;
    auto compress = [&](int accessor, int packed) {
      if (packed >= 0) builder.compress_view_meshopt(model.accessors[std::size_t(accessor)].bufferView, packed, accessor);
      return accessor;
    };
    const std::size_t added = info.vertexCount - previous;
    level.vertices["POSITION"] =
        compress(builder.add_float_accessor(vertices, slice(m.positions, previous, added, 3), TINYGLTF_TYPE_VEC3, 3, true), packed_vertices);
    level.vertices["NORMAL"] = compress(options.meshopt ? builder.add_byte_normal_accessor(vertices, slice(m.normals, previous, added, 3))
                                                        : builder.add_float_accessor(vertices, slice(m.normals, previous, added, 3), TINYGLTF_TYPE_VEC3, 3, false),
                                        packed_vertices);
    if (!m.texcoords.empty())
      level.vertices["TEXCOORD_0"] =
          compress(builder.add_float_accessor(vertices, slice(m.texcoords, previous, added, 2), TINYGLTF_TYPE_VEC2, 2, false), packed_vertices);
    if (!m.colors.empty())
      level.vertices["COLOR_0"] =
          compress(builder.add_float_accessor(vertices, slice(m.colors, previous, added, 3), TINYGLTF_TYPE_VEC3, 3, false), packed_vertices);

    const int indices = builder.add_buffer(prefix + ".indices.bin");
    const int packed_indices = options.meshopt ? builder.add_buffer(prefix + ".indices.meshopt.bin") : -1;
    for (std::size_t p = 0; p < info.indices.size(); ++p) {
      if (info.indices[p].empty()) continue;
      level.primitives.push_back({static_cast<int>(primitive_materials[p]),
                                  compress(builder.add_index_accessor(indices, info.indices[p], info.vertexCount), packed_indices)});
    }
    previous = info.vertexCount;
    out.push_back(std::move(level));
  }
  // Only EXT_meshopt_compression is listed: the byte normals use KHR_mesh_quantization's NORMAL form, but
  // no mesh primitive reads them, and that extension may not be listed as optional.
  if (options.meshopt &&
      std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), "EXT_meshopt_compression") == model.extensionsUsed.end())
    model.extensionsUsed.push_back("EXT_meshopt_compression");
  return out;
}

void match_meshopt_rotation(LodSet& lods) {
  std::vector<unsigned char> encoded;
  for (LodLevelInfo& level : lods.levels)
    for (auto& indices : level.indices) {
      if (indices.empty()) continue;
      encoded.resize(meshopt_encodeIndexBufferBound(indices.size(), level.vertexCount));
      encoded.resize(meshopt_encodeIndexBuffer(encoded.data(), encoded.size(), indices.data(), indices.size()));
      std::vector<std::uint32_t> decoded(indices.size());
      if (meshopt_decodeIndexBuffer(decoded.data(), decoded.size(), encoded.data(), encoded.size()) != 0)
        throw std::runtime_error("meshopt index codec does not round-trip");
      indices.swap(decoded);
    }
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
