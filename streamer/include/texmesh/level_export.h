// A level of detail of a bundle as a plain, self-contained GLB: that level's vertices and triangles with
// the core's materials and textures, nothing a standard loader would not understand.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "texmesh/extension.h"

namespace texmesh {

struct ImageBytes {
  std::vector<std::uint8_t> bytes;
  std::string mimeType;  // image/jpeg or image/png
};

// `images[i]` stands for bundle.images[i]; they are embedded in the result.
tinygltf::Model standalone_level(const tinygltf::Model& bundle, const std::vector<ImageBytes>& images, std::size_t level);

// The same for a bundle loaded from `bundle_dir`, its images read from there.
tinygltf::Model standalone_level(const tinygltf::Model& bundle, const std::filesystem::path& bundle_dir, std::size_t level);

// The MIME type glTF requires for an image file, from its first bytes; empty when neither JPEG nor PNG.
std::string image_mime_type(const std::vector<std::uint8_t>& bytes);

}  // namespace texmesh
