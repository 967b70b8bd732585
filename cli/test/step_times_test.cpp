// --verbose's table: steps summed by name in first-run order, a step left open closed by the next, and
// the time no step covered.
#include "step_times.h"

#include <gtest/gtest.h>

namespace texmesh::cli {
namespace {

using namespace std::chrono_literals;

TEST(StepTimes, SumsStepsByNameAndShowsTheTimeOutsideThem) {
  StepTimes times;
  const auto t0 = StepTimes::Clock::time_point{};
  times.begin("reading", t0);
  times.end(t0 + 100ms);
  times.begin("encoding tiles", t0 + 150ms);  // 50 ms between the steps
  times.end(t0 + 450ms);
  times.begin("reading", t0 + 450ms);
  times.begin("checking", t0 + 500ms);  // "reading" never ended: the next step closes it
  const std::string table = times.table(1.0, t0 + 700ms);  // and the table closes "checking"
  EXPECT_NE(table.find("reading (2x)                       0.150 s  15.0%"), std::string::npos) << table;
  EXPECT_NE(table.find("encoding tiles                     0.300 s  30.0%"), std::string::npos) << table;
  EXPECT_NE(table.find("checking                           0.200 s  20.0%"), std::string::npos) << table;
  EXPECT_NE(table.find("outside the steps                  0.350 s  35.0%"), std::string::npos) << table;
  EXPECT_NE(table.find("total, since the process started   1.000 s"), std::string::npos) << table;
  EXPECT_LT(table.find("reading"), table.find("encoding tiles"));
  EXPECT_LT(table.find("encoding tiles"), table.find("checking"));
}

TEST(StepTimes, StepsBesideTheOthersAreListedApartAndNotInTheTotal) {
  StepTimes times;
  const auto t0 = StepTimes::Clock::time_point{};
  times.begin("levels of detail", t0);
  times.end(t0 + 600ms);
  times.beside("encoding tiles", 0.5);
  times.beside("encoding tiles", 0.25);
  times.beside("texel weights", 0.1);
  const std::string table = times.table(1.0, t0 + 1s);
  EXPECT_NE(table.find("outside the steps                  0.400 s  40.0%"), std::string::npos) << table << "beside steps are not subtracted";
  const std::size_t total = table.find("total, since the process started   1.000 s"), heading = table.find("beside the steps above, on another thread:");
  ASSERT_NE(total, std::string::npos) << table;
  ASSERT_NE(heading, std::string::npos) << table;
  EXPECT_LT(total, heading);
  EXPECT_NE(table.find("    encoding tiles (2x)              0.750 s\n", heading), std::string::npos) << table;
  EXPECT_NE(table.find("    texel weights                    0.100 s\n", heading), std::string::npos) << table;
  EXPECT_EQ(StepTimes{}.table(1.0, t0).find("beside"), std::string::npos) << "no heading without such steps";
}

TEST(StepTimes, AnEndWithoutABeginChangesNothing) {
  StepTimes times;
  const auto t0 = StepTimes::Clock::time_point{};
  times.end(t0 + 1s);
  const std::string table = times.table(0.5, t0 + 2s);
  EXPECT_NE(table.find("outside the steps                  0.500 s 100.0%"), std::string::npos) << table;
}

}  // namespace
}  // namespace texmesh::cli
