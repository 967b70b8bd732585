#include "weighted_error.h"

#include <cstddef>
#include <cstdint>

namespace texmesh {
namespace {

template <std::size_t C>
int texel_error(const std::uint8_t* a, const std::uint8_t* b) {
  int e = 0;
  for (std::size_t k = 0; k < C; ++k) {
    const int d = int(a[k]) - int(b[k]);
    e += d * d;
  }
  return e;
}

// One row: eight running sums side by side (one float sum would be a chain of dependent adds, and the
// compiler may not reorder float additions itself), then added up in double. A row of a tile is at most
// a few thousand texels, well within float's precision.
template <std::size_t C>
double row_error(const std::uint8_t* a, const std::uint8_t* b, const float* weight, std::size_t w) {
  constexpr std::size_t kLanes = 8;
  float lanes[kLanes] = {};
  std::size_t x = 0;
  for (; x + kLanes <= w; x += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lanes[l] += weight[x + l] * float(texel_error<C>(a + (x + l) * C, b + (x + l) * C));
  double total = 0;
  for (; x < w; ++x) total += double(weight[x] * float(texel_error<C>(a + x * C, b + x * C)));
  for (float lane : lanes) total += double(lane);
  return total;
}

}  // namespace

// Pixels have 1 to 4 channels (image_io.h).
double weighted_squared_error(const std::uint8_t* decoded, const Pixels& px, const std::vector<float>& weights, int x0, int y0, int w, int h, int pitch) {
  const std::size_t c = std::size_t(px.channels), stride = std::size_t(pitch > 0 ? pitch : w) * c;
  double total = 0;
  for (int y = 0; y < h; ++y) {
    const std::size_t row = std::size_t(y0 + y) * std::size_t(px.width) + std::size_t(x0);
    const std::uint8_t* a = &px.data[row * c];
    const std::uint8_t* b = &decoded[std::size_t(y) * stride];
    const float* weight = &weights[row];
    switch (c) {
      case 1: total += row_error<1>(a, b, weight, std::size_t(w)); break;
      case 2: total += row_error<2>(a, b, weight, std::size_t(w)); break;
      case 3: total += row_error<3>(a, b, weight, std::size_t(w)); break;
      default: total += row_error<4>(a, b, weight, std::size_t(w)); break;
    }
  }
  return total / double(c);
}

}  // namespace texmesh
