// Stable sort of items by an unsigned integer key, least significant digit first. For the millions of
// edges or vertices of a scan, a handful of linear passes over contiguous arrays, where std::sort's
// comparisons would each wait on memory.
#pragma once
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace texmesh {

// Sorts `items` ascending by key(item), of which only the low `key_bits` bits may be set; items with
// equal keys keep their order.
template <typename T, typename Key>
void radix_sort(std::vector<T>& items, int key_bits, Key&& key) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t(1) << kDigitBits;
  std::vector<T> sorted(items.size());
  for (int shift = 0; shift < key_bits; shift += kDigitBits) {
    auto digit = [&](const T& x) { return std::size_t(std::uint64_t(key(x)) >> shift) & (kBuckets - 1); };
    std::array<std::size_t, kBuckets> start{};
    for (const T& x : items) ++start[digit(x)];
    // A digit every item shares (the high bits, often) orders nothing.
    bool one_bucket = false;
    for (std::size_t b = 0; b < kBuckets && !one_bucket; ++b) one_bucket = start[b] == items.size();
    if (one_bucket) continue;
    std::size_t sum = 0;
    for (std::size_t& s : start) {
      const std::size_t n = s;
      s = sum;
      sum += n;
    }
    for (const T& x : items) sorted[start[digit(x)]++] = x;
    items.swap(sorted);
  }
}

// A float's bits as an unsigned key in the float's order (-0 and +0 equal; a positive NaN above infinity).
inline std::uint32_t ordered_bits(float f) {
  if (f == 0.0f) f = 0.0f;
  const auto b = std::bit_cast<std::uint32_t>(f);
  return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}

// Bits needed to hold every value below n (at least 1).
inline int bits_for(std::uint64_t n) {
  int bits = 1;
  while (bits < 64 && (std::uint64_t(1) << bits) < n) ++bits;
  return bits;
}

}  // namespace texmesh
