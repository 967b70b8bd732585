// The radix sort the surface topology sorts its vertices and edges with: the order std::stable_sort
// gives, at every key width, for keys that repeat and keys that share their high digits.
#include "radix_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace texmesh {
namespace {

using Item = std::pair<std::uint64_t, std::uint32_t>;  // key, position before sorting

std::vector<Item> random_items(std::size_t n, int key_bits, std::uint64_t distinct, std::mt19937_64& rng) {
  const std::uint64_t mask = key_bits >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << key_bits) - 1;
  std::vector<std::uint64_t> pool(distinct);
  for (auto& k : pool) k = rng() & mask;
  std::vector<Item> items(n);
  for (std::size_t i = 0; i < n; ++i) items[i] = {pool[rng() % distinct], static_cast<std::uint32_t>(i)};
  return items;
}

TEST(RadixSort, OrdersLikeAStableSortAtEveryKeyWidth) {
  std::mt19937_64 rng(7);
  for (int bits : {1, 5, 11, 12, 22, 32, 38, 51, 64})
    for (std::uint64_t distinct : {std::uint64_t(1), std::uint64_t(3), std::uint64_t(1000), std::uint64_t(50000)}) {
      std::vector<Item> items = random_items(20000, bits, distinct, rng), expected = items;
      std::stable_sort(expected.begin(), expected.end(), [](const Item& a, const Item& b) { return a.first < b.first; });
      radix_sort(items, bits, [](const Item& x) { return x.first; });
      EXPECT_EQ(items, expected) << bits << " bits, " << distinct << " distinct keys";
    }
}

TEST(RadixSort, SortsByTheKeyItIsGivenAndLeavesShortInputsAlone) {
  // Keys with only high digits set (the low digits all equal, so those passes are skipped).
  std::vector<std::uint64_t> high{std::uint64_t(5) << 40, std::uint64_t(1) << 40, std::uint64_t(3) << 40, 0};
  radix_sort(high, 44, [](std::uint64_t k) { return k; });
  EXPECT_EQ(high, (std::vector<std::uint64_t>{0, std::uint64_t(1) << 40, std::uint64_t(3) << 40, std::uint64_t(5) << 40}));
  // A key derived from the item: descending values by an inverted key.
  std::vector<std::uint32_t> values{4, 9, 1, 7};
  radix_sort(values, 8, [](std::uint32_t v) { return 255u - v; });
  EXPECT_EQ(values, (std::vector<std::uint32_t>{9, 7, 4, 1}));
  std::vector<std::uint64_t> none, one{42};
  radix_sort(none, 64, [](std::uint64_t k) { return k; });
  radix_sort(one, 64, [](std::uint64_t k) { return k; });
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(one, std::vector<std::uint64_t>{42});
}

TEST(RadixSort, OrderedBitsOrderFloatsAsTheyCompare) {
  const std::vector<float> ascending{-std::numeric_limits<float>::infinity(), -3.5e10f, -1.0f, -1e-30f, 0.0f, 1e-40f, 1e-30f, 0.5f, 1.0f,
                                     2.0f, 7.25e20f, std::numeric_limits<float>::infinity()};
  for (std::size_t i = 0; i + 1 < ascending.size(); ++i) EXPECT_LT(ordered_bits(ascending[i]), ordered_bits(ascending[i + 1])) << ascending[i];
  EXPECT_EQ(ordered_bits(-0.0f), ordered_bits(0.0f));
  EXPECT_GT(ordered_bits(std::numeric_limits<float>::quiet_NaN()), ordered_bits(std::numeric_limits<float>::infinity()));
}

TEST(RadixSort, BitsForHoldsEveryValueBelowItsArgument) {
  EXPECT_EQ(bits_for(0), 1);
  EXPECT_EQ(bits_for(1), 1);
  EXPECT_EQ(bits_for(2), 1);
  EXPECT_EQ(bits_for(3), 2);
  EXPECT_EQ(bits_for(1024), 10);
  EXPECT_EQ(bits_for(1025), 11);
  EXPECT_EQ(bits_for(std::uint64_t(1) << 32), 32);
  EXPECT_EQ(bits_for((std::uint64_t(1) << 32) + 1), 33);
}

}  // namespace
}  // namespace texmesh
