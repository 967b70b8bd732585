// Reads a level of detail out of a bundle the way a streaming client assembles it: the vertex blocks of
// every level up to it, concatenated, and its own triangle indices. Everything is range-checked.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <vector>

#include "texmesh/extension.h"

namespace texmesh {

struct LevelGeometry {
  std::vector<float> positions, normals, texcoords, colors;  // the rank-ordered prefix [0, vertexCount)
  struct Part {
    int material = -1;
    std::vector<std::uint32_t> indices;
  };
  std::vector<Part> primitives;
  std::size_t vertexCount() const { return positions.size() / 3; }
};

// Throws UserError when the blocks do not add up to the level's vertexCount, an attribute is missing
// from a block, or an index reaches past the level's prefix.
LevelGeometry read_level_geometry(const tinygltf::Model& model, const StreamingExtension& ext, std::size_t level);

}  // namespace texmesh
