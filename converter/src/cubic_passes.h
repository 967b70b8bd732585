// The three inner loops of the cubic reduction (converter/src/cubic_reduce.cpp), portable and AVX2; the
// two give the same bytes (converter/test/area_reduce_test.cpp holds them to it).
//
// Output rows are made kStrip at a time. Each is filtered down the columns into a row of 16-bit values,
// which is then spread into a strip kept by pairs of source columns: pair k holds, for each strip row and
// channel, column 2k's value beside column 2k+1's. Filtering across is then one multiply-add of 16-bit
// pairs (vpmaddwd) per two taps over contiguous memory, the across weights starting at even columns.
#pragma once

#include <cstddef>
#include <cstdint>

namespace texmesh::cubic {

constexpr int kStrip = 16;          // output rows made together
constexpr int kWeightBits = 14;     // each axis's weights sum to 1 << kWeightBits
constexpr int kMiddleBits = 4;      // the 16-bit values between the passes keep 4 bits below a unit
constexpr int kDownShift = kWeightBits - kMiddleBits;
constexpr int kAcrossShift = kWeightBits + kMiddleBits;

// Two taps' weights in one word, as vpmaddwd takes them: the first in the low half.
inline std::int32_t weight_pair(std::int16_t first, std::int16_t second) {
  return std::int32_t(std::uint32_t(std::uint16_t(first)) | (std::uint32_t(std::uint16_t(second)) << 16));
}

// 16-bit values a strip keeps per pair of source columns: its rows' channels, two columns each, and 8 more
// that the vectorised spreading may overwrite past the last row.
constexpr std::size_t pair_stride(int channels) {
  return std::size_t(kStrip) * 2 * std::size_t(channels) + 8;
}

struct Passes {
  // out[i] = the sum over t < taps of weight t times rows[t * stride + i], rounded to kMiddleBits, for i < n;
  // weights come in pairs (weight_pair), an odd count's last pair with a zero second, its row never read.
  void (*down)(const std::uint8_t* rows, std::size_t stride, const std::int32_t* weight_pairs, int taps, std::int16_t* out, std::size_t n);
  // Spreads one filtered row (2 * pairs columns; 8 values readable past its end) into strip row `r`.
  void (*spread)(const std::int16_t* row, int pairs, std::int16_t* strip, int r);
  // Output column x of the strip's rows: `pairs` weight pairs from column pair first_pair[x]; the first
  // `rows` rows are written to out (rows out_row bytes apart), clamped to bytes.
  void (*across)(const std::int16_t* strip, const int* first_pair, const std::int32_t* weight_pairs, int pairs, int outputs, std::uint8_t* out,
                 std::size_t out_row, int rows);
};

Passes portable_passes(int channels);
#if defined(__x86_64__)
Passes avx2_passes(int channels);
#endif
// The fastest this CPU runs.
Passes best_passes(int channels);

}  // namespace texmesh::cubic
