// PNG files through libpng, for textures and previews: every PNG colour type and depth, read as 8-bit
// channels with alpha as stored (palettes and tRNS expanded, 16 bits rounded to 8), no colour management.
#pragma once

#include <filesystem>

#include "texmesh/image_io.h"

namespace texmesh {

// Reads the chunks before the image data. Throws InputError naming the file when it is not a readable PNG.
TextureImage probe_png(const std::filesystem::path& path);

// Throws InputError for a corrupt or truncated file (libpng's error in the message).
Pixels load_png(const TextureImage& image);

}  // namespace texmesh
