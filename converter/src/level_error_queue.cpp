#include "level_error_queue.h"

#include <algorithm>
#include <chrono>

#include "parallel.h"

namespace texmesh {

LevelErrorQueue::LevelErrorQueue(const std::vector<float>& positions, std::vector<std::uint32_t> original, std::size_t samples, int threads)
    : positions_(positions), threads_(hardware_threads(threads)) {
  job_.start([this, original = std::move(original), samples]() mutable { measure_as_levels_come(std::move(original), samples); });
}

LevelErrorQueue::~LevelErrorQueue() { stop(); }

void LevelErrorQueue::stop() {
  std::lock_guard<std::mutex> guard(lock_);
  stopped_ = true;
  arrived_.notify_all();
}

void LevelErrorQueue::add(std::size_t level, std::vector<std::uint32_t> triangles) {
  std::lock_guard<std::mutex> guard(lock_);
  waiting_.emplace_back(level, std::move(triangles));
  arrived_.notify_all();
}

void LevelErrorQueue::measure_as_levels_come(std::vector<std::uint32_t> original, std::size_t samples) {
  struct CloseCrew {  // however this ends, the helpers are let go
    WorkCrew& crew;
    ~CloseCrew() { crew.close(); }
  } close_crew{crew_};
  meter_.emplace(positions_, original, samples, threads_);
  std::unique_lock<std::mutex> guard(lock_);
  for (;;) {
    arrived_.wait(guard, [&] { return stopped_ || all_added_ || !waiting_.empty(); });
    if (stopped_ || waiting_.empty()) return;
    auto [level, triangles] = std::move(waiting_.front());
    waiting_.pop_front();
    guard.unlock();
    const SurfaceError error = meter_->measure(positions_, triangles, crew_);
    guard.lock();
    measured_[level] = error;
  }
}

std::vector<SurfaceError> LevelErrorQueue::finish(std::size_t levels, Progress& progress) {
  {
    std::lock_guard<std::mutex> guard(lock_);
    all_added_ = true;
    arrived_.notify_all();
  }
  // Every other core joins the measurement under way and the ones after it, this thread among them (it
  // asks `progress` between loops, so a stop is seen within a level's few loops).
  run_side_by_side(std::size_t(std::max(1, threads_ - 1)), [&](std::size_t k) {
    try {
      while (crew_.help(std::chrono::milliseconds(100)))
        if (k == 0) progress.advance(0);
    } catch (...) {
      stop();
      throw;
    }
  });
  job_.wait(progress);
  job_.rethrow_failure();
  std::vector<SurfaceError> errors(levels);
  for (const auto& [level, error] : measured_) errors.at(level) = error;
  return errors;
}

}  // namespace texmesh
