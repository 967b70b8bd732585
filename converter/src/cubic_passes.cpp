// The cubic reduction's inner loops (cubic_passes.h). Every sum is exact in 32 bits, so the order of the
// additions does not matter and the AVX2 loops give the portable loops' bytes.
#include "cubic_passes.h"

#include <algorithm>
#include <array>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace texmesh::cubic {
namespace {

std::int16_t weight_of(const std::int32_t* weight_pairs, int t) {
  const auto pair = std::uint32_t(weight_pairs[t / 2]);
  return std::int16_t(std::uint16_t(t % 2 == 0 ? pair : pair >> 16));
}

std::uint8_t to_byte(std::int32_t sum) {
  return std::uint8_t(std::clamp((sum + (1 << (kAcrossShift - 1))) >> kAcrossShift, 0, 255));
}

// The strip's output column, its rows' channels side by side, into the image's rows. Three channels go
// as four bytes (one store, not two) where a next column will overwrite the fourth: `bytes` has one to spare.
template <int c>
void write_column(const std::uint8_t* bytes, std::uint8_t* out, std::size_t out_row, int rows, bool next_follows) {
  constexpr int kWide = c == 3 ? 4 : c;
  if (kWide != c && next_follows) {
    for (int r = 0; r < rows; ++r) std::memcpy(out + std::size_t(r) * out_row, bytes + r * c, kWide);
  } else {
    for (int r = 0; r < rows; ++r) std::memcpy(out + std::size_t(r) * out_row, bytes + r * c, c);
  }
}

void down_portable(const std::uint8_t* rows, std::size_t stride, const std::int32_t* weight_pairs, int taps, std::int16_t* out, std::size_t n) {
  constexpr std::size_t kChunk = 256;  // sums kept on the stack, each row's run added at once (vectorises)
  for (std::size_t i0 = 0; i0 < n; i0 += kChunk) {
    const std::size_t m = std::min(kChunk, n - i0);
    std::int32_t sums[kChunk];
    std::fill_n(sums, m, 0);
    for (int t = 0; t < taps; ++t) {
      const std::int32_t w = weight_of(weight_pairs, t);
      const std::uint8_t* row = rows + std::size_t(t) * stride + i0;
      for (std::size_t i = 0; i < m; ++i) sums[i] += w * std::int32_t(row[i]);
    }
    for (std::size_t i = 0; i < m; ++i) out[i0 + i] = std::int16_t((sums[i] + (1 << (kDownShift - 1))) >> kDownShift);
  }
}

template <int c>
void spread_portable(const std::int16_t* row, int pairs, std::int16_t* strip, int r) {
  for (int k = 0; k < pairs; ++k) {
    std::int16_t* to = strip + std::size_t(k) * pair_stride(c) + std::size_t(r) * 2 * c;
    for (int ch = 0; ch < c; ++ch) to[2 * ch] = row[2 * k * c + ch], to[2 * ch + 1] = row[(2 * k + 1) * c + ch];
  }
}

template <int c>
void across_portable(const std::int16_t* strip, const int* first_pair, const std::int32_t* weight_pairs, int pairs, int outputs, std::uint8_t* out,
                     std::size_t out_row, int rows) {
  constexpr int run = kStrip * c;
  for (int x = 0; x < outputs; ++x) {
    std::int32_t sums[run] = {};
    const std::int16_t* pair = strip + std::size_t(first_pair[x]) * pair_stride(c);
    const std::int32_t* w = weight_pairs + std::size_t(x) * std::size_t(pairs);
    for (int p = 0; p < pairs; ++p, pair += pair_stride(c)) {
      const std::int32_t w0 = weight_of(w, 2 * p), w1 = weight_of(w, 2 * p + 1);
      for (int i = 0; i < run; ++i) sums[i] += w0 * pair[2 * i] + w1 * pair[2 * i + 1];
    }
    std::uint8_t bytes[run + 1] = {};
    for (int i = 0; i < run; ++i) bytes[i] = to_byte(sums[i]);
    write_column<c>(bytes, out + std::size_t(x) * c, out_row, rows, x + 1 < outputs);
  }
}

#if defined(__x86_64__)
// A sum rounded to the 16-bit values' kMiddleBits (a helper, not a lambda: a lambda would not be built for AVX2).
__attribute__((target("avx2"))) __m256i narrow_down(__m256i sum) {
  return _mm256_srai_epi32(_mm256_add_epi32(sum, _mm256_set1_epi32(1 << (kDownShift - 1))), kDownShift);
}

// Thirty-two texels a step. Each tap pair's rows are interleaved byte by byte and widened to 16 bits
// within each 128-bit lane, so the four sums hold texels {0-3|16-19}, {4-7|20-23}, {8-11|24-27} and
// {12-15|28-31}; packing them pairwise and swapping halves puts them back in order.
__attribute__((target("avx2"))) void down_avx2(const std::uint8_t* rows, std::size_t stride, const std::int32_t* weight_pairs, int taps, std::int16_t* out,
                                               std::size_t n) {
  if (n < 32) return down_portable(rows, stride, weight_pairs, taps, out, n);
  const __m256i zero = _mm256_setzero_si256();
  for (std::size_t step = 0; step < n; step += 32) {
    const std::size_t i = std::min(step, n - 32);  // a tail is done as the last 32, some of them again
    __m256i s0 = zero, s1 = zero, s2 = zero, s3 = zero;
    const std::uint8_t* a = rows + i;
    for (int t = 0; t < taps; t += 2, a += 2 * stride) {
      const __m256i va = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a));
      const __m256i vb = t + 1 < taps ? _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + stride)) : zero;
      const __m256i w = _mm256_set1_epi32(weight_pairs[t / 2]);
      const __m256i low = _mm256_unpacklo_epi8(va, vb), high = _mm256_unpackhi_epi8(va, vb);
      s0 = _mm256_add_epi32(s0, _mm256_madd_epi16(_mm256_unpacklo_epi8(low, zero), w));
      s1 = _mm256_add_epi32(s1, _mm256_madd_epi16(_mm256_unpackhi_epi8(low, zero), w));
      s2 = _mm256_add_epi32(s2, _mm256_madd_epi16(_mm256_unpacklo_epi8(high, zero), w));
      s3 = _mm256_add_epi32(s3, _mm256_madd_epi16(_mm256_unpackhi_epi8(high, zero), w));
    }
    const __m256i first = _mm256_packs_epi32(narrow_down(s0), narrow_down(s1)), second = _mm256_packs_epi32(narrow_down(s2), narrow_down(s3));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), _mm256_permute2x128_si256(first, second, 0x20));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i + 16), _mm256_permute2x128_si256(first, second, 0x31));
  }
}

