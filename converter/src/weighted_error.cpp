#include "weighted_error.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "instruction_sets.h"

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

namespace {

// Sum over a row of weight * value^2, in eight float lanes (as row_error) and then double. Inlined into
// each version of the measurement below, so it is built for each instruction set.
[[gnu::always_inline]] inline double weighted_squares(const float* weight, const std::int32_t* value, std::size_t n) {
  constexpr std::size_t kLanes = 8;
  float lanes[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) {
      const float v = float(value[i + l]);
      lanes[l] += weight[i + l] * v * v;
    }
  double total = 0;
  for (; i < n; ++i) total += double(weight[i] * float(value[i]) * float(value[i]));
  for (float lane : lanes) total += double(lane);
  return total;
}

}  // namespace

RectangleError::RectangleError(const Pixels& source, const std::vector<float>& weights, int levels)
    : source_(source), texel_weights_(weights), levels_(std::max(levels, 1)) {}

void RectangleError::select(int x0, int y0, int w, int h) {
  // Sums of differences are int32: at most 255 a texel.
  if (w <= 0 || h <= 0 || double(w) * double(h) * 255.0 > 2147483647.0) throw std::invalid_argument("RectangleError: rectangle size out of range");
  x0_ = x0, y0_ = y0, w_ = w, h_ = h;
  // Levels past the first whose block covers the whole rectangle repeat that single block.
  int whole = 0;
  while ((1 << whole) < std::max(w, h)) ++whole;
  measured_ = std::min(levels_, whole + 1);
  band_ = 1 << (measured_ - 1);
  const int padded_w = (w + band_ - 1) / band_ * band_, padded_h = (h + band_ - 1) / band_ * band_;
  const std::size_t c = std::size_t(source_.channels);
  row_ = std::size_t(padded_w) * c;
  // Each level's blocks, compact (bw x bh): summed weight and texel count, from the level before.
  int bw = padded_w, bh = padded_h;
  block_weight_.assign(std::size_t(bw) * std::size_t(bh), 0.0f);
  count_.assign(block_weight_.size(), 0.0f);
  for (int y = 0; y < h; ++y) {
    const float* in = &texel_weights_[std::size_t(y0 + y) * std::size_t(source_.width) + std::size_t(x0)];
    std::copy(in, in + w, &block_weight_[std::size_t(y) * std::size_t(bw)]);
    std::fill_n(&count_[std::size_t(y) * std::size_t(bw)], w, 1.0f);
  }
  level_weights_.resize(std::size_t(measured_));
  level_factors_.resize(std::size_t(measured_));
  for (int m = 0; m < measured_; ++m) {
    if (m > 0) {
      const int nw = bw / 2, nh = bh / 2;
      next_weight_.resize(std::size_t(nw) * std::size_t(nh));
      next_count_.resize(next_weight_.size());
      for (int y = 0; y < nh; ++y)
        for (int x = 0; x < nw; ++x) {
          const std::size_t to = std::size_t(y) * std::size_t(nw) + std::size_t(x), from = std::size_t(2 * y) * std::size_t(bw) + std::size_t(2 * x),
                            below = from + std::size_t(bw);
          next_weight_[to] = (block_weight_[from] + block_weight_[from + 1]) + (block_weight_[below] + block_weight_[below + 1]);
          next_count_[to] = (count_[from] + count_[from + 1]) + (count_[below] + count_[below + 1]);
        }
      block_weight_.swap(next_weight_), count_.swap(next_count_), bw = nw, bh = nh;
    }
    // The level's term: 4^m over the channels and the levels (every level of the definition past the last
    // measured one adds its 4^m too), times each block's weight over its texel count squared (its mean
    // difference, squared). Kept apart so the float weights round only where a count is not a power of 2.
    double factor = std::ldexp(1.0, 2 * m);
    if (m == measured_ - 1)
      for (int more = measured_; more < levels_; ++more) factor += std::ldexp(1.0, 2 * more);
    level_factors_[std::size_t(m)] = factor / (double(c) * double(levels_));
    // Laid out as the sums will be: block (x, y) at texel x * 2^m of row y, zeros between.
    std::vector<float>& out = level_weights_[std::size_t(m)];
    out.assign(std::size_t(bh) * row_, 0.0f);
    const std::size_t step = std::size_t(1 << m) * c;
    for (int y = 0; y < bh; ++y)
      for (int x = 0; x < bw; ++x) {
        const float n = count_[std::size_t(y) * std::size_t(bw) + std::size_t(x)];
        if (n == 0) continue;
        const float f = float(double(block_weight_[std::size_t(y) * std::size_t(bw) + std::size_t(x)]) / (double(n) * double(n)));
        std::fill_n(&out[std::size_t(y) * row_ + std::size_t(x) * step], c, f);
      }
  }
  sums_.assign(std::size_t(2 * band_) * row_, 0);  // band_ rows of level 0, band_ / 2 of level 1, ...
}

