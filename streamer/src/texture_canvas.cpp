#include "texture_canvas.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "texmesh/image_scale.h"
#include "texmesh/jpeg_codec.h"

namespace texmesh {

TextureCanvas::TextureCanvas(int width, int height, std::span<const std::uint8_t> fallback)
    : width_(width), height_(height), rgb_(std::size_t(width) * std::size_t(height) * 3, 128) {
  if (fallback.empty()) return;
  int fw = 0, fh = 0;
  std::vector<std::uint8_t> small;
  try {
    small = decode_jpeg(fallback, 3, fw, fh, std::uint64_t(width) * std::uint64_t(height));  // a fallback is never larger than its texture
  } catch (const std::exception&) {
    return;  // a broken fallback is no reason to lose the tiles
  }
  rgb_ = scale_bilinear(small, fw, fh, 3, width, height);
}

void TextureCanvas::paste(int x0, int y0, int w, int h, const std::vector<std::uint8_t>& rgb) {
  if (x0 < 0 || y0 < 0 || x0 + w > width_ || y0 + h > height_ || rgb.size() != std::size_t(w) * std::size_t(h) * 3)
    throw std::runtime_error("tile does not fit its place in the texture");
  for (int y = 0; y < h; ++y)
    std::copy_n(&rgb[std::size_t(y) * std::size_t(w) * 3], std::size_t(w) * 3, &rgb_[(std::size_t(y0 + y) * std::size_t(width_) + std::size_t(x0)) * 3]);
}

std::vector<std::uint8_t> TextureCanvas::encode_jpeg(int quality) const {
  JpegEncoder encoder;
  return encoder.encode({rgb_.data(), width_, height_, width_ * 3, 3}, quality);
}

}  // namespace texmesh
