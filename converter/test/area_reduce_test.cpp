// resize_to_fit's box filter: each output texel the mean of the source area it covers.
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

TEST(AreaReduce, AFractionalFactorWeighsEdgeTexelsByTheirShare) {
  // Three texels into two: each output covers one and a half source texels.
  const Pixels in{3, 1, 1, {0, 90, 180}};
  const Pixels out = resize_to_fit(in, 2);
  ASSERT_EQ(out.width, 2);
  EXPECT_EQ(out.data, (std::vector<std::uint8_t>{30, 150}));  // (0 + 90/2) / 1.5, (90/2 + 180) / 1.5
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
  // Already small enough: unchanged.
  EXPECT_EQ(resize_to_fit(in, 1000).data, in.data);
}

}  // namespace
}  // namespace texmesh
