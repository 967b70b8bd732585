#include "core_prefix.h"

#include <cstring>
#include <stdexcept>

#include "texmesh/accessor_data.h"

namespace texmesh {
namespace {

// Bytes per element of a tightly packed float accessor, or 0 when it is not one.
std::size_t packed_float_element(const tinygltf::Model& m, const tinygltf::Accessor& a) {
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.sparse.isSparse || a.bufferView < 0) return 0;
  const std::size_t element = 4 * std::size_t(tinygltf::GetNumComponentsInType(std::uint32_t(a.type)));
  const tinygltf::BufferView& v = m.bufferViews.at(std::size_t(a.bufferView));
  return v.byteStride == 0 || std::size_t(v.byteStride) == element ? element : 0;
}

}  // namespace

std::set<int> fill_fallback_blocks_from_core(tinygltf::Model& m, const StreamingExtension& ext) {
  if (ext.mesh < 0 || std::size_t(ext.mesh) >= m.meshes.size() || m.meshes[std::size_t(ext.mesh)].primitives.empty()) return {};
  const tinygltf::Primitive& core = m.meshes[std::size_t(ext.mesh)].primitives.front();
  if (core.extensions.contains("KHR_draco_mesh_compression")) return {};
  struct Copy {
    std::size_t src_offset, dst_buffer, dst_offset, bytes;
  };
  std::vector<Copy> copies;
  std::set<int> buffers;
  std::uint32_t first = 0;
  try {
    for (std::size_t k = 0; k <= std::size_t(ext.fallbackLevel); ++k) {
      const Level& level = ext.levels[k];
      for (const auto& [name, accessor] : level.vertices) {
        const auto it = core.attributes.find(name);
        if (it == core.attributes.end()) return {};
        const tinygltf::Accessor& src = m.accessors.at(std::size_t(it->second));
        const tinygltf::Accessor& dst = m.accessors.at(std::size_t(accessor));
        const std::size_t element = packed_float_element(m, src);
        if (element == 0 || element != packed_float_element(m, dst) || dst.count != level.vertexCount - first || src.count < level.vertexCount) return {};
        const tinygltf::BufferView& sv = m.bufferViews.at(std::size_t(src.bufferView));
        const tinygltf::BufferView& dv = m.bufferViews.at(std::size_t(dst.bufferView));
        const std::size_t bytes = dst.count * element;
        const std::size_t src_offset = sv.byteOffset + src.byteOffset + first * element, dst_offset = dv.byteOffset + dst.byteOffset;
        if (src_offset + bytes > m.buffers.at(std::size_t(sv.buffer)).data.size() || dst_offset + bytes > m.buffers.at(std::size_t(dv.buffer)).data.size())
          return {};
        if (sv.buffer != 0) return {};  // the core's attributes live in the core buffer
        copies.push_back({src_offset, std::size_t(dv.buffer), dst_offset, bytes});
        buffers.insert(dv.buffer);
      }
      first = level.vertexCount;
    }
  } catch (const std::out_of_range&) {
    return {};
  }
  for (const Copy& c : copies) std::memcpy(m.buffers[c.dst_buffer].data.data() + c.dst_offset, m.buffers[0].data.data() + c.src_offset, c.bytes);
  return buffers;
}

}  // namespace texmesh
