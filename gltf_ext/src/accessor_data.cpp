#include "texmesh/accessor_data.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

const tinygltf::Accessor& accessor_at(const tinygltf::Model& m, int index) {
  if (index < 0 || std::size_t(index) >= m.accessors.size())
    throw UserError("accessor " + std::to_string(index) + " does not exist");
  return m.accessors[std::size_t(index)];
}

// The byte span holding `count` elements of `element_size` bytes at `stride`, starting at the accessor.
std::span<const std::uint8_t> element_bytes(const tinygltf::Model& m, const tinygltf::Accessor& a, std::size_t element_size,
                                            std::size_t& stride) {
  const auto view_bytes = buffer_view_bytes(m, a.bufferView);
  const auto& view = m.bufferViews[std::size_t(a.bufferView)];
  stride = view.byteStride ? view.byteStride : element_size;
  if (a.count == 0) return {};
  const std::uint64_t needed = std::uint64_t(a.byteOffset) + std::uint64_t(stride) * (a.count - 1) + element_size;
  if (stride < element_size || needed > view_bytes.size() || std::uint64_t(a.count) > (std::uint64_t(1) << 40))
    throw UserError("accessor's data runs past the end of its buffer view");
  return view_bytes.subspan(a.byteOffset);
}

}  // namespace

std::span<const std::uint8_t> buffer_view_bytes(const tinygltf::Model& m, int index) {
  if (index < 0 || std::size_t(index) >= m.bufferViews.size())
    throw UserError("buffer view " + std::to_string(index) + " does not exist");
  const auto& v = m.bufferViews[std::size_t(index)];
  if (v.buffer < 0 || std::size_t(v.buffer) >= m.buffers.size())
    throw UserError("buffer view " + std::to_string(index) + " names a missing buffer");
  const auto& data = m.buffers[std::size_t(v.buffer)].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
    throw UserError("buffer view " + std::to_string(index) + " runs past the end of its buffer");
  return {data.data() + v.byteOffset, v.byteLength};
}

std::vector<float> read_float_accessor(const tinygltf::Model& m, int index) {
  const auto& a = accessor_at(m, index);
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (components <= 0) throw UserError("accessor " + std::to_string(index) + " has an unknown type");
  const auto n = std::size_t(components);
  std::size_t size = 0;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: size = 4; break;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = 1; break;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = 2; break;
    default: throw UserError("accessor " + std::to_string(index) + " has no float form");
  }
  if (size != 4 && !a.normalized) throw UserError("accessor " + std::to_string(index) + " is an integer type that is not normalized");
  std::size_t stride = 0;
  const auto bytes = element_bytes(m, a, size * n, stride);
  std::vector<float> out(a.count * n);
  for (std::size_t i = 0; i < a.count; ++i)
    for (std::size_t c = 0; c < n; ++c) {
      const std::uint8_t* p = bytes.data() + i * stride + c * size;
      float& v = out[i * n + c];
      // glTF's normalized integers: c / max, clamped at -1 for the signed types.
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: std::memcpy(&v, p, 4); break;
        case TINYGLTF_COMPONENT_TYPE_BYTE: v = std::max(float(static_cast<std::int8_t>(*p)) / 127.0f, -1.0f); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = float(*p) / 255.0f; break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: v = std::max(float(static_cast<std::int16_t>(p[0] | (p[1] << 8))) / 32767.0f, -1.0f); break;
        default: v = float(std::uint16_t(p[0] | (p[1] << 8))) / 65535.0f; break;
      }
    }
  return out;
}

std::vector<std::uint32_t> read_index_accessor(const tinygltf::Model& m, int index) {
  const auto& a = accessor_at(m, index);
  std::size_t size = 0;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: size = 1; break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: size = 2; break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: size = 4; break;
    default: throw UserError("accessor " + std::to_string(index) + " is not an unsigned integer type");
  }
  if (a.type != TINYGLTF_TYPE_SCALAR) throw UserError("accessor " + std::to_string(index) + " is not SCALAR");
  std::size_t stride = 0;
  const auto bytes = element_bytes(m, a, size, stride);
  std::vector<std::uint32_t> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    const std::uint8_t* p = bytes.data() + i * stride;
    if (size == 1) out[i] = *p;
    else if (size == 2) out[i] = std::uint32_t(p[0] | (p[1] << 8));
    else std::memcpy(&out[i], p, 4);
  }
  return out;
}

}  // namespace texmesh
