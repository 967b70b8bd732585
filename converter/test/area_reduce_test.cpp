// resize_to_fit: whole factors the plain mean of each block, any other a widened cubic (its quality
// against Lanczos-3: tests/integration/reduction_quality_test.cpp).
#include <gtest/gtest.h>

#include <random>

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

TEST(AreaReduce, TheVectorisedFilterDownTheColumnsAddsWhatThePortableLoopAdds) {
#if defined(__x86_64__)
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2, so the reduction uses only the portable loop";
  std::mt19937 random(7);
  std::uniform_int_distribution<int> byte(0, 255), weight(-4000, 16384);
  // Lengths below, at and around the 16-texel step, and a row's worth with a tail.
  for (std::size_t n : {0, 1, 15, 16, 17, 31, 100, 3077}) {
    std::vector<std::uint8_t> a(n), b(n);
    std::vector<std::int32_t> start(n);
    for (std::size_t i = 0; i < n; ++i) a[i] = std::uint8_t(byte(random)), b[i] = std::uint8_t(byte(random)), start[i] = weight(random) * 100;
    for (int trial = 0; trial < 4; ++trial) {
      const auto wa = std::int16_t(weight(random)), wb = std::int16_t(trial == 3 ? 0 : weight(random));
      std::vector<std::int32_t> portable = start, vectorised = start;
      detail::add_two_rows_any(portable.data(), a.data(), b.data(), wa, wb, n);
      detail::add_two_rows_avx2(vectorised.data(), a.data(), b.data(), wa, wb, n);
      ASSERT_EQ(vectorised, portable) << n << " texels, weights " << wa << " and " << wb;
    }
  }
#else
  GTEST_SKIP() << "the vectorised filter is for x86-64 only";
#endif
}

}  // namespace
}  // namespace texmesh
