// The texture's embedded stream (progressive_stream.h): its order on hand-made prefixes, and a stream
// built from a texture, edge tiles that are not whole MCUs and unused tiles included.
#include "progressive_stream.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "texmesh/jpeg_codec.h"
#include "weighted_error.h"

namespace texmesh {
namespace {

TEST(StreamOrder, FollowsEachTilesHullAndMergesByGainPerByte) {
  // Tile 0: each prefix buys less per byte than the one before (9, 0.5, 0.13), all on its hull. Tile 1:
  // its first prefix buys less per byte (0.2) than the second would after it (2.3), so it lies above the
  // hull and the step goes from the fallback straight to the second; its third lowers nothing.
  const std::vector<std::vector<std::uint32_t>> bytes{{100, 200, 500}, {50, 400, 600}, {10}};
  const std::vector<std::vector<double>> errors{{100, 50, 10}, {990, 200, 200}, {1}};
  const std::vector<double> fallback{1000, 1000, 5};
  const std::vector<StreamStep> steps = stream_order(bytes, errors, fallback, {1, 1, 0});
  // In gain per byte: tile 0's first (9), tile 1's (800 / 400 = 2), tile 0's others; tile 2 is not used.
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].tile, 0u);
  EXPECT_EQ(steps[0].scans, 1u);
  EXPECT_EQ(steps[0].bytes, 100u);
  EXPECT_EQ(steps[1].tile, 1u);
  EXPECT_EQ(steps[1].scans, 2u);
  EXPECT_EQ(steps[1].bytes, 400u);
  EXPECT_EQ(steps[1].distortion, 200);
  EXPECT_EQ(steps[2].tile, 0u);
  EXPECT_EQ(steps[2].scans, 2u);
  EXPECT_EQ(steps[3].tile, 0u);
  EXPECT_EQ(steps[3].scans, 3u);
  EXPECT_EQ(steps[3].bytes, 300u);
}

TEST(StreamOrder, DropsAPointBelowTheLineOfItsNeighbours) {
  // 100 bytes buy 100, 200 bytes buy 800: the first prefix is not on the hull.
  const std::vector<StreamStep> steps = stream_order({{100, 200}}, {{900, 200}}, {1000}, {1});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].scans, 2u);
  EXPECT_EQ(steps[0].bytes, 200u);
}

Pixels pattern(int width, int height) {
  Pixels px{width, height, 3, std::vector<std::uint8_t>(std::size_t(width * height * 3))};
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> noise(-25, 25);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c)
        px.data[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3 + std::size_t(c)] =
            std::uint8_t(std::clamp((x * 5 + y * 3 * (c + 1)) % 256 + ((x / 7) % 2) * 40 + noise(rng), 0, 255));
  return px;
}

TEST(ProgressiveStream, EveryUsedTileInItsOrderAndDecodable) {
  // 90 x 64 in 32 x 32 tiles: the last column is 26 texels wide, not whole MCUs; tile 1 is not used.
  const Pixels px = pattern(90, 64);
  StreamJob job;
  job.pixels = &px;
  job.grid = {90, 64, 32, 32, 3, 2};
  job.used = {1, 0, 1, 1, 1, 1};
  const std::vector<float> weights(90 * 64, 1.0f);
  job.weights = &weights;
  // The fallback: every texel mid-grey.
  const std::vector<std::uint8_t> grey(90 * 64 * 3, 128);
  for (int t = 0; t < 6; ++t) {
    const int x = t % 3, y = t / 3;
    job.fallbackDistortions.push_back(multiscale_squared_error(grey.data(), px, weights, job.grid.x0(x), job.grid.y0(y), job.grid.w(x), job.grid.h(y), 90));
  }
  job.coding = {90, {}, {}, false};
  job.threads = 2;
  const ProgressiveStream s = build_progressive_stream(job);
  EXPECT_EQ(s.strips.size(), 3u);  // the four whole tiles in one strip, the two edge tiles alone

  std::map<std::uint32_t, std::uint32_t> scans_so_far, bytes_so_far;
  std::map<std::uint32_t, double> error_now;
  double last_gain = INFINITY;
  for (const StreamStep& step : s.steps) {
    ASSERT_TRUE(job.used[step.tile]);
    EXPECT_GT(step.scans, scans_so_far[step.tile]);
    // Distortions as the tables store them (float32), so a reader's gains fall in the very order.
    auto stored = [](double e) { return double(float(e)); };
    EXPECT_EQ(step.distortion, stored(s.prefixErrors[step.tile][step.scans - 1]));
    bytes_so_far[step.tile] += step.bytes;
    EXPECT_EQ(bytes_so_far[step.tile], s.prefixBytes[step.tile][step.scans - 1]);
    const double before = error_now.count(step.tile) ? error_now[step.tile] : stored(job.fallbackDistortions[step.tile]);
    EXPECT_LT(step.distortion, before);
    const double gain = (before - step.distortion) / step.bytes;
    EXPECT_LE(gain, last_gain);
    last_gain = gain;
    scans_so_far[step.tile] = step.scans;
    error_now[step.tile] = step.distortion;
  }
  EXPECT_EQ(scans_so_far.size(), 5u);
  // Each tile's last step is its whole stream here (every scan lowers the error of a noisy texture),
  // and that decodes to the tile.
  JpegDecoder decoder;
  for (const auto& [t, scans] : scans_so_far) {
    int w = 0, h = 0;
    decoder.decode(s.tile_prefix(t, scans), 3, w, h);
    EXPECT_EQ(w, job.grid.w(int(t) % 3));
    EXPECT_EQ(h, 32);
    EXPECT_EQ(scans, s.strips[s.stripOf[t]].scanMarkers.size());
    EXPECT_LT(error_now[t], job.fallbackDistortions[t] / 5);
  }
}

}  // namespace
}  // namespace texmesh
