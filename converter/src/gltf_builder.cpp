#include "gltf_builder.h"

#include <algorithm>
#include <cstring>
#include <limits>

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
