// resize_to_fit: whole factors the plain mean of each block, any other a widened cubic (its quality
// against Lanczos-3: tests/integration/reduction_quality_test.cpp).
#include <gtest/gtest.h>

#include <random>

#include "cubic_passes.h"
#include "cubic_reduce.h"
#include "texmesh/image_io.h"

namespace texmesh {
namespace {

TEST(AreaReduce, AnIntegerFactorIsThePlainMeanOfEachBlock) {
  // 4 x 2 grey, halved: each output texel the mean of a 2 x 2 block.
  const Pixels in{4, 2, 1, {0, 10, 100, 200, 20, 30, 50, 250}};
  const Pixels out = resize_to_fit(in, 2);
  ASSERT_EQ(out.width, 2);
  ASSERT_EQ(out.height, 1);
  EXPECT_EQ(out.data, (std::vector<std::uint8_t>{15, 150}));
}

TEST(AreaReduce, AFractionalFactorFollowsARampWithoutBlurringItsEnds) {
  // A ramp across 1024 texels into 1000: every output is the ramp at its centre, to a level, and the
  // ramp's ends stay where they were (a box straddling texels at this factor would not blur a ramp, but
  // the cubic's weights must sum to one at the edges as well as inside).
  Pixels in{1024, 2, 1, std::vector<std::uint8_t>(1024 * 2)};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 1024; ++x) in.data[std::size_t(y * 1024 + x)] = std::uint8_t(x / 4);
  const Pixels out = resize_to_fit(in, 1000);
  ASSERT_EQ(out.width, 1000);
  ASSERT_EQ(out.height, 2);
  for (int x = 3; x < 997; ++x) {
    const double centre = (x + 0.5) * 1024.0 / 1000.0 - 0.5;
    EXPECT_NEAR(out.data[std::size_t(x)], (centre - 1.5) / 4, 1.0) << x;  // the source's mean over 4 texels steps
    EXPECT_EQ(out.data[std::size_t(x)], out.data[std::size_t(1000 + x)]);
  }
  EXPECT_LE(out.data[0], 1);
  EXPECT_GE(out.data[999], 254);
}

TEST(AreaReduce, KeepsTheMeanAndTheAspectAndReportsEveryRow) {
  Pixels in{1000, 30, 3, std::vector<std::uint8_t>(1000 * 30 * 3)};
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < in.data.size(); ++i) total += in.data[i] = std::uint8_t((i * 37) % 251);
  int last = 0;
  const Pixels out = resize_to_fit(in, 100, [&](int done, int rows) {
    EXPECT_GT(done, last);
    EXPECT_EQ(rows, 3);
    last = done;
  });
  ASSERT_EQ(out.width, 100);
  ASSERT_EQ(out.height, 3);
  EXPECT_EQ(last, 3);
  std::uint64_t reduced = 0;
  for (std::uint8_t v : out.data) reduced += v;
  EXPECT_NEAR(double(reduced) / double(out.data.size()), double(total) / double(in.data.size()), 0.5);
  // A fractional factor keeps the mean too.
  const Pixels fractional = resize_to_fit(in, 99);
  ASSERT_EQ(fractional.width, 99);
  std::uint64_t cubic = 0;
  for (std::uint8_t v : fractional.data) cubic += v;
  EXPECT_NEAR(double(cubic) / double(fractional.data.size()), double(total) / double(in.data.size()), 1.0);
  // Already small enough: unchanged.
  EXPECT_EQ(resize_to_fit(in, 1000).data, in.data);
}

TEST(AreaReduce, TheVectorisedCubicGivesThePortableBytes) {
#if defined(__x86_64__)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2, so the reduction uses only the portable loops";
  std::mt19937 random(7);
  // Every channel count; odd and even widths (the across pass pairs columns); sides below, at and past
  // the 32-value step of the pass down and the 16-row strip; factors from just over 1 to over 4; and a
  // width past one column block. Noise, so every tap and every clamp to a byte is exercised.
  const std::pair<int, int> sources[] = {{3, 2}, {17, 5}, {64, 40}, {101, 33}, {333, 71}, {1600, 20}};
  for (int channels = 1; channels <= 4; ++channels)
    for (const auto& [width, height] : sources) {
      Pixels in{width, height, channels, std::vector<std::uint8_t>(std::size_t(width * height * channels))};
      for (std::uint8_t& v : in.data) v = std::uint8_t(random() & 255);
      for (const double factor : {1.02, 1.5, 2.9, 4.3}) {
        const int w = std::max(1, int(width / factor)), h = std::max(1, int(height / factor));
        Pixels portable{w, h, channels, std::vector<std::uint8_t>(std::size_t(w * h * channels))}, vectorised = portable;
        detail::reduce_cubic_with(in, portable, {}, cubic::portable_passes(channels));
        detail::reduce_cubic_with(in, vectorised, {}, cubic::avx2_passes(channels));
        ASSERT_EQ(vectorised.data, portable.data) << width << "x" << height << "x" << channels << " to " << w << "x" << h;
      }
    }
#else
  GTEST_SKIP() << "the vectorised loops are for x86-64 only";
#endif
}

}  // namespace
}  // namespace texmesh
