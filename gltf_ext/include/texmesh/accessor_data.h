// Reads accessor contents out of a loaded tinygltf model with every offset and size checked, so a
// hostile file yields an error, never an out-of-bounds read.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <span>
#include <vector>

namespace texmesh {

// The bytes of a buffer view, checked against its buffer. Throws UserError.
std::span<const std::uint8_t> buffer_view_bytes(const tinygltf::Model& model, int view);

// Every component of any accessor as the number glTF defines it: floats as stored, normalized integers
// mapped to [0, 1] or [-1, 1], other integers as whole numbers (KHR_mesh_quantization); sparse
// substitutions applied, an accessor without a buffer view read as zeros first. Throws UserError.
std::vector<float> read_accessor_values(const tinygltf::Model& model, int accessor);

// All components of a FLOAT accessor (e.g. 3 per VEC3 element), honouring byteStride. Throws UserError.
std::vector<float> read_float_accessor(const tinygltf::Model& model, int accessor);

// An UNSIGNED_BYTE/SHORT/INT scalar accessor widened to 32 bits. Throws UserError.
std::vector<std::uint32_t> read_index_accessor(const tinygltf::Model& model, int accessor);

}  // namespace texmesh