// Byte shuffle taking a column pair's 2c values (column 2k's channels, then 2k+1's) to channel order,
// the two columns side by side; what follows is zeroed.
template <int c>
constexpr std::array<std::int8_t, 16> spread_shuffle() {
  std::array<std::int8_t, 16> order{};
  for (int d = 0; d < 8; ++d) {
    const int from = (d % 2) * c + d / 2;
    order[std::size_t(2 * d)] = d < 2 * c ? std::int8_t(2 * from) : std::int8_t(-128);
    order[std::size_t(2 * d + 1)] = d < 2 * c ? std::int8_t(2 * from + 1) : std::int8_t(-128);
  }
  return order;
}

template <int c>
__attribute__((target("avx2"))) void spread_avx2(const std::int16_t* row, int pairs, std::int16_t* strip, int r) {
  static constexpr std::array<std::int8_t, 16> order = spread_shuffle<c>();
  const __m128i shuffle = _mm_loadu_si128(reinterpret_cast<const __m128i*>(order.data()));
  std::int16_t* to = strip + std::size_t(r) * 2 * c;
  for (int k = 0; k < pairs; ++k, to += pair_stride(c)) {
    const __m128i pair = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 2 * k * c));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(to), _mm_shuffle_epi8(pair, shuffle));
  }
}

// Four rows' texels, one in each 32-bit lane, to four image rows.
__attribute__((target("avx2"))) void store_four_rows(__m128i texels, std::uint8_t* out, std::size_t out_row) {
  const int lanes[4] = {_mm_cvtsi128_si32(texels), _mm_extract_epi32(texels, 1), _mm_extract_epi32(texels, 2), _mm_extract_epi32(texels, 3)};
  for (int r = 0; r < 4; ++r) std::memcpy(out + std::size_t(r) * out_row, &lanes[r], 4);
}

