// A reduction by a fractional factor: separable cubic convolution (Keys, a = -0.75), the kernel widened by
// the factor so it low-passes before it samples. Within 0.2 dB of OpenImageIO's Lanczos-3 on the shared
// textures as the client shows them, with 4 taps per axis and factor where Lanczos-3 takes 6 (issue 14,
// item 3; the box this replaces lost up to 3.8 dB at factors near 1).
//
// Fixed point throughout, every inner loop over contiguous memory (converter/src/cubic_passes.h): each
// of a strip of kStrip output rows is filtered down the source rows, spread by column pairs into the
// strip, and the strip filtered across.
#include "cubic_reduce.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "cubic_passes.h"

namespace texmesh {
namespace {

using cubic::kWeightBits;

double keys_cubic(double x) {
  constexpr double a = -0.75;
  x = std::fabs(x);
  if (x < 1) return ((a + 2) * x - (a + 3)) * x * x + 1;
  if (x < 2) return ((a * x - 5 * a) * x + 8 * a) * x - 4 * a;
  return 0;
}

// Along one axis: output j is the sum over t < count of weights[j * count + t] times source first[j] + t.
struct Taps {
  int count = 0;
  std::vector<int> first;
  std::vector<std::int16_t> weights;
};

// The weights two taps at a time (cubic::weight_pair), as the across pass takes them.
std::vector<std::int32_t> weight_pairs(const Taps& taps) {
  std::vector<std::int32_t> pairs(taps.weights.size() / 2);
  for (std::size_t p = 0; p < pairs.size(); ++p) pairs[p] = cubic::weight_pair(taps.weights[2 * p], taps.weights[2 * p + 1]);
  return pairs;
}

// Rounded half away from zero, as std::lround, without its call into the maths library (10,000 of them
// for a 1000 x 1000 output took 4% of the reduction).
std::int16_t nearest(double weight) {
  return std::int16_t(weight < 0 ? -int(0.5 - weight) : int(weight + 0.5));
}

// Texels beyond the edge are the edge texel repeated, so their weight is folded into it. Every output has
// the same number of taps (zeros where its window is narrower), which keeps the inner loops fixed; with
// `align` 2 each window starts at an even texel and has an even count (the across pass takes column
// pairs), reaching at most one texel past an odd source's end, with weight zero.
Taps cubic_taps(int source, int target, int align) {
  const double ratio = double(source) / double(target), widen = std::max(ratio, 1.0), support = 2 * widen, narrow = 1 / widen;
  // Each output's weights before rounding, over the texels from its window's first on.
  const int reach = int(std::ceil(2 * support)) + 3;
  std::vector<double> raw(std::size_t(target) * std::size_t(reach), 0.0), sums(std::size_t(target), 0.0);
  std::vector<int> first(std::size_t(target), source), last(std::size_t(target), -1);
  Taps taps;
  for (int j = 0; j < target; ++j) {
    const double centre = (j + 0.5) * ratio;
    const int from = int(std::floor(centre - support)), base = std::clamp(from, 0, source - 1);
    double* w = &raw[std::size_t(j) * std::size_t(reach)];
    int window_first = source, window_last = -1;
    double sum = 0;
    for (int i = from; i <= int(std::ceil(centre + support)); ++i) {
      const double k = keys_cubic((i + 0.5 - centre) * narrow);
      if (k == 0) continue;
      const int at = std::clamp(i, 0, source - 1);
      w[at - base] += k;
      sum += k;
      window_first = std::min(window_first, at), window_last = std::max(window_last, at);
    }
    // Shifted so that w[0] is the window's first texel.
    std::copy(w + (window_first - base), w + reach, w);
    std::fill(w + reach - (window_first - base), w + reach, 0.0);
    first[std::size_t(j)] = window_first, last[std::size_t(j)] = window_last, sums[std::size_t(j)] = sum;
    taps.count = std::max(taps.count, window_last - window_first / align * align + 1);
  }
  taps.count = (taps.count + align - 1) / align * align;
  const int limit = (source + align - 1) / align * align;  // the count never exceeds it (every window lies in the source)
  taps.first.resize(std::size_t(target));
  taps.weights.resize(std::size_t(target) * std::size_t(taps.count));
  for (int j = 0; j < target; ++j) {
    const int start = std::min(first[std::size_t(j)] / align * align, limit - taps.count);
    const double* w = &raw[std::size_t(j) * std::size_t(reach)];
    taps.first[std::size_t(j)] = start;
    std::int16_t* fixed = &taps.weights[std::size_t(j) * std::size_t(taps.count)];
    int total = 0, largest = 0;
    for (int i = first[std::size_t(j)]; i <= last[std::size_t(j)]; ++i) {
      const int t = i - start;
      fixed[t] = nearest(w[i - first[std::size_t(j)]] / sums[std::size_t(j)] * (1 << kWeightBits));
      total += fixed[t];
      if (fixed[t] > fixed[largest]) largest = t;
    }
    fixed[largest] = std::int16_t(fixed[largest] + (1 << kWeightBits) - total);  // sums to exactly one
  }
  return taps;
}

// Columns taken together, so a strip's pairs fit in the first-level cache with the source rows they
// come from: the outputs from first_output on whose windows lie in the pairs from first_pair.
struct ColumnBlock {
  int first_pair = 0, pairs = 0, first_output = 0, outputs = 0;
};

std::vector<ColumnBlock> column_blocks(const Taps& across, int column_pairs, int block_pairs) {
  std::vector<ColumnBlock> blocks;
  for (int x = 0; x < int(across.first.size()); ++x) {
    const int first = across.first[std::size_t(x)] / 2;
    if (blocks.empty() || first + across.count / 2 > blocks.back().first_pair + blocks.back().pairs)
      blocks.push_back({first, std::min(block_pairs, column_pairs - first), x, 0});
    ++blocks.back().outputs;
  }
  return blocks;
}

// Each output's taps without the zero weights at either end, where its window is narrower than the
// count (at a factor of 1.024, 4.1 of 5 taps a row on average): their products are exactly zero in
// both passes' rounding, and the pass down pays a multiply per tap and row.
struct NonzeroTaps {
  int skip = 0, count = 0;
};

std::vector<NonzeroTaps> nonzero_taps(const Taps& taps) {
  std::vector<NonzeroTaps> out(taps.first.size());
  for (std::size_t j = 0; j < out.size(); ++j) {
    const std::int16_t* w = &taps.weights[j * std::size_t(taps.count)];
    int lo = 0, hi = taps.count - 1;
    while (lo < hi && w[lo] == 0) ++lo;
    while (hi > lo && w[hi] == 0) --hi;
    out[j] = {lo, hi - lo + 1};
  }
  return out;
}

}  // namespace

namespace detail {

void reduce_cubic_with(const Pixels& in, Pixels& out, const std::function<void(int rows_done, int rows)>& progress, const cubic::Passes& passes) {
  // A block's strip of pairs, beside the row it is spread from and the source rows' runs the row is
  // filtered from, within a 48 KiB first-level cache.
  constexpr std::size_t kBlockBytes = 16 << 10;
  const Taps down = cubic_taps(in.height, out.height, 1), across = cubic_taps(in.width, out.width, 2);
  const std::vector<NonzeroTaps> down_used = nonzero_taps(down);
  const std::vector<std::int32_t> across_pairs = weight_pairs(across);
  const int across_pair_count = across.count / 2;
  const std::size_t c = std::size_t(in.channels), in_row = std::size_t(in.width) * c, out_row = std::size_t(out.width) * c;
  const int column_pairs = (in.width + 1) / 2;
  const int block_pairs = std::max(int(kBlockBytes / (cubic::pair_stride(in.channels) * sizeof(std::int16_t))), 4 * across_pair_count);
  const std::vector<ColumnBlock> blocks = column_blocks(across, column_pairs, block_pairs);
  std::vector<int> first_pair(across.first.size());  // from its block's first pair
  for (const ColumnBlock& block : blocks)
    for (int x = block.first_output; x < block.first_output + block.outputs; ++x)
      first_pair[std::size_t(x)] = across.first[std::size_t(x)] / 2 - block.first_pair;
  // An odd width's last pair reads one column past the row (with weight zero), the spreading 8 values more.
  std::vector<std::int16_t> row(std::size_t(block_pairs) * 2 * c + 8, 0);
  std::vector<std::int16_t> strip(std::size_t(block_pairs) * cubic::pair_stride(in.channels), 0);
  for (int y0 = 0; y0 < out.height; y0 += cubic::kStrip) {
    const int rows = std::min(cubic::kStrip, out.height - y0);
    for (const ColumnBlock& block : blocks) {
      const std::size_t first_value = std::size_t(block.first_pair) * 2 * c;
      const std::size_t values = std::min(std::size_t(block.pairs) * 2 * c, in_row - first_value);
      for (int r = 0; r < rows; ++r) {
        const std::size_t y = std::size_t(y0 + r);
        const NonzeroTaps used = down_used[y];
        passes.down(&in.data[std::size_t(down.first[y] + used.skip) * in_row + first_value], in_row,
                    &down.weights[y * std::size_t(down.count) + std::size_t(used.skip)], used.count, row.data(), values);
        passes.spread(row.data(), block.pairs, strip.data(), r);
      }
      passes.across(strip.data(), &first_pair[std::size_t(block.first_output)], &across_pairs[std::size_t(block.first_output) * std::size_t(across_pair_count)],
                    across_pair_count, block.outputs, &out.data[std::size_t(y0) * out_row + std::size_t(block.first_output) * c], out_row, rows);
    }
    if (progress) progress(y0 + rows, out.height);
  }
}

}  // namespace detail

void reduce_cubic(const Pixels& in, Pixels& out, const std::function<void(int rows_done, int rows)>& progress) {
  detail::reduce_cubic_with(in, out, progress, cubic::best_passes(in.channels));
}

}  // namespace texmesh
