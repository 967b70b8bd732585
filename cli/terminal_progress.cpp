#include "terminal_progress.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "process_clock.h"
#include "texmesh/user_error.h"

namespace texmesh::cli {
namespace {

volatile std::sig_atomic_t g_cancel = 0;

void on_signal(int sig) {
  if (g_cancel) {  // a second Ctrl-C: stop at once (the staging folder is removed by the next run)
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
  g_cancel = 1;
}

}  // namespace

void install_cancel_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool cancel_requested() { return g_cancel != 0; }

TerminalProgress::TerminalProgress(bool quiet, bool step_times)
    : show_(!quiet && isatty(STDERR_FILENO)), quiet_(quiet), step_times_(step_times) {}

TerminalProgress::~TerminalProgress() {
  clear_line();
  if (step_times_)
    std::fprintf(stderr, "texmesh-gltf: time per step:\n%s",
                 times_.table(seconds_since_process_start(), std::chrono::steady_clock::now()).c_str());
}

void TerminalProgress::begin(std::string_view step, std::uint64_t total) {
  if (cancel_requested()) throw Cancelled();
  step_ = std::string(step);
  total_ = total;
  done_ = 0;
  step_start_ = std::chrono::steady_clock::now();
  if (step_times_) times_.begin(step_, step_start_);
  draw(true);
}

void TerminalProgress::advance(std::uint64_t done) {
  if (cancel_requested()) throw Cancelled();
  done_ = done;
  draw(false);
}

void TerminalProgress::end() {
  if (cancel_requested()) throw Cancelled();
  done_ = total_;
  if (step_times_) times_.end(std::chrono::steady_clock::now());
}

void TerminalProgress::notice(std::string_view message) {
  if (quiet_) return;
  clear_line();
  std::fprintf(stderr, "texmesh-gltf: notice: %.*s\n", int(message.size()), message.data());
  draw(true);
}

void TerminalProgress::step_beside(std::string_view step, double seconds) {
  if (step_times_) times_.beside(step, seconds);
}

void TerminalProgress::draw(bool force) {
  if (!show_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double seconds = std::chrono::duration<double>(now - step_start_).count();
  if (total_ > 0)
    std::fprintf(stderr, "\r\033[K%s %3.0f%%  %.1fs", step_.c_str(), 100.0 * double(done_) / double(total_), seconds);
  else
    std::fprintf(stderr, "\r\033[K%s ...  %.1fs", step_.c_str(), seconds);
  std::fflush(stderr);
  line_dirty_ = true;
}

void TerminalProgress::clear_line() {
  if (!show_ || !line_dirty_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  line_dirty_ = false;
}

}  // namespace texmesh::cli
