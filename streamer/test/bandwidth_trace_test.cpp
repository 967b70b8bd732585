#include "texmesh/bandwidth_trace.h"

#include <gtest/gtest.h>

#include <fstream>

#include "../../converter/test/test_files.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

TEST(BandwidthTrace, TwoColumnIsPiecewiseConstantAndLoops) {
  test::TempDir dir;
  // 8 Mbit/s = 1 MB/s for 1 s, then 0 for 1 s, then 4 Mbit/s; the last sample lasts one interval.
  const auto p = dir.write("t", "10.0\t8\n11.0\t0\n12.0\t4\n");
  const BandwidthTrace t = BandwidthTrace::load(p);
  EXPECT_DOUBLE_EQ(t.duration(), 3.0);
  EXPECT_DOUBLE_EQ(t.rate_at(0.5), 1e6);
  EXPECT_DOUBLE_EQ(t.rate_at(1.5), 0);
  EXPECT_DOUBLE_EQ(t.rate_at(3.5), 1e6) << "loops";
  EXPECT_DOUBLE_EQ(t.transfer_end(0, 5e5), 0.5);
  EXPECT_DOUBLE_EQ(t.transfer_end(0.5, 1e6), 2.0 + 0.5e6 / 5e5) << "waits out the outage";
  EXPECT_DOUBLE_EQ(t.transfer_end(2.5, 5e5), 3.25) << "wraps into the next loop";
  EXPECT_DOUBLE_EQ(t.bytes_between(0, 3), 1.5e6);
  EXPECT_DOUBLE_EQ(t.mean_rate(0, 6), 0.5e6);
}

TEST(BandwidthTrace, MahimahiOpportunitiesBinToRates) {
  test::TempDir dir;
  std::string text;
  for (int ms = 0; ms < 100; ++ms) text += std::to_string(ms) + "\n" + std::to_string(ms) + "\n";  // 2 packets per ms for 100 ms
  text += "150\n";
  const BandwidthTrace t = BandwidthTrace::load(dir.write("m.down", text));
  EXPECT_DOUBLE_EQ(t.rate_at(0.05), 200 * 1500 / 0.1);
  EXPECT_DOUBLE_EQ(t.rate_at(0.15), 1500 / 0.1);
  EXPECT_DOUBLE_EQ(t.duration(), 0.2);
}

TEST(BandwidthTrace, BadFilesAreClearErrors) {
  test::TempDir dir;
  EXPECT_THROW(BandwidthTrace::load(dir.path() / "missing"), UserError);
  EXPECT_THROW(BandwidthTrace::load(dir.write("e", "\n\n")), UserError);
  EXPECT_THROW(BandwidthTrace::load(dir.write("x", "0 1\n1 abc\n")), UserError);
  EXPECT_THROW(BandwidthTrace::load(dir.write("z", "0 0\n5 0\n")), UserError) << "no data at all";
  EXPECT_THROW(BandwidthTrace::load(dir.write("d", "1 2\n0 2\n")), UserError) << "time goes back";
  EXPECT_THROW(BandwidthTrace::constant(0), UserError);
}

TEST(BandwidthTrace, EveryRealTraceLoads) {
  TEXMESH_REQUIRE_SHARED_DATA();
  std::size_t n = 0;
  for (const auto& dir : std::filesystem::directory_iterator(test::shared_data() / "traces")) {
    if (!dir.is_directory()) continue;
    for (const auto& f : std::filesystem::directory_iterator(dir)) {
      const std::string name = f.path().filename().string();
      if (name.find("LICENSE") != std::string::npos || name.find("COPYING") != std::string::npos || name.find("README") != std::string::npos) continue;
      const BandwidthTrace t = BandwidthTrace::load(f.path());
      EXPECT_GT(t.mean_rate(0, t.duration()), 0) << name;
      ++n;
    }
  }
  EXPECT_EQ(n, 20u);
}

}  // namespace
}  // namespace texmesh
