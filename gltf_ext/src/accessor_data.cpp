#include "texmesh/accessor_data.h"

#include <algorithm>
#include <cstring>
#include <limits>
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

namespace {

std::size_t component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

// One component as glTF defines its value: floats as stored, normalized integers c / max (clamped at -1
// for the signed types), other integers as the whole number they are.
float component_value(const std::uint8_t* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = float(static_cast<std::int8_t>(*p));
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(*p) / 255.0f : float(*p);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float v = float(static_cast<std::int16_t>(p[0] | (p[1] << 8)));
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float v = float(std::uint16_t(p[0] | (p[1] << 8)));
      return normalized ? v / 65535.0f : v;
    }
    default: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? float(double(v) / 4294967295.0) : float(v);
    }
  }
}

// An accessor's sparse substitutions, applied to `out` (components per element `n`).
void apply_sparse(const tinygltf::Model& m, const tinygltf::Accessor& a, int index, std::size_t n, std::vector<float>& out) {
  const auto& sparse = a.sparse;
  const std::string name = "accessor " + std::to_string(index);
  if (sparse.count <= 0 || std::size_t(sparse.count) > a.count) throw UserError(name + ": sparse count is outside 1.." + std::to_string(a.count));
  const std::size_t count = std::size_t(sparse.count);
  const std::size_t index_size = component_size(sparse.indices.componentType);
  if (index_size == 0 || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
      sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)
    throw UserError(name + ": sparse indices are not an unsigned integer type");
  const std::size_t value_size = component_size(a.componentType) * n;
  const auto indices = buffer_view_bytes(m, sparse.indices.bufferView);
  const auto values = buffer_view_bytes(m, sparse.values.bufferView);
  if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0 ||
      std::uint64_t(sparse.indices.byteOffset) + std::uint64_t(count) * index_size > indices.size() ||
      std::uint64_t(sparse.values.byteOffset) + std::uint64_t(count) * value_size > values.size())
    throw UserError(name + ": sparse data runs past the end of its buffer view");
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint8_t* ip = indices.data() + std::size_t(sparse.indices.byteOffset) + k * index_size;
    std::uint32_t target = 0;
    if (index_size == 1) target = *ip;
    else if (index_size == 2) target = std::uint32_t(ip[0] | (ip[1] << 8));
    else std::memcpy(&target, ip, 4);
    if (target >= a.count) throw UserError(name + ": sparse index " + std::to_string(target) + " is past its " + std::to_string(a.count) + " elements");
    const std::uint8_t* vp = values.data() + std::size_t(sparse.values.byteOffset) + k * value_size;
    for (std::size_t c = 0; c < n; ++c) out[target * n + c] = component_value(vp + c * component_size(a.componentType), a.componentType, a.normalized);
  }
}

}  // namespace

std::vector<float> read_accessor_values(const tinygltf::Model& m, int index) {
  const auto& a = accessor_at(m, index);
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (components <= 0) throw UserError("accessor " + std::to_string(index) + " has an unknown type");
  const std::size_t size = component_size(a.componentType);
  if (size == 0) throw UserError("accessor " + std::to_string(index) + " has an unknown component type");
  if (std::uint64_t(a.count) > (std::uint64_t(1) << 32) || std::uint64_t(a.count) * components * sizeof(float) > std::numeric_limits<std::size_t>::max() / 2)
    throw UserError("accessor " + std::to_string(index) + " declares more elements than a reader holds");
  const auto n = std::size_t(components);
  // Without a buffer view nothing in the file bounds the count: such an accessor (zeros, or a sparse
  // base) may hold at most 2^24 elements, far more than the morph targets and sparse edits it serves.
  if (a.bufferView < 0 && a.count > (std::size_t(1) << 24))
    throw UserError("accessor " + std::to_string(index) + " declares " + std::to_string(a.count) + " elements without a buffer view (at most 16777216)");
  std::vector<float> out(a.count * n, 0.0f);  // an accessor without a buffer view starts as zeros (spec, 3.6.2.3)
  if (a.bufferView >= 0) {
    std::size_t stride = 0;
    const auto bytes = element_bytes(m, a, size * n, stride);
    for (std::size_t i = 0; i < a.count; ++i)
      for (std::size_t c = 0; c < n; ++c) out[i * n + c] = component_value(bytes.data() + i * stride + c * size, a.componentType, a.normalized);
  }
  if (a.sparse.isSparse) apply_sparse(m, a, index, n, out);
  return out;
}

std::vector<float> read_float_accessor(const tinygltf::Model& m, int index) {
  const auto& a = accessor_at(m, index);
  if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) throw UserError("accessor " + std::to_string(index) + " has no float form");
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
    throw UserError("accessor " + std::to_string(index) + " is an integer type that is not normalized");
  if (a.bufferView < 0 && !a.sparse.isSparse) throw UserError("buffer view " + std::to_string(a.bufferView) + " does not exist");
  return read_accessor_values(m, index);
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
