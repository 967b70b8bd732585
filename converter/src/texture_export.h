// Puts a scan's texture images into the bundle in a form every glTF loader reads (PNG or JPEG).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "texmesh/scan.h"

namespace texmesh {

struct ExportedImage {
  std::string fileName;  // inside the bundle folder
  std::string mimeType;  // image/png or image/jpeg
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> embedded;  // the file's bytes when it goes inside a GLB instead of beside it
};

// Writes `image` into `folder` as `stem` + extension, after a full decode proves it intact: an 8-bit JPEG
// keeps its image data byte for byte (metadata segments dropped), anything else is written as plain PNG.
ExportedImage export_texture(const TextureImage& image, const std::filesystem::path& folder, const std::string& stem);

}  // namespace texmesh