// A whole strip's column of three or four channels, straight from the registers: through memory, the
// 4-byte reloads of the 32-byte stores were not forwarded and stalled. Three channels are widened to four
// bytes, so a next column must follow to overwrite the fourth.
template <int c>
__attribute__((target("avx2"))) void store_strip_column(const __m256i* bytes, std::uint8_t* out, std::size_t out_row) {
  static_assert(c == 3 || c == 4);
  const __m128i b0 = _mm256_castsi256_si128(bytes[0]), b1 = _mm256_extracti128_si256(bytes[0], 1), b2 = _mm256_castsi256_si128(bytes[1]);
  __m128i rows[4];
  if constexpr (c == 4) {
    rows[0] = b0, rows[1] = b1, rows[2] = b2, rows[3] = _mm256_extracti128_si256(bytes[1], 1);
  } else {
    const __m128i widen = _mm_setr_epi8(0, 1, 2, 3, 3, 4, 5, 6, 6, 7, 8, 9, 9, 10, 11, 12);  // rows' texels start 3 bytes apart
    rows[0] = _mm_shuffle_epi8(b0, widen);
    rows[1] = _mm_shuffle_epi8(_mm_alignr_epi8(b1, b0, 12), widen);
    rows[2] = _mm_shuffle_epi8(_mm_alignr_epi8(b2, b1, 8), widen);
    rows[3] = _mm_shuffle_epi8(_mm_srli_si128(b2, 4), widen);
  }
  for (int g = 0; g < 4; ++g) store_four_rows(rows[g], out + std::size_t(4 * g) * out_row, out_row);
}

// A column pair's strip values are 2c vectors of eight (row, channel) pairs: one vpmaddwd each per pair
// of taps. The 16c sums are then rounded and packed to bytes, halves swapped back into order.
template <int c>
__attribute__((target("avx2"))) void across_avx2(const std::int16_t* strip, const int* first_pair, const std::int32_t* weight_pairs, int pairs, int outputs,
                                                 std::uint8_t* out, std::size_t out_row, int rows) {
  constexpr int kVectors = 2 * c;
  const __m256i half = _mm256_set1_epi32(1 << (kAcrossShift - 1));
  alignas(32) std::uint8_t bytes[kStrip * c + 16];  // an odd c's last store is half padding
  for (int x = 0; x < outputs; ++x) {
    __m256i sums[kVectors];
    for (__m256i& s : sums) s = _mm256_setzero_si256();
    const std::int16_t* pair = strip + std::size_t(first_pair[x]) * pair_stride(c);
    const std::int32_t* w = weight_pairs + std::size_t(x) * std::size_t(pairs);
    for (int p = 0; p < pairs; ++p, pair += pair_stride(c)) {
      const __m256i weights = _mm256_set1_epi32(w[p]);
      for (int v = 0; v < kVectors; ++v)
        sums[v] = _mm256_add_epi32(sums[v], _mm256_madd_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(pair + 16 * v)), weights));
    }
    __m256i words[c];
    for (int u = 0; u < c; ++u) {
      const __m256i a = _mm256_srai_epi32(_mm256_add_epi32(sums[2 * u], half), kAcrossShift);
      const __m256i b = _mm256_srai_epi32(_mm256_add_epi32(sums[2 * u + 1], half), kAcrossShift);
      words[u] = _mm256_permute4x64_epi64(_mm256_packs_epi32(a, b), 0xD8);
    }
    __m256i packed[(c + 1) / 2];
    for (int u = 0; u < c; u += 2) packed[u / 2] = _mm256_permute4x64_epi64(_mm256_packus_epi16(words[u], words[u + 1 < c ? u + 1 : u]), 0xD8);
    if constexpr (c >= 3) {
      if (rows == kStrip && (c == 4 || x + 1 < outputs)) {
        store_strip_column<c>(packed, out + std::size_t(x) * c, out_row);
        continue;
      }
    }
    for (int u = 0; u < c; u += 2) _mm256_store_si256(reinterpret_cast<__m256i*>(bytes + 16 * u), packed[u / 2]);
    write_column<c>(bytes, out + std::size_t(x) * c, out_row, rows, x + 1 < outputs);
  }
}
#endif

template <int c>
Passes portable_for() {
  return {down_portable, spread_portable<c>, across_portable<c>};
}

#if defined(__x86_64__)
template <int c>
Passes avx2_for() {
  return {down_avx2, spread_avx2<c>, across_avx2<c>};
}
#endif

}  // namespace

Passes portable_passes(int channels) {
  switch (channels) {
    case 1: return portable_for<1>();
    case 2: return portable_for<2>();
    case 3: return portable_for<3>();
    default: return portable_for<4>();
  }
}

#if defined(__x86_64__)
Passes avx2_passes(int channels) {
  switch (channels) {
    case 1: return avx2_for<1>();
    case 2: return avx2_for<2>();
    case 3: return avx2_for<3>();
    default: return avx2_for<4>();
  }
}
#endif

Passes best_passes(int channels) {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return avx2_passes(channels);
#endif
  return portable_passes(channels);
}

}  // namespace texmesh::cubic
