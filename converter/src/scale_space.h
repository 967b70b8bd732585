// Scale-space feature analysis of a surface (paper, section IV): smooth at a ladder of sigmas, take a
// Laplacian-of-Gaussian response per vertex at each, mark the vertices at its zero-crossings as that
// scale's feature points, and rank every vertex by the highest scale at which it is still one.
//
// Two analyses, both computed once on the original surface:
//  - surface (any mesh): Gaussian smoothing by heat diffusion over the one-ring graph; the response at
//    scale i is the signed normal displacement between the smoothed and the original surface (a
//    difference of Gaussians); scale 0 is the one-ring umbrella Laplacian of the original surface.
//  - cylindrical (turntable scans): the surface as R(alpha, y) around an axis, resampled to a grid and
//    filtered with separable 1-D Gaussian and LoG kernels (eq. 1 to 3), the response read back per vertex.
#pragma once

#include <cstdint>
#include <vector>

#include "surface_topology.h"
#include "texmesh/progress.h"

namespace texmesh {

struct ScaleSpaceOptions {
  enum class Analysis { Surface, Cylindrical };
  Analysis analysis = Analysis::Surface;
  int axis = 1;                 // cylindrical: 0 = x, 1 = y, 2 = z
  std::vector<double> sigmas;   // model units, ascending; empty = derived from the mean edge length
  int scales = 8;               // scales 0 .. scales-1 when derived
  double windowSigmas = 1.4;    // cylindrical: filter half-width in sigmas (the paper's); 0 = exact
  int threads = 0;              // 0 = all cores
};

struct ScaleSpace {
  std::vector<double> sigmas;                // per scale; sigmas[0] = 0, the original surface
  std::vector<std::uint32_t> featureCounts;  // per scale: how many vertices are feature points
  std::vector<std::int16_t> rank;            // per surface vertex: highest scale where it is a feature point, -1 never
  std::vector<std::uint8_t> persistence;     // per surface vertex: at how many scales it is a feature point
  std::vector<float> strength;               // per surface vertex: |response| at scale 0
  std::vector<std::uint64_t> featureMask;    // per surface vertex: bit i set when a feature point at scale i
};

// Derived ladder: sigma_i = h * 2^((i - 1) / 2) for i >= 1, h the mean edge length, capped at a quarter
// of the bounding-box diagonal; sigma_0 = 0.
std::vector<double> default_sigmas(double mean_edge, double diagonal, int scales);

ScaleSpace analyze_scale_space(const SurfaceTopology& surface, const ScaleSpaceOptions& options, Progress& progress);

// The surface smoothed by heat diffusion for each time in `taus` (random-walk Laplacian; time tau is a
// Gaussian of variance about tau h^2 / 2 at edge length h), each vertex's smoothed position along its
// normal: out[i][v] = (exp(-tau_i L) x)_v . n_v. Reports its terms to `progress`, which can say stop.
std::vector<std::vector<float>> smoothed_along_normals(const SurfaceTopology& s, const std::vector<double>& taus, int threads, Progress& progress);

// Surface vertices in removal order: least important first. Key: rank ascending, then persistence
// (scales at which it is a feature point) ascending, then strength ascending, then index.
std::vector<std::uint32_t> removal_priority(const ScaleSpace& space);

// The feature points of scale i among `vertices` with rank >= i (helpers for level records).
std::uint32_t count_features_at(const ScaleSpace& space, int scale, const std::vector<std::uint8_t>& alive);

}  // namespace texmesh
