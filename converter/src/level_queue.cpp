#include "level_queue.h"

#include <algorithm>
#include <chrono>

#include <meshoptimizer.h>

#include "parallel.h"

namespace texmesh {

LevelQueue::LevelQueue(const std::vector<float>& positions, std::vector<std::uint32_t> original, std::size_t samples, int threads,
                       WorkerLimit* shared_cores)
    : positions_(positions), threads_(hardware_threads(threads)), shared_cores_(shared_cores) {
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

void LevelQueue::order_for_the_vertex_cache(std::vector<std::vector<std::uint32_t>>& per_primitive) const {
  for (auto& indices : per_primitive)
    if (!indices.empty()) meshopt_optimizeVertexCache(indices.data(), indices.data(), indices.size(), positions_.size() / 3);
}

bool LevelQueue::order_one(std::unique_lock<std::mutex>& guard) {
  if (unordered_.empty()) return false;
  const std::size_t level = unordered_.front();
  unordered_.pop_front();
  std::vector<std::vector<std::uint32_t>> triangles = std::move(done_[level].cacheOrder);
  guard.unlock();
  order_for_the_vertex_cache(triangles);
  guard.lock();
  done_[level].cacheOrder = std::move(triangles);
  return true;
}

void LevelQueue::work_as_levels_come(std::vector<std::uint32_t> original, std::size_t samples) {
  struct CloseCrew {  // however this ends, the helpers are let go
    WorkCrew& crew;
    ~CloseCrew() { crew.close(); }
  } close_crew{crew_};
  {
    const WorkerTurn turn(shared_cores_, Turn::Urgent);
    meter_.emplace(positions_, original, samples, threads_);
  }
  std::unique_lock<std::mutex> guard(lock_);
  for (;;) {
    arrived_.wait(guard, [&] { return stopped_ || all_added_ || !waiting_.empty() || !unordered_.empty(); });
    if (stopped_) return;
    if (waiting_.empty()) {  // nothing to measure: order a measured level, if one is left
      if (order_one(guard)) continue;
      return;  // all added, all measured and all ordering taken
    }
    auto [level, per_primitive] = std::move(waiting_.front());
    waiting_.pop_front();
    guard.unlock();
    std::vector<std::uint32_t> all;
    for (const auto& p : per_primitive) all.insert(all.end(), p.begin(), p.end());
    QueuedLevel done;
    {
      const WorkerTurn turn(shared_cores_, Turn::Urgent);
      done.error = meter_->measure_level(positions_, all, crew_);
    }
    done.cacheOrder = std::move(per_primitive);  // ordered by whichever thread is free first
    guard.lock();
    done_[level] = std::move(done);
    unordered_.push_back(level);
  }
}

std::vector<QueuedLevel> LevelQueue::finish(std::size_t levels, Progress& progress) {
  {
    std::lock_guard<std::mutex> guard(lock_);
    all_added_ = true;
    arrived_.notify_all();
  }
  // Every other core, this thread among them, orders the levels measured so far for the vertex cache and
  // joins the measurement under way (it asks `progress` between tasks, so a stop is seen within a level's
  // few loops). A helper looks for a level to order between loops of the measurement.
  run_side_by_side(std::size_t(std::max(1, threads_ - 1)), [&](std::size_t k) {
    try {
      for (;;) {
        {
          std::unique_lock<std::mutex> guard(lock_);
          if (stopped_) return;
          if (order_one(guard)) continue;
        }
        // Closed: the queue's thread has ended, with nothing left to order (or failed, rethrown below).
        if (!crew_.help(std::chrono::milliseconds(1))) return;
        if (k == 0) progress.advance(0);
      }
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
