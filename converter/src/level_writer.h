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

struct LevelDataOptions {
  // Also store every level view compressed with EXT_meshopt_compression (order-preserving) in
  // "<stem>.lod<k>.{vertices,indices}.meshopt.bin"; normals become normalized bytes (KHR_mesh_quantization)
  // in both forms, positions and texture coordinates stay exact floats.
  bool meshopt = false;
};

// Adds buffers "<stem>.lod<k>.vertices.bin" and "<stem>.lod<k>.indices.bin" (k = 0 the coarsest) with
// their views and accessors; returns the extension's level records. Primitives with no triangles in a
// level are left out of it.
std::vector<Level> add_level_data(tinygltf::Model& model, const LodSet& lods, const std::vector<std::uint32_t>& primitive_materials,
                                  const std::string& stem, const LevelDataOptions& options = {});

// Rotates every level triangle (same triangle, same winding) to the corner order EXT_meshopt_compression's
// index codec reproduces, so the uncompressed files are byte-equal to what a meshopt decoder returns.
void match_meshopt_rotation(LodSet& lods);

// The fallback level as a self-contained mesh: the vertex prefix it uses and its non-empty primitives.
TriangleMesh level_mesh(const LodSet& lods, std::size_t level, const std::vector<std::uint32_t>& primitive_materials);

}  // namespace texmesh
