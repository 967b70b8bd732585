// The image formats the converter does not read itself (converter/src/other_image_formats.h) need
// OpenImageIO and its ~250 shared libraries, 0.3 s of dynamic loading that a scan with JPEG or PNG
// textures never needs. In the CLI they live in a module of their own, which the converter module loads
// on the first such texture.
#pragma once

#include "../converter/src/other_image_formats.h"

namespace texmesh::cli {

struct OtherImageFunctions {
  TextureImage (*probe)(const std::filesystem::path&);
  Pixels (*load)(const TextureImage&);
};

}  // namespace texmesh::cli

// The module's one exported symbol: a pointer to its OtherImageFunctions.
extern "C" void* texmesh_other_image_functions();
