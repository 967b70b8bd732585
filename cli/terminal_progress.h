// Progress on the terminal: one self-rewriting line on stderr when it is a TTY, nothing otherwise.
// Notices are printed in both cases unless quiet; with `step_times`, the wall time of every step when the
// command ends (StepTimes). Every update checks whether the user pressed Ctrl-C.
#pragma once

#include <chrono>
#include <string>

#include "step_times.h"
#include "texmesh/progress.h"

namespace texmesh::cli {

class TerminalProgress final : public Progress {
 public:
  explicit TerminalProgress(bool quiet, bool step_times = false);
  ~TerminalProgress() override;

  void begin(std::string_view step, std::uint64_t total) override;
  void advance(std::uint64_t done) override;
  void end() override;
  void notice(std::string_view message) override;
  void step_beside(std::string_view step, double seconds) override;

 private:
  void draw(bool force);
  void clear_line();

  bool show_;
  bool quiet_;
  bool step_times_;
  StepTimes times_;
  std::string step_;
  std::uint64_t total_ = 0;
  std::uint64_t done_ = 0;
  bool line_dirty_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
  std::chrono::steady_clock::time_point step_start_{};
};

// Installs SIGINT/SIGTERM handlers that ask running work to stop (see TerminalProgress::advance).
void install_cancel_handlers();
bool cancel_requested();

}  // namespace texmesh::cli
