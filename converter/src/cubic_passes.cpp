// The cubic reduction's inner loops (cubic_passes.h). Each product is rounded alike in both versions and
// every sum is exact (none leaves its 16 or 32 bits), so the order of the additions does not matter and
// the AVX2 loops give the portable loops' bytes.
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

// vpmulhrsw's product of a widened texel and a weight: rounded, the low 15 bits dropped.
std::int32_t scaled(std::uint8_t texel, std::int16_t weight) {
  return ((std::int32_t(texel) << kWidenBits) * weight + (1 << 14)) >> 15;
}

void down_portable(const std::uint8_t* rows, std::size_t stride, const std::int16_t* weights, int taps, std::int16_t* out, std::size_t n) {
  constexpr std::size_t kChunk = 256;  // sums kept on the stack, each row's run added at once (vectorises)
  for (std::size_t i0 = 0; i0 < n; i0 += kChunk) {
    const std::size_t m = std::min(kChunk, n - i0);
    std::int32_t sums[kChunk];
    std::fill_n(sums, m, 0);
    for (int t = 0; t < taps; ++t) {
      const std::uint8_t* row = rows + std::size_t(t) * stride + i0;
      for (std::size_t i = 0; i < m; ++i) sums[i] += scaled(row[i], weights[t]);
    }
    for (std::size_t i = 0; i < m; ++i) out[i0 + i] = std::int16_t(sums[i]);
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
// A row's 16 texels widened to 16-bit lanes, times 2^kWidenBits.
__attribute__((target("avx2"))) __m256i widened(const std::uint8_t* texels) {
  return _mm256_slli_epi16(_mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(texels))), kWidenBits);
}

// Thirty-two values a step, in two vectors of sixteen: per tap one multiply (rounded, as the portable
// loop's `scaled`) and one add, each sum staying inside 16 bits (cubic_passes.h). Widening the texels as
// they are read runs beside the multiplies, where a pass widening the rows first took 8% of the reduction.
__attribute__((target("avx2"))) void down_avx2(const std::uint8_t* rows, std::size_t stride, const std::int16_t* weights, int taps, std::int16_t* out,
                                               std::size_t n) {
  if (n < 32) return down_portable(rows, stride, weights, taps, out, n);
  for (std::size_t step = 0; step < n; step += 32) {
    const std::size_t i = std::min(step, n - 32);  // a tail is done as the last 32, some of them again
    __m256i low = _mm256_setzero_si256(), high = _mm256_setzero_si256();
    const std::uint8_t* row = rows + i;
    for (int t = 0; t < taps; ++t, row += stride) {
      const __m256i w = _mm256_set1_epi16(weights[t]);
      low = _mm256_add_epi16(low, _mm256_mulhrs_epi16(widened(row), w));
      high = _mm256_add_epi16(high, _mm256_mulhrs_epi16(widened(row + 16), w));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), low);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i + 16), high);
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

// One output column of the strip, its 16c bytes (rows' channels side by side) in (c + 1) / 2 vectors. A
// column pair's strip values are 2c vectors of eight (row, channel) pairs: one vpmaddwd each per pair of
// taps, onto sums that start at half a unit (so the shift rounds). Packing to bytes works within each
// 128-bit lane, so four vectors come out with their 32-bit groups in the order 0 4 1 5 2 6 3 7, which
// one vpermd puts back.
template <int c>
__attribute__((target("avx2"))) inline void column_bytes(const std::int16_t* pair, const std::int32_t* weight_pairs, int pairs, __m256i* bytes) {
  constexpr int kVectors = 2 * c;
  __m256i sums[kVectors];
  for (__m256i& s : sums) s = _mm256_set1_epi32(1 << (kAcrossShift - 1));
  // A window narrower than the count ends in a pair of zero weights (a four-tap window from an even
  // column among five- and six-tap ones): its products are exactly zero, so it is left out.
  while (pairs > 1 && weight_pairs[pairs - 1] == 0) --pairs;
  for (int p = 0; p < pairs; ++p, pair += pair_stride(c)) {
    const __m256i weights = _mm256_set1_epi32(weight_pairs[p]);
    for (int v = 0; v < kVectors; ++v)
      sums[v] = _mm256_add_epi32(sums[v], _mm256_madd_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(pair + 16 * v)), weights));
  }
  __m256i words[c];
  for (int u = 0; u < c; ++u)
    words[u] = _mm256_packs_epi32(_mm256_srai_epi32(sums[2 * u], kAcrossShift), _mm256_srai_epi32(sums[2 * u + 1], kAcrossShift));
  const __m256i in_order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  for (int u = 0; u < c; u += 2) bytes[u / 2] = _mm256_permutevar8x32_epi32(_mm256_packus_epi16(words[u], words[u + 1 < c ? u + 1 : u]), in_order);
}

