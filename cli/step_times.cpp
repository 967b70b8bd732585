#include "step_times.h"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace texmesh::cli {

namespace {

// The step of that name, added at the end the first time it runs.
template <typename Step>
std::size_t step_named(std::vector<Step>& steps, std::string_view name) {
  auto it = std::find_if(steps.begin(), steps.end(), [&](const Step& s) { return s.name == name; });
  if (it == steps.end()) it = steps.insert(steps.end(), Step{std::string(name), 0, 0});
  ++it->runs;
  return std::size_t(it - steps.begin());
}

}  // namespace

void StepTimes::begin(std::string_view step, Clock::time_point now) {
  end(now);
  open_ = step_named(steps_, step) + 1;
  started_ = now;
}

void StepTimes::end(Clock::time_point now) {
  if (!open_) return;
  steps_[open_ - 1].seconds += std::chrono::duration<double>(now - started_).count();
  open_ = 0;
}

void StepTimes::beside(std::string_view step, double seconds) { beside_[step_named(beside_, step)].seconds += seconds; }

std::string StepTimes::table(double total_seconds, Clock::time_point now) {
  end(now);
  std::vector<std::pair<std::string, double>> rows;
  double in_steps = 0;
  for (const Step& s : steps_) {
    rows.emplace_back(s.runs > 1 ? s.name + " (" + std::to_string(s.runs) + "x)" : s.name, s.seconds);
    in_steps += s.seconds;
  }
  rows.emplace_back("outside the steps", std::max(0.0, total_seconds - in_steps));
  std::vector<std::pair<std::string, double>> beside_rows;
  for (const Step& s : beside_) beside_rows.emplace_back("  " + (s.runs > 1 ? s.name + " (" + std::to_string(s.runs) + "x)" : s.name), s.seconds);
  const std::string total = "total, since the process started";
  std::size_t width = total.size();
  for (const auto* list : {&rows, &beside_rows})
    for (const auto& r : *list) width = std::max(width, r.first.size());
  std::string out;
  char line[512];
  for (const auto& [name, seconds] : rows) {
    const double share = total_seconds > 0 ? 100 * seconds / total_seconds : 0;
    std::snprintf(line, sizeof line, "  %-*s %7.3f s %5.1f%%\n", int(width), name.c_str(), seconds, share);
    out += line;
  }
  std::snprintf(line, sizeof line, "  %-*s %7.3f s\n", int(width), total.c_str(), total_seconds);
  out += line;
  if (!beside_rows.empty()) out += "  beside the steps above, on another thread:\n";
  for (const auto& [name, seconds] : beside_rows) {
    std::snprintf(line, sizeof line, "  %-*s %7.3f s\n", int(width), name.c_str(), seconds);
    out += line;
  }
  return out;
}

}  // namespace texmesh::cli
