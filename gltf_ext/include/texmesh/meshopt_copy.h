// EXT_meshopt_compression copies of buffer views: a level's view may carry a compressed form, which must
// decode to the view's own bytes, byte for byte and in order (spec, Levels, EXT_meshopt_compression).
#pragma once

#include <cstddef>
#include <string>

#include <tiny_gltf.h>

namespace texmesh {

// Empty when buffer view `view` has no compressed copy or its copy decodes to exactly the view's bytes;
// else why not (a range outside its buffer, a decoder error, other bytes).
std::string meshopt_copy_problem(const tinygltf::Model& model, std::size_t view);

}  // namespace texmesh
