// The texture formats the converter does not read itself. JPEG (TurboJPEG) and PNG (libpng) it reads
// directly (image_io.cpp); TIFF, EXR, BMP, TGA, WebP, CMYK JPEG and the rest go to OpenImageIO.
// OpenImageIO brings ~250 shared libraries, 0.3 s of dynamic loading, so the library links one of two
// definitions of these functions: other_images_oiio.cpp (OpenImageIO linked in: texmesh::converter) or
// cli/images_loader.cpp (OpenImageIO in a module loaded on the first such texture: the CLI).
#pragma once

#include <filesystem>

#include "texmesh/image_io.h"

namespace texmesh {

// The header only: size, channels, bits, format name. Throws InputError naming the file when the format
// is unknown or the header unreadable. The caller checks the limits.
TextureImage probe_other_image(const std::filesystem::path& path);

// The pixels at 8 bits per channel, alpha as stored. Throws InputError for a corrupt or truncated file.
Pixels load_other_image(const TextureImage& image);

}  // namespace texmesh
