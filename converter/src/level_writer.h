// Writes the levels of detail into a glTF model for the streaming extension: per level, one file with
// its new vertices (the block of the rank-ordered array it adds) and one with its triangle indices, so a
// client fetches exactly what refining needs from any static host.
#pragma once

#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/lod.h"

namespace texmesh {

// Adds buffers "<stem>.lod<k>.vertices.bin" and "<stem>.lod<k>.indices.bin" (k = 0 the coarsest) with
// their views and accessors; returns the extension's level records. Primitives with no triangles in a
// level are left out of it.
std::vector<Level> add_level_data(tinygltf::Model& model, const LodSet& lods, const std::vector<std::uint32_t>& primitive_materials,
                                  const std::string& stem);

// The fallback level as a self-contained mesh: the vertex prefix it uses and its non-empty primitives.
TriangleMesh level_mesh(const LodSet& lods, std::size_t level, const std::vector<std::uint32_t>& primitive_materials);

}  // namespace texmesh
