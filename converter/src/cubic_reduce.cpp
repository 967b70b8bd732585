// A reduction by a fractional factor: separable cubic convolution (Keys, a = -0.75), the kernel widened by
// the factor so it low-passes before it samples. Within 0.2 dB of OpenImageIO's Lanczos-3 on the shared
// textures as the client shows them, with 4 taps per axis and factor where Lanczos-3 takes 6 (issue 14,
// item 3; the box this replaces lost up to 3.8 dB at factors near 1).
//
// Fixed point throughout, arranged so every inner loop runs over contiguous memory and vectorises: output
// rows are made kStrip at a time. Each is first filtered down the columns (a weighted sum of whole source
// rows) into a strip stored column-major, a source column's kStrip x c values side by side; filtering
// across is then a weighted sum of those short contiguous runs, and the result is written back row-major.
#include "cubic_reduce.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "instruction_sets.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace texmesh {
namespace detail {

void add_two_rows_any(std::int32_t* sums, const std::uint8_t* a, const std::uint8_t* b, std::int16_t wa, std::int16_t wb, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) sums[i] += wa * std::int32_t(a[i]) + wb * std::int32_t(b[i]);
}

#if defined(__x86_64__)
// Multiply-add in pairs (vpmaddwd: sixteen products an instruction, a's and b's texels side by side): the
// whole reduction 10-15% faster than with the auto-vectorised loop. (The same across the strip gained nothing.)
__attribute__((target("avx2"))) void add_two_rows_avx2(std::int32_t* sums, const std::uint8_t* a, const std::uint8_t* b, std::int16_t wa, std::int16_t wb,
                                                       std::size_t n) {
  const __m256i weights = _mm256_set1_epi32(int(std::uint32_t(std::uint16_t(wa)) | (std::uint32_t(std::uint16_t(wb)) << 16)));
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const __m128i va = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + i)), vb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + i));
    __m256i* out = reinterpret_cast<__m256i*>(sums + i);
    _mm256_storeu_si256(out, _mm256_add_epi32(_mm256_loadu_si256(out), _mm256_madd_epi16(_mm256_cvtepu8_epi16(_mm_unpacklo_epi8(va, vb)), weights)));
    _mm256_storeu_si256(out + 1,
                        _mm256_add_epi32(_mm256_loadu_si256(out + 1), _mm256_madd_epi16(_mm256_cvtepu8_epi16(_mm_unpackhi_epi8(va, vb)), weights)));
  }
  add_two_rows_any(sums + i, a + i, b + i, wa, wb, n - i);
}
#endif

}  // namespace detail

namespace {

constexpr int kStrip = 16;         // output rows made together
constexpr int kWeightBits = 14;    // each axis's weights sum to 1 << kWeightBits
constexpr int kMiddleBits = 4;     // the strip between the passes keeps 4 bits below a unit
constexpr int kDownShift = kWeightBits - kMiddleBits;
constexpr int kAcrossShift = kWeightBits + kMiddleBits;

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

// Texels beyond the edge are the edge texel repeated, so their weight is folded into it; every output has
// the same number of taps (zeros where its window is narrower), which keeps the inner loops fixed.
Taps cubic_taps(int source, int target) {
  const double ratio = double(source) / double(target), widen = std::max(ratio, 1.0), support = 2 * widen;
  Taps taps;
  taps.count = std::min(source, int(std::ceil(2 * support)) + 1);
  taps.first.resize(std::size_t(target));
  taps.weights.assign(std::size_t(target) * std::size_t(taps.count), 0);
  std::vector<double> w(std::size_t(source), 0.0);
  for (int j = 0; j < target; ++j) {
    const double centre = (j + 0.5) * ratio;
    int first = source, last = -1;
    double sum = 0;
    for (int i = int(std::floor(centre - support)); i <= int(std::ceil(centre + support)); ++i) {
      const double k = keys_cubic((i + 0.5 - centre) / widen);
      if (k == 0) continue;
      const int at = std::clamp(i, 0, source - 1);
      w[std::size_t(at)] += k;
      sum += k;
      first = std::min(first, at), last = std::max(last, at);
    }
    const int start = std::clamp(first, 0, source - taps.count);
    taps.first[std::size_t(j)] = start;
    std::int16_t* out = &taps.weights[std::size_t(j) * std::size_t(taps.count)];
    int total = 0, largest = 0;
    for (int i = first; i <= last; ++i) {
      const int t = i - start;
      out[t] = std::int16_t(std::lround(w[std::size_t(i)] / sum * (1 << kWeightBits)));
      total += out[t];
      if (out[t] > out[largest]) largest = t;
      w[std::size_t(i)] = 0;
    }
    out[largest] = std::int16_t(out[largest] + (1 << kWeightBits) - total);  // sums to exactly one
  }
  return taps;
}

using AddTwoRows = void (*)(std::int32_t*, const std::uint8_t*, const std::uint8_t*, std::int16_t, std::int16_t, std::size_t);

AddTwoRows add_two_rows_for_this_cpu() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return detail::add_two_rows_avx2;
#endif
  return detail::add_two_rows_any;
}

