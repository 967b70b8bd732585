#include "texmesh/image_scale.h"

#include <algorithm>

namespace texmesh {
namespace {

// Where output texel i of n samples a source of m texels: the two neighbours and the second's weight.
struct Tap {
  int lo = 0, hi = 0;
  double f = 0;
};
Tap tap(int i, int m, int n) {
  const double s = std::clamp((i + 0.5) * m / n - 0.5, 0.0, double(m - 1));
  Tap t;
  t.lo = int(s);
  t.hi = std::min(t.lo + 1, m - 1);
  t.f = s - t.lo;
  return t;
}

}  // namespace

std::vector<std::uint8_t> scale_bilinear(const std::vector<std::uint8_t>& small, int fw, int fh, int channels, int width, int height) {
  return scale_bilinear_rect(small, fw, fh, channels, width, height, 0, 0, width, height);
}

std::vector<std::uint8_t> scale_bilinear_rect(const std::vector<std::uint8_t>& small, int fw, int fh, int channels, int width, int height, int x0, int y0,
                                              int w, int h) {
  std::vector<std::uint8_t> out(std::size_t(w) * std::size_t(h) * std::size_t(channels));
  const std::size_t c = std::size_t(channels);
  std::vector<Tap> columns(std::size_t(std::max(w, 0)));
  for (int x = 0; x < w; ++x) columns[std::size_t(x)] = tap(x0 + x, fw, width);
  for (int y = 0; y < h; ++y) {
    const Tap row = tap(y0 + y, fh, height);
    const std::uint8_t* above = &small[std::size_t(row.lo) * std::size_t(fw) * c];
    const std::uint8_t* below = &small[std::size_t(row.hi) * std::size_t(fw) * c];
    std::uint8_t* o = &out[std::size_t(y) * std::size_t(w) * c];
    for (int x = 0; x < w; ++x) {
      const Tap& col = columns[std::size_t(x)];
      const std::size_t l = std::size_t(col.lo) * c, r = std::size_t(col.hi) * c;
      for (std::size_t k = 0; k < c; ++k) {
        const double v = (1 - row.f) * ((1 - col.f) * above[l + k] + col.f * above[r + k]) + row.f * ((1 - col.f) * below[l + k] + col.f * below[r + k]);
        o[std::size_t(x) * c + k] = static_cast<std::uint8_t>(v + 0.5);
      }
    }
  }
  return out;
}

}  // namespace texmesh
