// Appends buffers, buffer views and accessors to a tinygltf model with the alignment rules glTF sets.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace texmesh {

class GltfBuilder {
 public:
  explicit GltfBuilder(tinygltf::Model& model) : model_(model) {}

  // A buffer written to `uri` (relative to the .gltf), or the GLB's binary chunk when uri is empty.
  int add_buffer(const std::string& uri);
  // Copies bytes to the end of `buffer`, 4-byte aligned; target is 0, ARRAY_BUFFER or ELEMENT_ARRAY_BUFFER.
  int add_view(int buffer, std::span<const std::uint8_t> bytes, int target);

  // Float attributes (VEC2/VEC3/...); min/max are written when `with_bounds` (POSITION requires them).
  int add_float_accessor(int buffer, std::span<const float> data, int type, int components, bool with_bounds);
  // Triangle indices as UNSIGNED_SHORT when every index fits, else UNSIGNED_INT.
  int add_index_accessor(int buffer, std::span<const std::uint32_t> indices, std::uint32_t vertex_count);
  // Unit vectors as normalized BYTE VEC3, one 4-byte element each (KHR_mesh_quantization's NORMAL form).
  int add_byte_normal_accessor(int buffer, std::span<const float> normals);

  // Gives `view` an EXT_meshopt_compression form in `buffer` (its uncompressed data stays the fallback):
  // vertex views as ATTRIBUTES of their element size, index views as TRIANGLES.
  void compress_view_meshopt(int view, int buffer, int accessor);

  tinygltf::Model& model() { return model_; }

 private:
  tinygltf::Model& model_;
};

}  // namespace texmesh