std::uint8_t to_byte(std::int32_t sum) {
  return std::uint8_t(std::clamp((sum + (1 << (kAcrossShift - 1))) >> kAcrossShift, 0, 255));
}

// Inlined into each of reduce_cubic's versions below, so each is compiled for its instruction set.
template <std::size_t c>
[[gnu::always_inline]] inline void reduce(const Pixels& in, Pixels& out, const std::function<void(int, int)>& progress) {
  const Taps down = cubic_taps(in.height, out.height), across = cubic_taps(in.width, out.width);
  constexpr std::size_t run = kStrip * c;
  const std::size_t in_row = std::size_t(in.width) * c, out_row = std::size_t(out.width) * c;
  std::vector<std::int32_t> column_sums(in_row);
  std::vector<std::int16_t> narrowed(in_row);
  std::vector<std::int16_t> strip(std::size_t(in.width) * run, 0);  // [source column][strip row][channel]
  std::int32_t* sums = column_sums.data();
  std::int16_t* columns = strip.data();
  static const AddTwoRows add_two_rows = add_two_rows_for_this_cpu();
  for (int y0 = 0; y0 < out.height; y0 += kStrip) {
    const int rows = std::min(kStrip, out.height - y0);
    for (int r = 0; r < rows; ++r) {
      const std::size_t y = std::size_t(y0 + r);
      std::fill(column_sums.begin(), column_sums.end(), 0);
      const std::int16_t* w = &down.weights[y * std::size_t(down.count)];
      const std::uint8_t* src = &in.data[std::size_t(down.first[y]) * in_row];
      for (int t = 0; t < down.count; t += 2) {
        const bool pair = t + 1 < down.count;
        if (w[t] == 0 && (!pair || w[t + 1] == 0)) continue;
        const std::uint8_t* a = src + std::size_t(t) * in_row;
        add_two_rows(sums, a, pair ? a + in_row : a, w[t], pair ? w[t + 1] : std::int16_t(0), in_row);
      }
      // Rounded in one vectorised pass, then each texel's c values moved to its column's place.
      for (std::size_t i = 0; i < in_row; ++i) narrowed[i] = std::int16_t((sums[i] + (1 << (kDownShift - 1))) >> kDownShift);
      std::int16_t* to = columns + std::size_t(r) * c;
      for (std::size_t x = 0; x < std::size_t(in.width); ++x, to += run) std::memcpy(to, &narrowed[x * c], c * sizeof(std::int16_t));
    }
    std::uint8_t* rows_out = &out.data[std::size_t(y0) * out_row];
    for (std::size_t x = 0; x < std::size_t(out.width); ++x) {
      std::int32_t across_sums[run] = {};
      const std::int16_t* w = &across.weights[x * std::size_t(across.count)];
      const std::int16_t* column = columns + std::size_t(across.first[x]) * run;
      for (int t = 0; t < across.count; ++t, column += run)
        for (std::size_t i = 0; i < run; ++i) across_sums[i] += std::int32_t(w[t]) * std::int32_t(column[i]);
      std::uint8_t bytes[run];
      for (std::size_t i = 0; i < run; ++i) bytes[i] = to_byte(across_sums[i]);
      for (std::size_t r = 0; r < std::size_t(rows); ++r) std::memcpy(&rows_out[r * out_row + x * c], &bytes[r * c], c);
    }
    if (progress) progress(y0 + rows, out.height);
  }
}

}  // namespace

// instruction_sets.h: an AVX2 version (about 1.5x as fast) and one for any x86-64.
TEXMESH_FOR_EACH_X86_LEVEL void reduce_cubic(const Pixels& in, Pixels& out, const std::function<void(int rows_done, int rows)>& progress) {
  switch (in.channels) {
    case 1: return reduce<1>(in, out, progress);
    case 2: return reduce<2>(in, out, progress);
    case 3: return reduce<3>(in, out, progress);
    default: return reduce<4>(in, out, progress);
  }
}

}  // namespace texmesh
