// Texture images in and out: probing a file's header (with size limits checked before any pixel is
// allocated), decoding to 8-bit pixels (JPEG through TurboJPEG, PNG through libpng, every other format
// through OpenImageIO), and writing PNG; and their reduction.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "texmesh/reader_limits.h"

#include "texmesh/scan.h"

namespace texmesh {

struct ImageLimits {
  int maxSide = 32768;
  std::uint64_t maxPixels = kMaxTexturePixels;  // what every reader of the bundle holds
};

// 8-bit interleaved pixels, `channels` per texel (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA), rows top to bottom.
struct Pixels {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> data;
};

// Reads the header only. `referrer`/`line` name the statement that points at the file, for errors.
TextureImage probe_image(const std::filesystem::path& path, const std::string& referrer, std::uint64_t line,
                         const ImageLimits& limits = {});

// Decodes the whole image to 8 bits per channel. Throws InputError for a corrupt or truncated file.
Pixels load_pixels(const TextureImage& image);

// Writes 8-bit pixels as PNG (1 to 4 channels). Throws UserError naming the file when it cannot be written.
void write_png(const std::filesystem::path& path, const Pixels& pixels);

// A reduction so the longer side is at most `max_side` (a copy when it already is): by whole factors the
// mean of each block, by any other a cubic widened by the factor (converter/src/area_reduce.cpp).
// `progress` hears the output rows done, band by band (and may throw to stop).
Pixels resize_to_fit(const Pixels& pixels, int max_side, const std::function<void(int rows_done, int rows)>& progress = {});

}  // namespace texmesh
