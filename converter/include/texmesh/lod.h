// Nested levels of detail from the scale-space ranking (paper, sections IV and V): one vertex array in
// rank order, each level a prefix of it with its own triangles; no vertex moves.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "texmesh/progress.h"
#include "texmesh/scan.h"

namespace texmesh {

struct LodOptions {
  enum class Analysis { Surface, Cylindrical };
  Analysis analysis = Analysis::Surface;
  int axis = 1;                        // cylindrical: 0 = x, 1 = y, 2 = z
  std::vector<double> sigmas;          // model units; empty = derived from the mean edge length
  int scales = 8;                      // scale count when derived
  double windowSigmas = 1.4;           // cylindrical filter half-width in sigmas (the paper's)
  std::vector<double> targets{0.5, 0.25, 0.1, 0.05};  // triangle fractions of the coarser levels
  double maxError = 0.05;              // largest geometric bound, fraction of the bounding-box diagonal
  std::size_t errorSamples = 20000;    // surface samples per side when measuring a level's error
  int threads = 0;                     // 0 = all cores
};

struct LodLevelInfo {
  int scale = 0;
  double sigma = 0;
  std::uint32_t vertexCount = 0;  // uses vertices [0, vertexCount) of LodSet::mesh
  std::uint32_t triangleCount = 0;
  std::uint32_t featurePointCount = 0;
  double errorMax = 0, errorRms = 0;                // against the original surface, model units
  std::vector<std::vector<std::uint32_t>> indices;  // per primitive of LodSet::mesh
};

struct LodSet {
  TriangleMesh mesh;                  // the input's vertices in rank order; primitives as the input's
  std::vector<LodLevelInfo> levels;   // coarsest first; the last is the input itself
  std::vector<double> sigmas;         // per scale
  std::vector<std::uint32_t> featureCounts;  // per scale, over the whole surface
  std::vector<std::int16_t> vertexRank;      // per vertex of `mesh`: its surface vertex's rank (-1: never a feature)
};

// The scale-space ranking and the nested levels of `mesh` (every index in range, as the readers give it).
// Each coarser level's vertices are a prefix of the next finer level's, and no vertex moves; a target the
// error bound keeps out of reach still gets a level at the closest count reached, unless that is above
// 0.8x the last level saved (a near copy costs a client an index buffer for nothing). The scale space and the
// error measurement use `options.threads` cores. Throws Cancelled when `progress` says stop.
// `decimation_begins`, when given, is called on this thread as decimation starts: from there to the
// error measurement one core works and the others are free for the caller's own work.
LodSet build_lods(const TriangleMesh& mesh, const LodOptions& options, Progress& progress, const std::function<void()>& decimation_begins = {});

}  // namespace texmesh
