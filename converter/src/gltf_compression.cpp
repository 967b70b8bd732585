#include "gltf_compression.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <set>

#include "texmesh/accessor_data.h"
#include "texmesh/reader_limits.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

double number(const tinygltf::Value& object, const char* key, double otherwise) {
  return object.Has(key) && object.Get(key).IsNumber() ? object.Get(key).GetNumberAsDouble() : otherwise;
}
std::string text(const tinygltf::Value& object, const char* key, const char* otherwise) {
  return object.Has(key) && object.Get(key).IsString() ? object.Get(key).Get<std::string>() : otherwise;
}

void decode_view(tinygltf::Model& m, std::size_t index, std::uint64_t& budget) {
  tinygltf::BufferView& view = m.bufferViews[index];
  const tinygltf::Value& e = view.extensions.at("EXT_meshopt_compression");
  const std::string name = "buffer view " + std::to_string(index) + " (EXT_meshopt_compression)";
  const double buffer = number(e, "buffer", -1), offset = number(e, "byteOffset", 0), length = number(e, "byteLength", -1);
  const double stride = number(e, "byteStride", -1), count = number(e, "count", -1);
  const std::string mode = text(e, "mode", ""), filter = text(e, "filter", "NONE");
  if (buffer < 0 || buffer >= double(m.buffers.size()) || offset < 0 || length < 0 || stride <= 0 || stride > 256 || count < 0 ||
      count * stride > double(kMaxBufferBytes))
    throw UserError(name + ": a malformed extension object");
  if (view.buffer < 0 || std::size_t(view.buffer) >= m.buffers.size()) throw UserError(name + ": names a missing buffer");
  const auto n = std::size_t(count), size = std::size_t(stride);
  if (n * size != view.byteLength) throw UserError(name + ": count x byteStride is not the view's byteLength");
  const std::vector<unsigned char>& source = m.buffers[std::size_t(buffer)].data;
  if (offset + length > double(source.size())) throw UserError(name + ": its compressed bytes lie outside buffer " + std::to_string(std::size_t(buffer)));
  if (view.byteLength > budget) throw UserError(name + ": decodes to more than a reader holds");
  budget -= view.byteLength;
  std::vector<unsigned char> decoded(n * size);
  const unsigned char* packed = source.data() + std::size_t(offset);
  int rc = -1;
  if (mode == "ATTRIBUTES" && size % 4 == 0) rc = meshopt_decodeVertexBuffer(decoded.data(), n, size, packed, std::size_t(length));
  else if (mode == "TRIANGLES" && (size == 2 || size == 4) && n % 3 == 0) rc = meshopt_decodeIndexBuffer(decoded.data(), n, size, packed, std::size_t(length));
  else if (mode == "INDICES" && (size == 2 || size == 4)) rc = meshopt_decodeIndexSequence(decoded.data(), n, size, packed, std::size_t(length));
  else throw UserError(name + ": mode '" + mode + "' with byteStride " + std::to_string(size) + " is not one the extension defines");
  if (rc != 0) throw UserError(name + ": does not decode (meshopt error " + std::to_string(rc) + ")");
  if (filter == "OCTAHEDRAL" && mode == "ATTRIBUTES" && (size == 4 || size == 8)) meshopt_decodeFilterOct(decoded.data(), n, size);
  else if (filter == "QUATERNION" && mode == "ATTRIBUTES" && size == 8) meshopt_decodeFilterQuat(decoded.data(), n, size);
  else if (filter == "EXPONENTIAL" && mode == "ATTRIBUTES") meshopt_decodeFilterExp(decoded.data(), n, size);
  else if (filter != "NONE") throw UserError(name + ": filter '" + filter + "' does not apply to mode " + mode + " with byteStride " + std::to_string(size));
  // The decoded bytes take the view's place in its buffer; a fallback-only buffer arrives with no bytes.
  std::vector<unsigned char>& target = m.buffers[std::size_t(view.buffer)].data;
  if (view.byteOffset > kMaxBufferBytes) throw UserError(name + ": its byteOffset is past what a reader holds");
  if (target.size() < view.byteOffset + view.byteLength) {
    if (view.byteOffset + view.byteLength - target.size() > budget) throw UserError(name + ": decodes to more than a reader holds");
    budget -= view.byteOffset + view.byteLength - target.size();
    target.resize(view.byteOffset + view.byteLength);
  }
  std::copy(decoded.begin(), decoded.end(), target.begin() + std::ptrdiff_t(view.byteOffset));
}

}  // namespace

