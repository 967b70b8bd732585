// The distortion tables' E across mip levels (weighted_error.h): what averaging removes counts as at full
// resolution, what it keeps counts more at each level, and edge blocks are clipped, not dropped.
#include "weighted_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace texmesh {
namespace {

struct Case {
  Pixels source;
  std::vector<std::uint8_t> decoded;
  std::vector<float> weights;
};

// A w x h image at mid grey (3 channels), `decoded` the same plus `error(x, y)`, every weight 1.
template <typename Error>
Case make(int w, int h, Error error) {
  Case c{Pixels{w, h, 3, std::vector<std::uint8_t>(std::size_t(w * h * 3), 128)}, {}, std::vector<float>(std::size_t(w * h), 1.0f)};
  c.decoded = c.source.data;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) c.decoded[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3 + std::size_t(k)] = std::uint8_t(128 + error(x, y));
  return c;
}

double plain(const Case& c) { return weighted_squared_error(c.decoded.data(), c.source, c.weights, 0, 0, c.source.width, c.source.height); }
double multiscale(const Case& c, int levels) {
  return multiscale_squared_error(c.decoded.data(), c.source, c.weights, 0, 0, c.source.width, c.source.height, 0, levels);
}

TEST(MultiscaleError, OneLevelIsTheFullResolutionError) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> noise(-9, 9);
  const Case c = make(40, 24, [&](int, int) { return noise(rng); });
  EXPECT_DOUBLE_EQ(multiscale(c, 1), plain(c));
}

TEST(MultiscaleError, AnErrorThatAveragingKeepsCountsMoreAtEveryLevel) {
  // A bias survives every level whole: E = (1 + 4 + 16) / 3 times its full-resolution error, also over a
  // rectangle whose edge blocks are partial (21 x 13).
  for (const auto& [w, h] : {std::pair{32, 32}, std::pair{21, 13}}) {
    const Case c = make(w, h, [](int, int) { return 3; });
    EXPECT_NEAR(multiscale(c, 3), 7.0 * plain(c), 1e-6 * plain(c)) << w << "x" << h;
  }
}

TEST(MultiscaleError, AnErrorThatAveragingRemovesCountsAsAtFullResolution) {
  // A checkerboard cancels in every 2x2 block: the levels below add nothing, so E is a third of it.
  const Case checker = make(32, 32, [](int x, int y) { return (x + y) % 2 ? 4 : -4; });
  EXPECT_NEAR(multiscale(checker, 3), plain(checker) / 3, 1e-9);
  // Noise independent from texel to texel loses 4x its energy a level, which 4^m gives back: E near its
  // full-resolution error.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> noise(-20, 20);
  const Case noisy = make(256, 256, [&](int, int) { return noise(rng); });
  EXPECT_NEAR(multiscale(noisy, 3) / plain(noisy), 1.0, 0.1);
}

TEST(MultiscaleError, UncoveredTexelsCountOnlyThroughTheBlocksTheyShareWithCoveredOnes) {
  // Only texel (0, 0) is covered; the error sits on its 2x2 neighbour (1, 1): level 0 sees nothing, level
  // 1 sees the block's mean (error / 4 on a block of weight 1), level 2 the 4x4 block's (error / 16).
  Case c = make(8, 8, [](int x, int y) { return x == 1 && y == 1 ? 16 : 0; });
  std::fill(c.weights.begin(), c.weights.end(), 0.0f);
  c.weights[0] = 1.0f;
  EXPECT_DOUBLE_EQ(plain(c), 0.0);
  EXPECT_NEAR(multiscale(c, 3), (0 + 4 * 4.0 * 4.0 + 16 * 1.0 * 1.0) / 3.0, 1e-9);
}

// E from its definition (weighted_error.h), block by block in double: the reference for both of the
// implementation's paths (whole 4x4 blocks, and any rectangle).
double defined_error(const Pixels& px, const std::vector<std::uint8_t>& decoded, int pitch, const std::vector<float>& weights, int x0, int y0, int w,
                     int h, int levels) {
  const int c = px.channels;
  double total = 0;
  for (int m = 0; m < levels; ++m) {
    const int side = 1 << m;
    double level = 0;
    for (int by = 0; by < h; by += side)
      for (int bx = 0; bx < w; bx += side) {
        double weight = 0, n = 0, diff[4] = {};
        for (int y = by; y < std::min(h, by + side); ++y)
          for (int x = bx; x < std::min(w, bx + side); ++x) {
            const std::size_t texel = std::size_t(y0 + y) * std::size_t(px.width) + std::size_t(x0 + x);
            weight += weights[texel], n += 1;
            for (int k = 0; k < c; ++k)
              diff[k] += double(decoded[(std::size_t(y) * std::size_t(pitch) + std::size_t(x)) * std::size_t(c) + std::size_t(k)]) -
                         double(px.data[texel * std::size_t(c) + std::size_t(k)]);
          }
        double sq = 0;
        for (int k = 0; k < c; ++k) sq += (diff[k] / n) * (diff[k] / n);
        level += weight * sq / c;
      }
    total += double(1 << (2 * m)) * level;
  }
  return total / levels;
}

TEST(MultiscaleError, EqualsItsDefinitionOnEveryShapeOfRectangle) {
  // Random texels and weights; rectangles of whole blocks and not, one texel, and one smaller than the
  // last level's block (whose further levels repeat its single block), inside a larger image, read from a
  // wider buffer; 1 to 4 channels, 1 to 9 levels. A meter reused from rectangle to rectangle, as the
  // ladder's workers use it, agrees too.
  std::mt19937 rng(11);
  for (int channels = 1; channels <= 4; ++channels) {
    Pixels px{70, 50, channels, std::vector<std::uint8_t>(std::size_t(70 * 50 * channels))};
    for (auto& v : px.data) v = std::uint8_t(rng() & 255);
    std::vector<float> weights(70 * 50);
    for (auto& v : weights) v = float(rng() % 1000) / 250.0f;
    for (const int levels : {1, 2, 3, 4, 9}) {
      RectangleError reused(px, weights, levels);
      for (const auto& [w, h] : {std::pair{32, 32}, std::pair{36, 20}, std::pair{21, 13}, std::pair{1, 1}, std::pair{34, 17}, std::pair{6, 3}}) {
        const int pitch = w + 3;
        std::vector<std::uint8_t> decoded(std::size_t(pitch * h * channels));
        for (auto& v : decoded) v = std::uint8_t(rng() & 255);
        const double expected = defined_error(px, decoded, pitch, weights, 5, 7, w, h, levels);
        EXPECT_NEAR(multiscale_squared_error(decoded.data(), px, weights, 5, 7, w, h, pitch, levels), expected, 1e-6 * expected)
            << channels << " channels, " << w << "x" << h << ", " << levels << " levels";
        reused.select(5, 7, w, h);
        EXPECT_NEAR(reused(decoded.data(), pitch), expected, 1e-6 * expected) << "reused: " << channels << " channels, " << w << "x" << h << ", " << levels;
      }
    }
  }
}

}  // namespace
}  // namespace texmesh
