#include "level_queue.h"

#include <algorithm>
#include <chrono>

#include <meshoptimizer.h>

#include "parallel.h"

namespace texmesh {

LevelQueue::LevelQueue(const std::vector<float>& positions, std::vector<std::uint32_t> original, std::size_t samples, int threads)
    : positions_(positions), threads_(hardware_threads(threads)) {
  job_.start([this, original = std::move(original), samples]() mutable { work_as_levels_come(std::move(original), samples); });
}

LevelQueue::~LevelQueue() { stop(); }

void LevelQueue::stop() {
  std::lock_guard<std::mutex> guard(lock_);
  stopped_ = true;
  arrived_.notify_all();
}

void LevelQueue::add(std::size_t level, std::vector<std::vector<std::uint32_t>> triangles) {
  std::lock_guard<std::mutex> guard(lock_);
  waiting_.emplace_back(level, std::move(triangles));
  arrived_.notify_all();
}

void LevelQueue::work_as_levels_come(std::vector<std::uint32_t> original, std::size_t samples) {
  struct CloseCrew {  // however this ends, the helpers are let go
    WorkCrew& crew;
    ~CloseCrew() { crew.close(); }
  } close_crew{crew_};
  meter_.emplace(positions_, original, samples, threads_);
  std::unique_lock<std::mutex> guard(lock_);
  for (;;) {
    arrived_.wait(guard, [&] { return stopped_ || all_added_ || !waiting_.empty(); });
    if (stopped_ || waiting_.empty()) return;
    auto [level, per_primitive] = std::move(waiting_.front());
    waiting_.pop_front();
    guard.unlock();
    QueuedLevel done;
    std::vector<std::uint32_t> all;
    for (const auto& p : per_primitive) all.insert(all.end(), p.begin(), p.end());
    done.error = meter_->measure_level(positions_, all, crew_);
    for (auto& indices : per_primitive)
      if (!indices.empty()) meshopt_optimizeVertexCache(indices.data(), indices.data(), indices.size(), positions_.size() / 3);
    done.cacheOrder = std::move(per_primitive);
    guard.lock();
    done_[level] = std::move(done);
  }
}

std::vector<QueuedLevel> LevelQueue::finish(std::size_t levels, Progress& progress) {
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
  std::vector<QueuedLevel> out(levels);
  for (auto& [level, done] : done_) out.at(level) = std::move(done);
  return out;
}

}  // namespace texmesh
