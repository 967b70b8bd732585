// The three inner loops of the cubic reduction (converter/src/cubic_reduce.cpp), portable and AVX2; the
// two give the same bytes (converter/test/area_reduce_test.cpp holds them to it).
//
// Output rows are made kStrip at a time. Each is filtered down the source rows in 16-bit lanes
// (vpmulhrsw), the texels widened as they are read. Its values are then spread into a strip kept by pairs
// of source columns: pair k holds, for each strip row and channel, column 2k's value beside column 2k+1's.
// Filtering across is then one multiply-add of 16-bit pairs (vpmaddwd) per two taps over contiguous
// memory, the across weights starting at even columns.
//
// The multiplier is not what bounds them: the machine measured runs about 9.5 billion vector multiplies a
// second in a loop of nothing else, a quarter of a millisecond for the 2.1 million of a 1024^2 to 1000^2
// reduction that takes a whole one. The loads, widening, packing and stores around each multiply are the
// cost, so taps whose weights are zero are left out (docs/benchmarks.md).
#pragma once

#include <cstddef>
#include <cstdint>

namespace texmesh::cubic {

constexpr int kStrip = 16;          // output rows made together
constexpr int kWeightBits = 14;     // each axis's weights sum to 1 << kWeightBits
constexpr int kWidenBits = 7;       // a texel is widened to its byte times 2^7, so times a weight it stays in 31 bits
// The values between the passes keep 6 bits below a unit: (texel 2^7 x weight) / 2^15, rounded per tap.
// A cubic's positive weights sum to under 1.2 (1.196 at a factor of 1), so they and every partial sum stay
// under 255 x 64 x 1.2 < 2^15; across, sums of them times weights stay under 2^31.
constexpr int kMiddleBits = kWidenBits + kWeightBits - 15;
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
  // out[i] = the sum over t < taps of ((rows[t * stride + i] << kWidenBits) x weights[t] + 2^14) >> 15,
  // for i < n.
  void (*down)(const std::uint8_t* rows, std::size_t stride, const std::int16_t* weights, int taps, std::int16_t* out, std::size_t n);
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
