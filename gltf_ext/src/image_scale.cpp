#include "texmesh/image_scale.h"

#include <algorithm>

namespace texmesh {

std::vector<std::uint8_t> scale_bilinear(const std::vector<std::uint8_t>& small, int fw, int fh, int channels, int width, int height) {
  std::vector<std::uint8_t> out(std::size_t(width) * std::size_t(height) * std::size_t(channels));
  const std::size_t c = std::size_t(channels);
  for (int y = 0; y < height; ++y) {
    const double sy = std::clamp((y + 0.5) * fh / height - 0.5, 0.0, double(fh - 1));
    const int y0 = int(sy), y1 = std::min(y0 + 1, fh - 1);
    const double fy = sy - y0;
    for (int x = 0; x < width; ++x) {
      const double sx = std::clamp((x + 0.5) * fw / width - 0.5, 0.0, double(fw - 1));
      const int x0 = int(sx), x1 = std::min(x0 + 1, fw - 1);
      const double fx = sx - x0;
      for (std::size_t k = 0; k < c; ++k) {
        auto at = [&](int xx, int yy) { return double(small[(std::size_t(yy) * std::size_t(fw) + std::size_t(xx)) * c + k]); };
        const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
        out[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * c + k] = static_cast<std::uint8_t>(v + 0.5);
      }
    }
  }
  return out;
}

}  // namespace texmesh
