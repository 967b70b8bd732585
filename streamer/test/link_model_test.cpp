#include <gtest/gtest.h>

#include "texmesh/tile_scheduler.h"

namespace texmesh {
namespace {

TEST(LinkModel, UsesTheInitialRateUntilItHasSamples) {
  const LinkModel m(50000, 8);
  EXPECT_DOUBLE_EQ(m.overhead(), 0);
  EXPECT_DOUBLE_EQ(m.seconds(100000, 4), 2.0);
}

TEST(LinkModel, SeparatesPerRequestOverheadFromRate) {
  // A link of 100 KB/s where every request costs 30 ms before its bytes flow.
  LinkModel m(1e6, 8);
  for (double bytes : {1000.0, 8000.0, 3000.0, 12000.0, 5000.0, 2000.0}) m.add(std::uint64_t(bytes), 0.03 + bytes / 100000);
  EXPECT_NEAR(m.overhead(), 0.03, 1e-6);
  EXPECT_NEAR(m.rate(), 100000, 1);
  // Many small requests cost more than their bytes alone say.
  EXPECT_NEAR(m.seconds(50000, 10), 10 * 0.03 + 0.5, 1e-5);
  EXPECT_NEAR(m.affordable(0.13), 10000, 0.1);
}

TEST(LinkModel, SimilarSizesFallBackToThroughput) {
  // All tiles near one size cannot tell overhead from rate: no overhead is invented.
  LinkModel m(1e6, 8);
  for (int i = 0; i < 6; ++i) m.add(4000 + std::uint64_t(i), 0.1);
  EXPECT_DOUBLE_EQ(m.overhead(), 0);
  EXPECT_NEAR(m.rate(), 40000, 100);
}

TEST(LinkModel, ForgetsSamplesOutsideItsWindow) {
  LinkModel m(1e6, 4);
  for (double bytes : {1000.0, 9000.0, 3000.0, 7000.0}) m.add(std::uint64_t(bytes), 0.05 + bytes / 20000);
  for (double bytes : {1000.0, 9000.0, 3000.0, 7000.0}) m.add(std::uint64_t(bytes), 0.01 + bytes / 200000);
  EXPECT_NEAR(m.overhead(), 0.01, 1e-6);
  EXPECT_NEAR(m.rate(), 200000, 1);
}

}  // namespace
}  // namespace texmesh
