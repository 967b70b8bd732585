// build_lods (texmesh/lod.h) for a caller with work of its own beside the level chain.
#pragma once

#include <functional>

#include "texmesh/lod.h"
#include "worker_limit.h"

namespace texmesh {

// As build_lods; the caller's work beside decimation takes ordinary turns of `shared_cores`, and the
// chain's measurement of each saved level takes urgent ones (level_queue.h): on the cores decimation
// leaves, the chain's own work goes first and the caller's fills the rest. Decimation keeps to one core
// here; build_lods shares its passes out to the cores the measurement leaves.
LodSet build_lods_beside(const TriangleMesh& mesh, const LodOptions& options, Progress& progress, const std::function<void()>& decimation_begins,
                         WorkerLimit* shared_cores);

}  // namespace texmesh