// A column of three or four channels as two vectors of eight rows, a texel in each 32-bit lane: rows
// 0-3 and 4-7 in the first vector's two halves, 8-11 and 12-15 in the second's (three channels: a
// texel's fourth byte is the next row's first).
template <int c>
__attribute__((target("avx2"))) inline void texels_by_rows(const __m256i* bytes, __m256i* rows) {
  static_assert(c == 3 || c == 4);
  if constexpr (c == 4) {
    rows[0] = bytes[0], rows[1] = bytes[1];
  } else {
    // Rows' texels start 3 bytes apart: each half takes the 16 bytes from its first row's, in place.
    const __m256i widen = _mm256_setr_epi8(0, 1, 2, 3, 3, 4, 5, 6, 6, 7, 8, 9, 9, 10, 11, 12, 0, 1, 2, 3, 3, 4, 5, 6, 6, 7, 8, 9, 9, 10, 11, 12);
    rows[0] = _mm256_shuffle_epi8(_mm256_permutevar8x32_epi32(bytes[0], _mm256_setr_epi32(0, 1, 2, 3, 3, 4, 5, 6)), widen);
    // Bytes 24-47 (rows 8-15) straddle the two vectors; the last lane's fourth byte is never kept.
    const __m256i middle = _mm256_permute2x128_si256(bytes[0], bytes[1], 0x21);  // bytes 16-47
    rows[1] = _mm256_shuffle_epi8(_mm256_permutevar8x32_epi32(middle, _mm256_setr_epi32(2, 3, 4, 5, 5, 6, 7, 7)), widen);
  }
}

// Four columns (as texels_by_rows gives them) into the image's 16 rows, four texels a store: a 4 x 4
// transpose of 32-bit lanes in each 128-bit half, after which three channels close their gaps. Their
// store's last 4 bytes fall on the next two columns, which must be written after.
template <int c>
__attribute__((target("avx2"))) inline void store_four_columns(const __m256i (*columns)[2], std::uint8_t* out, std::size_t out_row) {
  const __m256i close_gaps = _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  for (int h = 0; h < 2; ++h) {  // rows 0-7, then 8-15
    const __m256i ab_low = _mm256_unpacklo_epi32(columns[0][h], columns[1][h]), ab_high = _mm256_unpackhi_epi32(columns[0][h], columns[1][h]);
    const __m256i cd_low = _mm256_unpacklo_epi32(columns[2][h], columns[3][h]), cd_high = _mm256_unpackhi_epi32(columns[2][h], columns[3][h]);
    const __m256i rows[4] = {_mm256_unpacklo_epi64(ab_low, cd_low), _mm256_unpackhi_epi64(ab_low, cd_low), _mm256_unpacklo_epi64(ab_high, cd_high),
                             _mm256_unpackhi_epi64(ab_high, cd_high)};
    for (int r = 0; r < 4; ++r) {
      const __m256i texels = c == 3 ? _mm256_shuffle_epi8(rows[r], close_gaps) : rows[r];
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + std::size_t(8 * h + r) * out_row), _mm256_castsi256_si128(texels));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + std::size_t(8 * h + 4 + r) * out_row), _mm256_extracti128_si256(texels, 1));
    }
  }
}

// Whole strips of three or four channels go four columns at a time, as long as the columns their stores
// reach follow; the rest a column at a time through memory.
template <int c>
__attribute__((target("avx2"))) void across_avx2(const std::int16_t* strip, const int* first_pair, const std::int32_t* weight_pairs, int pairs, int outputs,
                                                 std::uint8_t* out, std::size_t out_row, int rows) {
  const auto column = [&](int x) { return strip + std::size_t(first_pair[x]) * pair_stride(c); };
  int x = 0;
  if constexpr (c >= 3) {
    constexpr int kReached = c == 3 ? 6 : 4;  // columns from the first that its stores write to
    if (rows == kStrip)
      for (; x + kReached <= outputs; x += 4) {
        __m256i columns[4][2];
        for (int i = 0; i < 4; ++i) {
          __m256i bytes[(c + 1) / 2];
          column_bytes<c>(column(x + i), weight_pairs + std::size_t(x + i) * std::size_t(pairs), pairs, bytes);
          texels_by_rows<c>(bytes, columns[i]);
        }
        store_four_columns<c>(columns, out + std::size_t(x) * c, out_row);
      }
  }
  alignas(32) std::uint8_t bytes[kStrip * c + 16];  // an odd c's last store is half padding
  for (; x < outputs; ++x) {
    __m256i packed[(c + 1) / 2];
    column_bytes<c>(column(x), weight_pairs + std::size_t(x) * std::size_t(pairs), pairs, packed);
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
