// Nested levels of detail by vertex removal in a given order (the scale-space order), with hole filling
// by half-edge collapse into a kept neighbour: no surviving vertex, position or texture coordinate ever
// changes, so every coarser level's vertices are a subset of every finer level's.
//
// The order decides who goes first; checks only skip or defer. A removal is refused when it would flip
// or fold a face in space or in the UV layout, create a non-manifold edge (link condition), move the
// boundary off itself, cut a UV seam, or touch a non-manifold vertex. A removal is deferred while its
// quadric error exceeds the current geometric bound; the bound grows geometrically pass after pass
// until the coarsest target is reached or the bound's maximum is.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "surface_topology.h"
#include "worker_limit.h"
#include "texmesh/progress.h"
#include "texmesh/scan.h"

namespace texmesh {

struct DecimationOptions {
  std::vector<double> targets{0.5, 0.25, 0.1, 0.05};  // fractions of the input's triangles, descending
  double maxError = 0.05;                             // largest bound, as a fraction of the bounding-box diagonal
  double minFaceCosine = 0.2;                         // a face may turn by at most acos of this
  int threads = 0;                                    // 0: every core (the result is the same on any number)
};

struct DecimatedLevel {
  double target = 1;                                // the fraction asked for
  std::vector<std::vector<std::uint32_t>> indices;  // per primitive, mesh vertex indices
  std::uint32_t triangles = 0;
  double boundReached = 0;  // geometric bound (model units) in force when the level was taken
};

struct Decimation {
  std::vector<DecimatedLevel> levels;  // finest (the input itself) first, then one per target reached
  // Per mesh vertex: the number of levels (counted from the finest) in which it is used; a vertex used by
  // level k is used by every finer one. Ordering vertices by it, descending, makes every level a prefix.
  std::vector<std::uint32_t> levelsUsed;
  // Per mesh vertex: when it stopped being used (the removal's time, larger = later; 0 for a vertex no
  // triangle used); used to order vertices within a level's new block, most persistent first.
  std::vector<std::uint64_t> lastUse;
};

// `priority` lists surface vertices, least important first (removal_priority()). `level_saved`, when
// given, is called with each coarser level's index in Decimation::levels and the level as it is saved;
// it may take the level's indices (decimation does not read them again), leaving that level's empty.
// The calling thread decimates on its own core; its other workers take spare turns of `shared_cores`
// when it is given (cores nobody else waits for), else run on every other core (DecimationOptions::threads).
Decimation decimate(const TriangleMesh& mesh, const SurfaceTopology& surface, const std::vector<std::uint32_t>& priority,
                    const DecimationOptions& options, Progress& progress,
                    const std::function<void(std::size_t, DecimatedLevel&)>& level_saved = {}, WorkerLimit* shared_cores = nullptr);

}  // namespace texmesh
