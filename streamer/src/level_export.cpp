#include "texmesh/level_export.h"

#include <fstream>
#include <stdexcept>
#include <iterator>
#include <limits>

#include "texmesh/accessor_data.h"
#include "texmesh/level_reader.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

int append_view(tinygltf::Model& m, const void* data, std::size_t bytes, int target) {
  auto& buf = m.buffers[0].data;
  buf.resize((buf.size() + 3) & ~std::size_t(3), 0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const auto* p = static_cast<const std::uint8_t*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size() - 1);
}

int append_floats(tinygltf::Model& m, const std::vector<float>& v, int type, int comps, bool bounds) {
  tinygltf::Accessor a;
  a.bufferView = append_view(m, v.data(), v.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = v.size() / std::size_t(comps);
  if (bounds) {
    a.minValues.assign(std::size_t(comps), std::numeric_limits<double>::infinity());
    a.maxValues.assign(std::size_t(comps), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < v.size(); ++i) {
      a.minValues[i % std::size_t(comps)] = std::min<double>(a.minValues[i % std::size_t(comps)], v[i]);
      a.maxValues[i % std::size_t(comps)] = std::max<double>(a.maxValues[i % std::size_t(comps)], v[i]);
    }
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size() - 1);
}

}  // namespace

std::string image_mime_type(const std::vector<std::uint8_t>& b) {
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
  if (b.size() >= 8 && b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G') return "image/png";
  return "";
}

tinygltf::Model standalone_level(const tinygltf::Model& bundle, const std::filesystem::path& bundle_dir, std::size_t level) {
  std::vector<ImageBytes> images;
  for (const tinygltf::Image& src : bundle.images) {
    ImageBytes img;
    if (src.bufferView >= 0) {
      const auto view = buffer_view_bytes(bundle, src.bufferView);
      img.bytes.assign(view.begin(), view.end());
    } else {
      std::ifstream in(bundle_dir / src.uri, std::ios::binary);
      if (!in) throw UserError((bundle_dir / src.uri).string() + ": cannot read image");
      img.bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    img.mimeType = image_mime_type(img.bytes);
    if (img.mimeType.empty()) throw UserError((bundle_dir / src.uri).string() + ": image is neither JPEG nor PNG");
    images.push_back(std::move(img));
  }
  return standalone_level(bundle, images, level);
}

tinygltf::Model standalone_level(const tinygltf::Model& bundle, const std::vector<ImageBytes>& images, std::size_t level) {
  const StreamingExtension ext = read_extension(bundle);
  const LevelGeometry g = read_level_geometry(bundle, ext, level);
  tinygltf::Model m;
  m.asset = bundle.asset;
  m.buffers.resize(1);
  m.materials = bundle.materials;
  m.samplers = bundle.samplers;
  m.textures = bundle.textures;
  if (images.size() != bundle.images.size()) throw std::logic_error("standalone_level: one ImageBytes per image");
  for (std::size_t i = 0; i < images.size(); ++i) {
    tinygltf::Image img;
    img.name = bundle.images[i].name;
    img.mimeType = images[i].mimeType;
    img.bufferView = append_view(m, images[i].bytes.data(), images[i].bytes.size(), 0);
    m.images.push_back(img);
  }
  tinygltf::Primitive shape;
  shape.mode = TINYGLTF_MODE_TRIANGLES;
  shape.attributes["POSITION"] = append_floats(m, g.positions, TINYGLTF_TYPE_VEC3, 3, true);
  if (!g.normals.empty()) shape.attributes["NORMAL"] = append_floats(m, g.normals, TINYGLTF_TYPE_VEC3, 3, false);
  if (!g.texcoords.empty()) shape.attributes["TEXCOORD_0"] = append_floats(m, g.texcoords, TINYGLTF_TYPE_VEC2, 2, false);
  if (!g.colors.empty()) shape.attributes["COLOR_0"] = append_floats(m, g.colors, TINYGLTF_TYPE_VEC3, 3, false);
  tinygltf::Mesh mesh;
  mesh.name = bundle.meshes.empty() ? "level" : bundle.meshes[0].name;
  for (const auto& part : g.primitives) {
    tinygltf::Primitive p = shape;
    tinygltf::Accessor a;
    a.bufferView = append_view(m, part.indices.data(), part.indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = part.indices.size();
    m.accessors.push_back(a);
    p.indices = static_cast<int>(m.accessors.size() - 1);
    p.material = part.material;
    mesh.primitives.push_back(p);
  }
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = mesh.name;
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  return m;
}

}  // namespace texmesh
