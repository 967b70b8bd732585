// resize_to_fit: whole factors the plain mean of each block, any other a widened cubic (its quality
// against Lanczos-3: tests/integration/reduction_quality_test.cpp).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace texmesh
