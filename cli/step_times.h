// Where a command's time went, for --verbose: the wall time of each progress step, steps of the same name
// summed in the order they first ran, and what no step covered; then the steps that ran on another
// thread beside those (their time overlaps the table's, so it is not in the total).
#pragma once

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

namespace texmesh::cli {

class StepTimes {
 public:
  using Clock = std::chrono::steady_clock;

  // A step begins at `now`; one still open ends there (libraries may begin a step without ending the last).
  void begin(std::string_view step, Clock::time_point now);
  // The open step, if any, ends at `now`.
  void end(Clock::time_point now);
  // A step that ran beside the others for `seconds`.
  void beside(std::string_view step, double seconds);
  // One line per step, "  <step>  <seconds> s  <share of total>%", then the time outside every step, for
  // a command that has run `total_seconds` (the user's clock); the open step ends at `now` first.
  std::string table(double total_seconds, Clock::time_point now);

 private:
  struct Step {
    std::string name;
    double seconds = 0;
    int runs = 0;
  };
  std::vector<Step> steps_, beside_;
  std::size_t open_ = 0;  // index into steps_ + 1; 0 when none is open
  Clock::time_point started_{};
};

}  // namespace texmesh::cli
