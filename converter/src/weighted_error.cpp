#include "weighted_error.h"

#include <algorithm>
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

namespace {

// Level 1's blocks of the rectangle: per 2x2 block (clipped at odd edges) the sums of the differences
// (per channel), of the weights and of the texels; returns level 0's error (as weighted_squared_error,
// times C) from the same pass over the texels. Whole blocks are read two rows at a time and written once;
// the texels of an odd last column or row are added after.
template <std::size_t C>
double first_level_sums(const std::uint8_t* decoded, std::size_t stride, const Pixels& px, const std::vector<float>& weights, int x0, int y0, int w, int h,
                        int bw, std::vector<std::int32_t>& diff, std::vector<float>& weight, std::vector<float>& count) {
  const std::size_t width = std::size_t(px.width);
  auto source_row = [&](int y) { return &px.data[(std::size_t(y0 + y) * width + std::size_t(x0)) * C]; };
  auto weight_row = [&](int y) { return &weights[std::size_t(y0 + y) * width + std::size_t(x0)]; };
  double level0 = 0;
  const int whole_w = w / 2, whole_h = h / 2;
  for (int by = 0; by < whole_h; ++by) {
    const std::uint8_t *a0 = source_row(2 * by), *a1 = source_row(2 * by + 1);
    const std::uint8_t *b0 = &decoded[std::size_t(2 * by) * stride], *b1 = b0 + stride;
    const float *w0 = weight_row(2 * by), *w1 = weight_row(2 * by + 1);
    std::int32_t* d = &diff[std::size_t(by) * std::size_t(bw) * C];
    float* ws = &weight[std::size_t(by) * std::size_t(bw)];
    float* n = &count[std::size_t(by) * std::size_t(bw)];
    float row_error = 0;
    for (int bx = 0; bx < whole_w; ++bx) {
      const std::size_t i = std::size_t(2 * bx) * C, x = std::size_t(2 * bx);
      int sq00 = 0, sq01 = 0, sq10 = 0, sq11 = 0;
      for (std::size_t k = 0; k < C; ++k) {
        const int e00 = int(b0[i + k]) - int(a0[i + k]), e01 = int(b0[i + C + k]) - int(a0[i + C + k]);
        const int e10 = int(b1[i + k]) - int(a1[i + k]), e11 = int(b1[i + C + k]) - int(a1[i + C + k]);
        sq00 += e00 * e00, sq01 += e01 * e01, sq10 += e10 * e10, sq11 += e11 * e11;
        d[std::size_t(bx) * C + k] = e00 + e01 + e10 + e11;
      }
      row_error += w0[x] * float(sq00) + w0[x + 1] * float(sq01) + w1[x] * float(sq10) + w1[x + 1] * float(sq11);
      ws[bx] = w0[x] + w0[x + 1] + w1[x] + w1[x + 1];
      n[bx] = 4.0f;
    }
    level0 += double(row_error);
  }
  // An odd last column (beside the whole blocks' rows) and an odd last row, texel by texel.
  auto add = [&](int x, int y) {
    const std::size_t block = std::size_t(y / 2) * std::size_t(bw) + std::size_t(x / 2), i = std::size_t(x) * C;
    const std::uint8_t* a = source_row(y);
    const std::uint8_t* b = &decoded[std::size_t(y) * stride];
    int sq = 0;
    for (std::size_t k = 0; k < C; ++k) {
      const int e = int(b[i + k]) - int(a[i + k]);
      diff[block * C + k] += e;
      sq += e * e;
    }
    const float wt = weight_row(y)[x];
    level0 += double(wt * float(sq));
    weight[block] += wt;
    count[block] += 1.0f;
  };
  if (w % 2)
    for (int y = 0; y < 2 * whole_h; ++y) add(w - 1, y);
  if (h % 2)
    for (int x = 0; x < w; ++x) add(x, h - 1);
  return level0;
}

}  // namespace

