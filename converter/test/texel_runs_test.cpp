#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <limits>
#include <set>
#include <utility>

#include "texel_runs.h"
#include "texels_by_centre.h"

namespace texmesh {
namespace {

using Texels = std::multiset<std::pair<long, long>>;  // (y, x), unwrapped; a corner may repeat a centre

Texels tested_one_by_one(int width, int height, const UvTriangle& t) {
  Texels out;
  for_each_texel_by_centre(width, height, t, [&](long x, long y) { out.insert({y, x}); });
  return out;
}

Texels from_runs(int width, int height, const UvTriangle& t) {
  Texels out;
  int corners = 0;
  long previous_row = std::numeric_limits<long>::min();
  for_each_texel_run(
      width, height, t,
      [&](long x, long y) {
        out.insert({y, x});
        ++corners;
      },
      [&](long y, long begin, long end) {
        EXPECT_EQ(corners, 3) << "the corners come first";
        EXPECT_LT(begin, end) << "a run is never empty";
        EXPECT_GT(y, previous_row) << "one run a row, rows in order";
        previous_row = y;
        for (long x = begin; x < end; ++x) out.insert({y, x});
      });
  EXPECT_EQ(corners, 3);
  return out;
}

TEST(TexelRuns, HoldExactlyTheCentresTheEdgeTestsAccept) {
  std::mt19937 random(20261225);
  std::uniform_real_distribution<double> anywhere(-1.5, 2.5), near(-0.02, 0.02), unit(0, 1);
  std::uniform_int_distribution<int> side(1, 96), on_grid(-40, 200);
  int with_texels = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int width = side(random), height = side(random);
    UvTriangle t{};
    switch (trial % 5) {
      case 0:  // anywhere, wrapping included
        for (int k = 0; k < 3; ++k) t.u[k] = anywhere(random), t.v[k] = anywhere(random);
        break;
      case 1:  // small, as a scan's triangles are
        t.u[0] = unit(random), t.v[0] = unit(random);
        for (int k = 1; k < 3; ++k) t.u[k] = t.u[0] + near(random), t.v[k] = t.v[0] + near(random);
        break;
      case 2:  // corners on texel centres and edges: the tests' ties
        for (int k = 0; k < 3; ++k) t.u[k] = on_grid(random) * 0.5 / width, t.v[k] = on_grid(random) * 0.5 / height;
        break;
      case 3:  // slivers: a corner almost on the opposite edge
        for (int k = 0; k < 2; ++k) t.u[k] = unit(random), t.v[k] = unit(random);
        {
          const double s = unit(random);
          t.u[2] = t.u[0] + s * (t.u[1] - t.u[0]) + 1e-9 * near(random);
          t.v[2] = t.v[0] + s * (t.v[1] - t.v[0]) + 1e-9 * near(random);
        }
        break;
      default:  // an edge along a row or a column
        for (int k = 0; k < 3; ++k) t.u[k] = unit(random), t.v[k] = unit(random);
        (trial % 2 ? t.u[1] : t.v[1]) = (trial % 2 ? t.u[0] : t.v[0]);
        break;
    }
    const Texels expected = tested_one_by_one(width, height, t);
    ASSERT_EQ(from_runs(width, height, t), expected) << "trial " << trial << ", " << width << "x" << height;
    with_texels += expected.size() > 3;
  }
  EXPECT_GT(with_texels, 5000) << "most triangles cover centres beyond their corners";
}

TEST(TexelRuns, ATriangleSpanningManyRepetitionsGivesItsCornersOnly) {
  const UvTriangle t{{0.1, 9.1, 0.1}, {0.1, 0.1, 9.1}};
  EXPECT_EQ(from_runs(16, 16, t).size(), 3u);
}

TEST(TexelRuns, WrapTexelFoldsEveryCoordinateIntoTheTexture) {
  EXPECT_EQ(wrap_texel(5, 16), 5);
  EXPECT_EQ(wrap_texel(16, 16), 0);
  EXPECT_EQ(wrap_texel(-1, 16), 15);
  EXPECT_EQ(wrap_texel(-33, 16), 15);
}

}  // namespace
}  // namespace texmesh
