// A level of detail of a bundle as a plain, self-contained GLB: that level's vertices and triangles with
// the core's materials and textures, nothing a standard loader would not understand.
#pragma once

#include <tiny_gltf.h>

#include <filesystem>

#include "texmesh/extension.h"

namespace texmesh {

// `bundle` was loaded from `bundle_dir` (image URIs resolve there). Images are embedded.
tinygltf::Model standalone_level(const tinygltf::Model& bundle, const std::filesystem::path& bundle_dir, std::size_t level);

}  // namespace texmesh