double multiscale_squared_error(const std::uint8_t* decoded, const Pixels& px, const std::vector<float>& weights, int x0, int y0, int w, int h, int pitch,
                                int levels) {
  if (levels <= 1 || w <= 0 || h <= 0) return weighted_squared_error(decoded, px, weights, x0, y0, w, h, pitch);
  const std::size_t c = std::size_t(px.channels), stride = std::size_t(pitch > 0 ? pitch : w) * c;
  int bw = (w + 1) / 2, bh = (h + 1) / 2;
  double total = 0;
  thread_local std::vector<std::int32_t> diff;
  thread_local std::vector<float> weight, count;
  diff.assign(std::size_t(bw) * std::size_t(bh) * c, 0);
  weight.assign(std::size_t(bw) * std::size_t(bh), 0.0f);
  count.assign(std::size_t(bw) * std::size_t(bh), 0.0f);
  switch (c) {
    case 1: total = first_level_sums<1>(decoded, stride, px, weights, x0, y0, w, h, bw, diff, weight, count); break;
    case 2: total = first_level_sums<2>(decoded, stride, px, weights, x0, y0, w, h, bw, diff, weight, count); break;
    case 3: total = first_level_sums<3>(decoded, stride, px, weights, x0, y0, w, h, bw, diff, weight, count); break;
    default: total = first_level_sums<4>(decoded, stride, px, weights, x0, y0, w, h, bw, diff, weight, count); break;
  }
  total /= double(c);
  for (int level = 1;; ++level) {
    // Blocks with no weight add 0: no branch for them.
    double e = 0;
    for (int y = 0; y < bh; ++y) {
      float row = 0;
      for (int x = 0; x < bw; ++x) {
        const std::size_t block = std::size_t(y) * std::size_t(bw) + std::size_t(x);
        float sq = 0;
        for (std::size_t k = 0; k < c; ++k) sq += float(diff[block * c + k]) * float(diff[block * c + k]);
        row += weight[block] * sq / (count[block] * count[block]);
      }
      e += double(row);
    }
    total += double(1 << (2 * level)) * e / double(c);
    if (level + 1 >= levels) break;
    // The next level sums 2x2 blocks of this one, in place: block `to` lies before every block a later
    // one still reads.
    const int nw = (bw + 1) / 2, nh = (bh + 1) / 2;
    for (int y = 0; y < nh; ++y)
      for (int x = 0; x < nw; ++x) {
        const std::size_t to = std::size_t(y) * std::size_t(nw) + std::size_t(x);
        if (2 * x + 1 < bw && 2 * y + 1 < bh) {  // whole: four blocks, unrolled
          const std::size_t f0 = std::size_t(2 * y) * std::size_t(bw) + std::size_t(2 * x), f1 = f0 + std::size_t(bw);
          weight[to] = weight[f0] + weight[f0 + 1] + weight[f1] + weight[f1 + 1];
          count[to] = count[f0] + count[f0 + 1] + count[f1] + count[f1 + 1];
          for (std::size_t k = 0; k < c; ++k)
            diff[to * c + k] = diff[f0 * c + k] + diff[(f0 + 1) * c + k] + diff[f1 * c + k] + diff[(f1 + 1) * c + k];
          continue;
        }
        float ws = 0, n = 0;
        std::int32_t sums[4] = {0, 0, 0, 0};
        for (int fy = 2 * y; fy < std::min(bh, 2 * y + 2); ++fy)
          for (int fx = 2 * x; fx < std::min(bw, 2 * x + 2); ++fx) {
            const std::size_t from = std::size_t(fy) * std::size_t(bw) + std::size_t(fx);
            ws += weight[from];
            n += count[from];
            for (std::size_t k = 0; k < c; ++k) sums[k] += diff[from * c + k];
          }
        weight[to] = ws;
        count[to] = n;
        for (std::size_t k = 0; k < c; ++k) diff[to * c + k] = sums[k];
      }
    bw = nw, bh = nh;
    weight.resize(std::size_t(bw) * std::size_t(bh));
    count.resize(weight.size());
    diff.resize(weight.size() * c);
  }
  return total / double(levels);
}

}  // namespace texmesh
