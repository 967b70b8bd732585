#include "texmesh/meshopt_copy.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <vector>

#include "texmesh/accessor_data.h"
#include "texmesh/user_error.h"

namespace texmesh {

std::string meshopt_copy_problem(const tinygltf::Model& m, std::size_t view) {
  const tinygltf::BufferView& v = m.bufferViews.at(view);
  const auto it = v.extensions.find("EXT_meshopt_compression");
  if (it == v.extensions.end()) return {};
  const tinygltf::Value& e = it->second;
  auto number = [&](const char* key) { return e.Has(key) && e.Get(key).IsNumber() ? e.Get(key).GetNumberAsDouble() : -1.0; };
  const double buffer = number("buffer"), offset = number("byteOffset") < 0 ? 0 : number("byteOffset"), length = number("byteLength");
  const double stride = number("byteStride"), count = number("count");
  const std::string mode = e.Has("mode") && e.Get("mode").IsString() ? e.Get("mode").Get<std::string>() : "";
  if (buffer < 0 || buffer >= double(m.buffers.size()) || length < 0 || stride <= 0 || count < 0) return "a malformed EXT_meshopt_compression object";
  const std::vector<unsigned char>& source = m.buffers[std::size_t(buffer)].data;
  if (offset + length > double(source.size())) return "its compressed bytes lie outside buffer " + std::to_string(std::size_t(buffer));
  const std::size_t n = std::size_t(count), size = std::size_t(stride);
  if (double(n) * double(size) != double(v.byteLength)) return "count x byteStride is not the view's byteLength";
  std::vector<unsigned char> decoded(n * size);
  const unsigned char* packed = source.data() + std::size_t(offset);
  int rc = -1;
  if (mode == "ATTRIBUTES" && size % 4 == 0 && size <= 256) rc = meshopt_decodeVertexBuffer(decoded.data(), n, size, packed, std::size_t(length));
  else if (mode == "TRIANGLES" && (size == 2 || size == 4) && n % 3 == 0) rc = meshopt_decodeIndexBuffer(decoded.data(), n, size, packed, std::size_t(length));
  else return "mode '" + mode + "' with byteStride " + std::to_string(size) + " is not one the levels use";
  if (rc != 0) return "the compressed copy does not decode (meshopt error " + std::to_string(rc) + ")";
  std::span<const unsigned char> plain;
  try {
    plain = buffer_view_bytes(m, int(view));
  } catch (const UserError& err) {
    return err.what();
  }
  if (plain.size() != decoded.size() || !std::equal(decoded.begin(), decoded.end(), plain.begin()))
    return "the compressed copy decodes to other bytes than the view's";
  return {};
}

}  // namespace texmesh
