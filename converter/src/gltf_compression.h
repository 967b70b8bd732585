// The two mesh compressions a glTF scan may arrive with, undone so the geometry reads as plain accessors:
// EXT_meshopt_compression buffer views and KHR_draco_mesh_compression primitives.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace texmesh {

// Decodes every buffer view that carries EXT_meshopt_compression into the view's own bytes (allocating a
// fallback-only buffer as needed), filters applied, so that accessors read them as usual. Views used by
// no accessor are left alone. Throws UserError naming the view on a malformed or undecodable copy.
void decode_meshopt_views(tinygltf::Model& model);

// A Draco primitive decoded: per glTF attribute name, its components per point (floats, normalized
// integers mapped as glTF maps them), and the triangle list.
struct DecodedPrimitive {
  std::map<std::string, std::vector<float>> attributes;
  std::map<std::string, int> components;
  std::size_t points = 0;
  std::vector<std::uint32_t> indices;
};

// Decodes `primitive`'s KHR_draco_mesh_compression data. Throws UserError when it is malformed.
DecodedPrimitive decode_draco_primitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive);

}  // namespace texmesh
