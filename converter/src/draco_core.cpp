#include "draco_core.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <limits>

#include "gltf_builder.h"

namespace texmesh {
namespace {

int add_draco_attribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, int components, const std::vector<float>& values,
                        const std::vector<std::uint32_t>& vertices) {
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, static_cast<std::uint8_t>(components), draco::DT_FLOAT32, false, sizeof(float) * std::size_t(components), 0);
  const int id = mesh.AddAttribute(ga, true, static_cast<std::uint32_t>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    mesh.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)),
                                          &values[std::size_t(vertices[i]) * std::size_t(components)]);
  return id;
}

// An accessor with no buffer view: the Draco extension supplies the data.
int add_bare_accessor(tinygltf::Model& m, int component, int type, std::size_t count) {
  tinygltf::Accessor a;
  a.componentType = component;
  a.type = type;
  a.count = count;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size() - 1);
}

}  // namespace

void add_draco_primitives(tinygltf::Model& model, int buffer, const TriangleMesh& mesh, tinygltf::Mesh& out_mesh, const DracoOptions& options) {
  GltfBuilder builder(model);
  for (const Primitive& p : mesh.primitives) {
    // Each primitive gets its own point set: the vertices it uses, in first-use order.
    std::vector<std::uint32_t> vertices, local(mesh.vertexCount(), std::numeric_limits<std::uint32_t>::max());
    for (std::uint32_t v : p.indices)
      if (local[v] == std::numeric_limits<std::uint32_t>::max()) {
        local[v] = static_cast<std::uint32_t>(vertices.size());
        vertices.push_back(v);
      }
    draco::Mesh dm;
    dm.set_num_points(static_cast<std::uint32_t>(vertices.size()));
    std::map<std::string, int> ids;
    ids["POSITION"] = add_draco_attribute(dm, draco::GeometryAttribute::POSITION, 3, mesh.positions, vertices);
    ids["NORMAL"] = add_draco_attribute(dm, draco::GeometryAttribute::NORMAL, 3, mesh.normals, vertices);
    if (!mesh.texcoords.empty()) ids["TEXCOORD_0"] = add_draco_attribute(dm, draco::GeometryAttribute::TEX_COORD, 2, mesh.texcoords, vertices);
    if (!mesh.colors.empty()) ids["COLOR_0"] = add_draco_attribute(dm, draco::GeometryAttribute::COLOR, 3, mesh.colors, vertices);
    for (std::size_t i = 0; i < p.indices.size(); i += 3)
      dm.AddFace({draco::PointIndex(local[p.indices[i]]), draco::PointIndex(local[p.indices[i + 1]]), draco::PointIndex(local[p.indices[i + 2]])});

    draco::Encoder encoder;
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, options.positionBits);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, options.normalBits);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, options.texcoordBits);
    encoder.SetAttributeQuantization(draco::GeometryAttribute::COLOR, 8);
    draco::EncoderBuffer encoded;
    const draco::Status status = encoder.EncodeMeshToBuffer(dm, &encoded);
    if (!status.ok()) throw std::runtime_error("Draco encoding failed: " + status.error_msg_string());
    const int view = builder.add_view(buffer, {reinterpret_cast<const std::uint8_t*>(encoded.data()), encoded.size()}, 0);
    // The accessors must describe what a decoder will produce, and the encoder may add points (it splits
    // non-manifold vertices): decode once and take counts and bounds from the result.
    draco::DecoderBuffer check;
    check.Init(encoded.data(), encoded.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&check);
    if (!decoded.ok()) throw std::runtime_error("Draco output does not decode: " + decoded.status().error_msg_string());
    const draco::Mesh& result = *decoded.value();
    const std::size_t points = result.num_points();
    if (result.num_faces() * 3 != p.indices.size()) throw std::runtime_error("Draco changed the triangle count");

    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = static_cast<int>(p.material);
    const int position = add_bare_accessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, points);
    auto& pa = model.accessors[std::size_t(position)];
    pa.minValues.assign(3, std::numeric_limits<double>::infinity());
    pa.maxValues.assign(3, -std::numeric_limits<double>::infinity());
    const draco::PointAttribute* decoded_positions = result.GetNamedAttribute(draco::GeometryAttribute::POSITION);
    for (draco::PointIndex i(0); i < result.num_points(); ++i) {
      float q[3];
      decoded_positions->GetMappedValue(i, q);
      for (std::size_t k = 0; k < 3; ++k) {
        pa.minValues[k] = std::min<double>(pa.minValues[k], q[k]);
        pa.maxValues[k] = std::max<double>(pa.maxValues[k], q[k]);
      }
    }
    prim.attributes["POSITION"] = position;
    prim.attributes["NORMAL"] = add_bare_accessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, points);
    if (ids.count("TEXCOORD_0")) prim.attributes["TEXCOORD_0"] = add_bare_accessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, points);
    if (ids.count("COLOR_0")) prim.attributes["COLOR_0"] = add_bare_accessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, points);
    prim.indices = add_bare_accessor(model, points <= 0xFFFF ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                     TINYGLTF_TYPE_SCALAR, p.indices.size());
    tinygltf::Value::Object attributes;
    for (const auto& [name, id] : ids) attributes[name] = tinygltf::Value(static_cast<int>(dm.attribute(id)->unique_id()));
    prim.extensions["KHR_draco_mesh_compression"] =
        tinygltf::Value(tinygltf::Value::Object{{"bufferView", tinygltf::Value(view)}, {"attributes", tinygltf::Value(std::move(attributes))}});
    out_mesh.primitives.push_back(std::move(prim));
  }
  for (auto* list : {&model.extensionsUsed, &model.extensionsRequired})
    if (std::find(list->begin(), list->end(), "KHR_draco_mesh_compression") == list->end()) list->push_back("KHR_draco_mesh_compression");
}

}  // namespace texmesh
