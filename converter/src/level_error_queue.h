// The coarser levels' geometric error, measured while decimation goes on. A thread of its own builds the
// meter of the original surface, then measures each level decimation hands over, on one core (decimation
// has the other); when decimation ends, every other core joins the measurement under way and the ones
// still waiting (a WorkCrew), so no core idles while the last level is measured. The figures do not
// depend on which thread measured what (SurfaceErrorMeter sums its distances in sample order, and each
// distance is the exact minimum).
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
#include "texmesh/progress.h"

namespace texmesh {

class LevelErrorQueue {
 public:
  // `positions` must outlive the queue; `original` is the finest level's triangles.
  LevelErrorQueue(const std::vector<float>& positions, std::vector<std::uint32_t> original, std::size_t samples, int threads);
  // Stops taking levels (a level being measured is finished) and joins: after an error or a Ctrl-C.
  ~LevelErrorQueue();
  LevelErrorQueue(const LevelErrorQueue&) = delete;
  LevelErrorQueue& operator=(const LevelErrorQueue&) = delete;

  // From decimation's thread, as each coarser level is saved.
  void add(std::size_t level, std::vector<std::uint32_t> triangles);
  // Once decimation is done: the error of every level added, by level index (the finest, never added,
  // stays zero), `levels` long. Waits with `progress`, which can say stop; rethrows the thread's error.
  std::vector<SurfaceError> finish(std::size_t levels, Progress& progress);

 private:
  void stop();
  void measure_as_levels_come(std::vector<std::uint32_t> original, std::size_t samples);

  const std::vector<float>& positions_;
  const int threads_;
  std::optional<SurfaceErrorMeter> meter_;
  WorkCrew crew_;
  std::mutex lock_;
  std::condition_variable arrived_;
  std::deque<std::pair<std::size_t, std::vector<std::uint32_t>>> waiting_;
  std::map<std::size_t, SurfaceError> measured_;
  bool all_added_ = false;  // finish was called: measure what is left, then end
  bool stopped_ = false;    // end after the level under way
  BackgroundJob job_;  // last: joined first, after the destructor has closed the queue
};

}  // namespace texmesh
