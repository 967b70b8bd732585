#include "texture_canvas.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "texmesh/jpeg_codec.h"

namespace texmesh {

TextureCanvas::TextureCanvas(int width, int height, std::span<const std::uint8_t> fallback)
    : width_(width), height_(height), rgb_(std::size_t(width) * std::size_t(height) * 3, 128) {
  if (fallback.empty()) return;
  int fw = 0, fh = 0;
  std::vector<std::uint8_t> small;
  try {
    small = decode_jpeg(fallback, 3, fw, fh);
  } catch (const std::exception&) {
    return;  // a broken fallback is no reason to lose the tiles
  }
  // Bilinear, texel centres aligned.
  for (int y = 0; y < height; ++y) {
    const double sy = std::clamp((y + 0.5) * fh / height - 0.5, 0.0, double(fh - 1));
    const int y0 = int(sy), y1 = std::min(y0 + 1, fh - 1);
    const double fy = sy - y0;
    for (int x = 0; x < width; ++x) {
      const double sx = std::clamp((x + 0.5) * fw / width - 0.5, 0.0, double(fw - 1));
      const int x0 = int(sx), x1 = std::min(x0 + 1, fw - 1);
      const double fx = sx - x0;
      for (int k = 0; k < 3; ++k) {
        auto at = [&](int xx, int yy) { return double(small[(std::size_t(yy) * std::size_t(fw) + std::size_t(xx)) * 3 + std::size_t(k)]); };
        const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
        rgb_[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(k)] = static_cast<std::uint8_t>(v + 0.5);
      }
    }
  }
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
