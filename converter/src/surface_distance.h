// Distance between two triangle surfaces by sampling: points spread over each surface by area (a fixed
// seed, so results repeat) and the vertices, each measured to the nearest point of the other surface
// through a bounding-volume hierarchy. Used for the levels' geometric error and for comparing with
// other simplifiers the same way.
#pragma once

#include <cstdint>
#include <vector>

#include "triangle_bvh.h"
#include "work_crew.h"

namespace texmesh {

struct SurfaceError {
  double max = 0;  // largest sampled distance, either direction (a sampled Hausdorff distance)
  double rms = 0;  // root mean square over all samples of both directions
};

// Measures surfaces against one original: built once (its hierarchy and its samples), then asked about
// each simplified surface. Samples on the original: `samples` points spread by area plus up to `samples`
// of its vertices (where removed detail shows most); on the other surface: `samples` points by area.
class SurfaceErrorMeter {
 public:
  SurfaceErrorMeter(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles, std::size_t samples,
                    int threads = 0);
  // `threads` 0: the meter's own count. The figures are the same whatever the count.
  SurfaceError measure(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles, int threads = 0) const;
  // A level of the original: `triangles` over the original's own vertices, `positions` the array the
  // meter was built on. Measured on this thread and on any thread that helps `crew` meanwhile; the same
  // figures as measure(), the original's sampled vertices the level keeps being on it without a search.
  SurfaceError measure_level(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles, WorkCrew& crew) const;

 private:
  template <typename Split>
  SurfaceError measure_split(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles, bool shares_vertices,
                             Split&& split) const;

  TriangleBvh original_;
  std::size_t vertex_count_;
  std::size_t area_sample_count_ = 0;      // samples_on_original_ begins with these, spread by area...
  std::vector<std::uint32_t> sampled_vertices_;  // ...then these vertices of the original
  std::vector<double> samples_on_original_;
  std::vector<std::uint32_t> original_order_;  // samples_on_original_ along a space-filling curve
  std::size_t samples_;
  int threads_;
};

}  // namespace texmesh
