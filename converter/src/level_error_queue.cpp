#include "level_error_queue.h"

#include "parallel.h"

namespace texmesh {

LevelErrorQueue::LevelErrorQueue(const std::vector<float>& positions, std::vector<std::uint32_t> original, std::size_t samples, int threads)
    : positions_(positions) {
  job_.start([this, original = std::move(original), samples, threads]() mutable { measure_as_levels_come(std::move(original), samples, threads); });
}

LevelErrorQueue::~LevelErrorQueue() { close(); }

void LevelErrorQueue::close() {
  std::lock_guard<std::mutex> guard(lock_);
  closed_ = true;
  arrived_.notify_all();
}

void LevelErrorQueue::add(std::size_t level, std::vector<std::uint32_t> triangles) {
  std::lock_guard<std::mutex> guard(lock_);
  waiting_.emplace_back(level, std::move(triangles));
  arrived_.notify_all();
}

void LevelErrorQueue::measure_as_levels_come(std::vector<std::uint32_t> original, std::size_t samples, int threads) {
  meter_.emplace(positions_, original, samples, threads);
  std::unique_lock<std::mutex> guard(lock_);
  for (;;) {
    arrived_.wait(guard, [&] { return closed_ || !waiting_.empty(); });
    if (closed_) return;  // what is left waits for finish, which has every core
    auto [level, triangles] = std::move(waiting_.front());
    waiting_.pop_front();
    guard.unlock();
    const SurfaceError error = meter_->measure(positions_, triangles, 1);
    guard.lock();
    measured_[level] = error;
  }
}

std::vector<SurfaceError> LevelErrorQueue::finish(std::size_t levels, Progress& progress) {
  close();
  job_.wait(progress);
  job_.rethrow_failure();
  std::vector<SurfaceError> errors(levels);
  for (const auto& [level, error] : measured_) errors.at(level) = error;
  std::vector<std::pair<std::size_t, std::vector<std::uint32_t>>> left(std::make_move_iterator(waiting_.begin()), std::make_move_iterator(waiting_.end()));
  waiting_.clear();
  // Side by side: each measurement's serial parts (its tree, its samples) overlap the others'.
  run_side_by_side(left.size(), [&](std::size_t k) { errors.at(left[k].first) = meter_->measure(positions_, left[k].second); });
  return errors;
}

}  // namespace texmesh
