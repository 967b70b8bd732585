#include "core_model.h"

#include "draco_core.h"
#include "gltf_builder.h"

namespace texmesh {

tinygltf::Model build_core_model(const Scan& scan, const TriangleMesh& mesh, const std::vector<ExportedImage>& images,
                                 const CoreModelOptions& options) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  GltfBuilder builder(model);
  const int buffer = builder.add_buffer(options.binUri);

  tinygltf::Mesh out_mesh;
  out_mesh.name = scan.name;
  if (options.draco) {
    add_draco_primitives(model, buffer, mesh, out_mesh);
  } else {
    tinygltf::Primitive shape;
    shape.mode = TINYGLTF_MODE_TRIANGLES;
    shape.attributes["POSITION"] = builder.add_float_accessor(buffer, mesh.positions, TINYGLTF_TYPE_VEC3, 3, true);
    shape.attributes["NORMAL"] = builder.add_float_accessor(buffer, mesh.normals, TINYGLTF_TYPE_VEC3, 3, false);
    if (!mesh.texcoords.empty())
      shape.attributes["TEXCOORD_0"] = builder.add_float_accessor(buffer, mesh.texcoords, TINYGLTF_TYPE_VEC2, 2, false);
    if (!mesh.colors.empty())
      shape.attributes["COLOR_0"] = builder.add_float_accessor(buffer, mesh.colors, TINYGLTF_TYPE_VEC3, 3, false);
    const auto vertex_count = static_cast<std::uint32_t>(mesh.vertexCount());
    for (const Primitive& p : mesh.primitives) {
      tinygltf::Primitive prim = shape;  // every primitive shares the vertex attributes
      prim.indices = builder.add_index_accessor(buffer, p.indices, vertex_count);
      prim.material = static_cast<int>(p.material);
      out_mesh.primitives.push_back(std::move(prim));
    }
  }
  model.meshes.push_back(std::move(out_mesh));

  if (!images.empty()) {
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
    sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
    model.samplers.push_back(sampler);
  }
  for (const ExportedImage& img : images) {
    tinygltf::Image image;
    image.name = img.fileName;
    if (img.embedded.empty()) {
      image.uri = img.fileName;
    } else {
      image.bufferView = builder.add_view(buffer, img.embedded, 0);
      image.mimeType = img.mimeType;
    }
    model.images.push_back(std::move(image));
    tinygltf::Texture texture;
    texture.sampler = 0;
    texture.source = static_cast<int>(model.images.size() - 1);
    model.textures.push_back(texture);
  }

  // Map images follow the base colour textures; without them (maps not asked for) the maps are left out.
  const bool with_maps = images.size() == scan.textures.size() + scan.mapImages.size();
  auto map_texture = [&](int map) { return map >= 0 && with_maps ? int(scan.textures.size()) + map : -1; };
  for (const Material& m : scan.materials) {
    tinygltf::Material mat;
    mat.name = m.name;
    mat.pbrMetallicRoughness.baseColorFactor.assign(m.baseColorFactor.begin(), m.baseColorFactor.end());
    mat.pbrMetallicRoughness.baseColorTexture.index = m.baseColorTexture;
    mat.pbrMetallicRoughness.metallicFactor = m.metallicFactor;
    mat.pbrMetallicRoughness.roughnessFactor = m.roughnessFactor;
    if (m.emissiveFactor != std::array<float, 3>{0.0f, 0.0f, 0.0f}) mat.emissiveFactor.assign(m.emissiveFactor.begin(), m.emissiveFactor.end());
    mat.pbrMetallicRoughness.metallicRoughnessTexture.index = map_texture(m.metallicRoughnessTexture);
    mat.emissiveTexture.index = map_texture(m.emissiveTexture);
    mat.normalTexture.index = map_texture(m.normalTexture);
    if (mat.normalTexture.index >= 0) mat.normalTexture.scale = m.normalScale;
    mat.occlusionTexture.index = map_texture(m.occlusionTexture);
    if (mat.occlusionTexture.index >= 0) mat.occlusionTexture.strength = m.occlusionStrength;
    mat.doubleSided = options.doubleSided;
    if (m.baseColorFactor[3] < 1.0f) mat.alphaMode = "BLEND";
    model.materials.push_back(std::move(mat));
  }

  tinygltf::Node node;
  node.name = scan.name;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return model;
}

}  // namespace texmesh
