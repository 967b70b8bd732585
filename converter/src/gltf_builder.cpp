#include "gltf_builder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <meshoptimizer.h>

namespace texmesh {

int GltfBuilder::add_buffer(const std::string& uri) {
  tinygltf::Buffer buffer;
  buffer.uri = uri;
  model_.buffers.push_back(std::move(buffer));
  return static_cast<int>(model_.buffers.size() - 1);
}

int GltfBuilder::add_view(int buffer, std::span<const std::uint8_t> bytes, int target) {
  auto& data = model_.buffers[static_cast<std::size_t>(buffer)].data;
  data.resize((data.size() + 3) & ~std::size_t(3), 0);  // accessors need component-size alignment; 4 covers all
  tinygltf::BufferView view;
  view.buffer = buffer;
  view.byteOffset = data.size();
  view.byteLength = bytes.size();
  view.target = target;
  data.insert(data.end(), bytes.begin(), bytes.end());
  model_.bufferViews.push_back(std::move(view));
  return static_cast<int>(model_.bufferViews.size() - 1);
}

int GltfBuilder::add_float_accessor(int buffer, std::span<const float> data, int type, int components, bool with_bounds) {
  const auto bytes = std::as_bytes(data);
  const int view = add_view(buffer, {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, TINYGLTF_TARGET_ARRAY_BUFFER);
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = data.size() / std::size_t(components);
  if (with_bounds) {
    a.minValues.assign(std::size_t(components), std::numeric_limits<double>::infinity());
    a.maxValues.assign(std::size_t(components), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < data.size(); ++i) {
      const std::size_t c = i % std::size_t(components);
      a.minValues[c] = std::min<double>(a.minValues[c], data[i]);
      a.maxValues[c] = std::max<double>(a.maxValues[c], data[i]);
    }
  }
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

int GltfBuilder::add_index_accessor(int buffer, std::span<const std::uint32_t> indices, std::uint32_t vertex_count) {
  tinygltf::Accessor a;
  a.count = indices.size();
  a.type = TINYGLTF_TYPE_SCALAR;
  if (vertex_count <= 0xFFFFu) {  // 65535 itself is the primitive-restart value, so 65535 vertices (0..65534) is the limit
    std::vector<std::uint16_t> narrow(indices.begin(), indices.end());
    a.bufferView = add_view(buffer, {reinterpret_cast<const std::uint8_t*>(narrow.data()), narrow.size() * 2},
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  } else {
    a.bufferView = add_view(buffer, {reinterpret_cast<const std::uint8_t*>(indices.data()), indices.size() * 4},
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  }
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

}  // namespace texmesh

namespace texmesh {

int GltfBuilder::add_byte_normal_accessor(int buffer, std::span<const float> normals) {
  std::vector<std::int8_t> packed(normals.size() / 3 * 4, 0);
  for (std::size_t v = 0; v < normals.size() / 3; ++v)
    for (std::size_t k = 0; k < 3; ++k)
      packed[4 * v + k] = static_cast<std::int8_t>(std::lround(std::clamp(normals[3 * v + k], -1.0f, 1.0f) * 127.0f));
  const int view = add_view(buffer, {reinterpret_cast<const std::uint8_t*>(packed.data()), packed.size()}, TINYGLTF_TARGET_ARRAY_BUFFER);
  model_.bufferViews[std::size_t(view)].byteStride = 4;
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = TINYGLTF_COMPONENT_TYPE_BYTE;
  a.normalized = true;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = normals.size() / 3;
  model_.accessors.push_back(std::move(a));
  return static_cast<int>(model_.accessors.size() - 1);
}

void GltfBuilder::compress_view_meshopt(int view_index, int buffer, int accessor_index) {
  tinygltf::BufferView& view = model_.bufferViews[std::size_t(view_index)];
  const tinygltf::Accessor& accessor = model_.accessors[std::size_t(accessor_index)];
  const auto& source = model_.buffers[std::size_t(view.buffer)].data;
  const std::uint8_t* data = source.data() + view.byteOffset;
  std::vector<std::uint8_t> encoded;
  std::string mode;
  std::size_t stride = 0;
  if (view.target == TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER) {
    stride = accessor.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2 : 4;
    std::vector<std::uint32_t> indices(accessor.count);
    for (std::size_t i = 0; i < accessor.count; ++i) {
      if (stride == 2) indices[i] = std::uint32_t(data[2 * i] | (data[2 * i + 1] << 8));
      else std::memcpy(&indices[i], data + 4 * i, 4);
    }
    encoded.resize(meshopt_encodeIndexBufferBound(indices.size(), accessor.count));
    encoded.resize(meshopt_encodeIndexBuffer(encoded.data(), encoded.size(), indices.data(), indices.size()));
    mode = "TRIANGLES";
  } else {
    stride = view.byteStride ? view.byteStride : view.byteLength / accessor.count;
    encoded.resize(meshopt_encodeVertexBufferBound(accessor.count, stride));
    encoded.resize(meshopt_encodeVertexBuffer(encoded.data(), encoded.size(), data, accessor.count, stride));
    mode = "ATTRIBUTES";
    view.byteStride = stride;  // EXT_meshopt_compression: a vertex view states its stride
  }
  auto& out = model_.buffers[std::size_t(buffer)].data;
  out.resize((out.size() + 3) & ~std::size_t(3), 0);
  tinygltf::Value::Object ext;
  ext["buffer"] = tinygltf::Value(buffer);
  ext["byteOffset"] = tinygltf::Value(static_cast<int>(out.size()));
  ext["byteLength"] = tinygltf::Value(static_cast<int>(encoded.size()));
  ext["byteStride"] = tinygltf::Value(static_cast<int>(stride));
  ext["count"] = tinygltf::Value(static_cast<int>(accessor.count));
  ext["mode"] = tinygltf::Value(mode);
  out.insert(out.end(), encoded.begin(), encoded.end());
  view.extensions["EXT_meshopt_compression"] = tinygltf::Value(std::move(ext));
}

}  // namespace texmesh
