// The Progress of work running on another thread: Progress objects are not thread-safe, so this one
// keeps the steps' durations and the notices, and hands them to the real one when the work has ended.
#pragma once

#include <atomic>
#include <chrono>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "texmesh/progress.h"
#include "texmesh/user_error.h"

namespace texmesh {

class RecordedProgress final : public Progress {
 public:
  void begin(std::string_view step, std::uint64_t) override {
    stop_if_asked();
    step_ = std::string(step);
    started_ = std::chrono::steady_clock::now();
  }
  void advance(std::uint64_t) override { stop_if_asked(); }
  void end() override {
    if (!step_.empty()) steps_.emplace_back(std::move(step_), std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
    step_.clear();
  }
  void notice(std::string_view message) override { notices_.emplace_back(message); }

  // From any thread: the work's next begin or advance throws Cancelled.
  void ask_to_stop() { stop_ = true; }

  // Once the work has ended (joined): its notices, then its steps, to `to`.
  void hand_over(Progress& to) {
    for (const std::string& n : notices_) to.notice(n);
    for (const auto& [step, seconds] : steps_) to.step_beside(step, seconds);
    notices_.clear();
    steps_.clear();
  }

 private:
  void stop_if_asked() const {
    if (stop_) throw Cancelled();
  }
  std::atomic<bool> stop_{false};
  std::string step_;
  std::chrono::steady_clock::time_point started_;
  std::vector<std::pair<std::string, double>> steps_;
  std::vector<std::string> notices_;
};

}  // namespace texmesh