// instruction_sets.h: an AVX2 version (about 1.6x as fast: twice the lanes) and one for any x86-64.
TEXMESH_FOR_EACH_X86_LEVEL double RectangleError::operator()(const std::uint8_t* decoded, int pitch) {
  const std::size_t c = std::size_t(source_.channels), stride = std::size_t(pitch > 0 ? pitch : w_) * c, used = std::size_t(w_) * c;
  if (w_ <= 0) throw std::logic_error("RectangleError: no rectangle selected");
  level_sums_.assign(std::size_t(measured_), 0.0);
  for (int band = 0; band * band_ < h_; ++band) {
    // Level 0: the band's differences (zero beyond the rectangle), each row weighted as it comes.
    for (int r = 0; r < band_; ++r) {
      std::int32_t* e = &sums_[std::size_t(r) * row_];
      const int y = band * band_ + r;
      if (y >= h_) {
        std::fill(e, e + row_, 0);
        continue;
      }
      const std::uint8_t* a = &source_.data[(std::size_t(y0_ + y) * std::size_t(source_.width) + std::size_t(x0_)) * c];
      const std::uint8_t* b = &decoded[std::size_t(y) * stride];
      for (std::size_t i = 0; i < used; ++i) e[i] = std::int32_t(b[i]) - std::int32_t(a[i]);
      std::fill(e + used, e + row_, 0);
      level_sums_[0] += weighted_squares(&level_weights_[0][std::size_t(y) * row_], e, used);
    }
    // Level m: each block's sums are its four blocks' of level m-1, the ones below and half a block right.
    std::int32_t* previous = sums_.data();
    for (int m = 1, rows = band_ / 2; m < measured_; ++m, rows /= 2) {
      std::int32_t* current = previous + std::size_t(2 * rows) * row_;
      const std::size_t half = std::size_t(1 << (m - 1)) * c, n = row_ - half;
      for (int j = 0; j < rows; ++j) {
        const std::int32_t* p0 = previous + std::size_t(2 * j) * row_;
        const std::int32_t* p1 = p0 + row_;
        std::int32_t* s = current + std::size_t(j) * row_;
        for (std::size_t i = 0; i < n; ++i) s[i] = (p0[i] + p0[i + half]) + (p1[i] + p1[i + half]);
        std::fill(s + n, s + row_, 0);
        level_sums_[std::size_t(m)] += weighted_squares(&level_weights_[std::size_t(m)][(std::size_t(band) * std::size_t(rows) + std::size_t(j)) * row_], s, n);
      }
      previous = current;
    }
  }
  double total = 0;
  for (std::size_t m = 0; m < level_sums_.size(); ++m) total += level_factors_[m] * level_sums_[m];
  return total;
}

double multiscale_squared_error(const std::uint8_t* decoded, const Pixels& px, const std::vector<float>& weights, int x0, int y0, int w, int h, int pitch,
                                int levels) {
  if (levels <= 1 || w <= 0 || h <= 0) return weighted_squared_error(decoded, px, weights, x0, y0, w, h, pitch);
  RectangleError error(px, weights, levels);
  error.select(x0, y0, w, h);
  return error(decoded, pitch);
}

}  // namespace texmesh
