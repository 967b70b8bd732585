// What each coarser level needs once decimation has saved it, done on a thread of its own while
// decimation goes on: its triangles in vertex-cache order and its geometric error. The thread builds
// the error meter of the original surface, then measures each level decimation hands over, on one core
// (decimation has the other), and orders the measured ones when it has nothing to measure; when
// decimation ends, every other core orders what is measured and joins the measurement under way and the
// ones still waiting (a WorkCrew). Beside decimation, the queue's thread measures under an urgent turn
// of `shared_cores` when the caller gives one (worker_limit.h): work of the caller's own that takes
// ordinary turns of it yields the core to the measurement. Neither result depends on which thread made
// it or when: the meter sums its distances in sample order and each distance is the exact minimum; the
// cache order depends only on the triangles (meshoptimizer's order is the same under any renumbering of
// the vertices, so a level ordered in the mesh's numbering is ordered for the rank numbering the levels
// are written in).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "background_job.h"
#include "surface_distance.h"
#include "work_crew.h"
#include "worker_limit.h"
#include "texmesh/progress.h"

namespace texmesh {

struct QueuedLevel {
  SurfaceError error;
  std::vector<std::vector<std::uint32_t>> cacheOrder;  // per primitive, its triangles reordered for the vertex cache
};

class LevelQueue {
 public:
  // `positions` must outlive the queue; `original` is the finest level's triangles.
  LevelQueue(const std::vector<float>& positions, std::vector<std::uint32_t> original, std::size_t samples, int threads,
             WorkerLimit* shared_cores = nullptr);
  // Stops taking levels (a level under way is finished) and joins: after an error or a Ctrl-C.
  ~LevelQueue();
  LevelQueue(const LevelQueue&) = delete;
  LevelQueue& operator=(const LevelQueue&) = delete;

  // From decimation's thread, as each coarser level is saved: its triangles per primitive, in
  // decimation's order (the order its error is measured in).
  void add(std::size_t level, std::vector<std::vector<std::uint32_t>> triangles);
  // Once decimation is done: every level added, by level index (the finest, never added, stays empty
  // with error zero), `levels` long. Waits with `progress`, which can say stop; rethrows the thread's error.
  std::vector<QueuedLevel> finish(std::size_t levels, Progress& progress);

 private:
  void stop();
  void work_as_levels_come(std::vector<std::uint32_t> original, std::size_t samples);
  void order_for_the_vertex_cache(std::vector<std::vector<std::uint32_t>>& per_primitive) const;
  // Takes a measured level still to be ordered and orders it, unlocking meanwhile; false if none waits.
  bool order_one(std::unique_lock<std::mutex>& guard);

  const std::vector<float>& positions_;
  const int threads_;
  WorkerLimit* const shared_cores_;
  std::optional<SurfaceErrorMeter> meter_;
  WorkCrew crew_;
  std::mutex lock_;
  std::condition_variable arrived_;
  std::deque<std::pair<std::size_t, std::vector<std::vector<std::uint32_t>>>> waiting_;
  std::map<std::size_t, QueuedLevel> done_;  // measured; cacheOrder not yet ordered for the levels in unordered_
  std::deque<std::size_t> unordered_;
  bool all_added_ = false;  // finish was called: do what is left, then end
  bool stopped_ = false;    // end after the level under way
  BackgroundJob job_;  // last: joined first, after the destructor has stopped the queue
};

}  // namespace texmesh