void decode_meshopt_views(tinygltf::Model& m) {
  std::set<int> used;
  for (const tinygltf::Accessor& a : m.accessors) {
    used.insert(a.bufferView);
    if (a.sparse.isSparse) used.insert({a.sparse.indices.bufferView, a.sparse.values.bufferView});
  }
  std::uint64_t budget = kMaxBufferBytes;
  for (std::size_t v = 0; v < m.bufferViews.size(); ++v)
    if (used.count(int(v)) && m.bufferViews[v].extensions.count("EXT_meshopt_compression")) decode_view(m, v, budget);
}

DecodedPrimitive decode_draco_primitive(const tinygltf::Model& m, const tinygltf::Primitive& p) {
  const tinygltf::Value& e = p.extensions.at("KHR_draco_mesh_compression");
  const std::string name = "KHR_draco_mesh_compression";
  const double view = number(e, "bufferView", -1);
  if (view < 0 || !e.Has("attributes") || !e.Get("attributes").IsObject()) throw UserError(name + ": a malformed extension object");
  const auto bytes = buffer_view_bytes(m, int(view));
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) throw UserError(name + ": does not decode (" + decoded.status().error_msg_string() + ")");
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  DecodedPrimitive out;
  out.points = mesh->num_points();
  out.indices.reserve(std::size_t(mesh->num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
    for (int k = 0; k < 3; ++k) out.indices.push_back(mesh->face(f)[k].value());
  const tinygltf::Value& attributes = e.Get("attributes");
  for (const std::string& key : attributes.Keys()) {
    const tinygltf::Value& id = attributes.Get(key);
    const draco::PointAttribute* attribute = id.IsNumber() ? mesh->GetAttributeByUniqueId(std::uint32_t(id.GetNumberAsInt())) : nullptr;
    if (!attribute) throw UserError(name + ": attribute " + key + " names no attribute of the compressed mesh");
    const int components = attribute->num_components();
    if (components < 1 || components > 4) throw UserError(name + ": attribute " + key + " has " + std::to_string(components) + " components");
    std::vector<float>& values = out.attributes[key];
    values.resize(out.points * std::size_t(components));
    for (draco::PointIndex i(0); i < mesh->num_points(); ++i)
      if (!attribute->ConvertValue<float>(attribute->mapped_index(i), std::int8_t(components), &values[std::size_t(i.value()) * std::size_t(components)]))
        throw UserError(name + ": attribute " + key + " does not convert to numbers");
    // The glTF accessor, not the Draco stream, says whether integers are normalized.
    const auto accessor = p.attributes.find(key);
    const bool normalized = accessor != p.attributes.end() && accessor->second >= 0 && std::size_t(accessor->second) < m.accessors.size() &&
                            m.accessors[std::size_t(accessor->second)].normalized;
    if (normalized && !attribute->normalized()) {
      const double max = attribute->data_type() == draco::DT_UINT8 ? 255.0 : attribute->data_type() == draco::DT_UINT16 ? 65535.0
                       : attribute->data_type() == draco::DT_INT8  ? 127.0 : attribute->data_type() == draco::DT_INT16 ? 32767.0 : 1.0;
      for (float& v : values) v = float(std::max(double(v) / max, -1.0));
    }
    out.components[key] = components;
  }
  return out;
}

}  // namespace texmesh
