// A streaming client from start to finish (spec/README.md, "Streaming client"): fetch the core JSON,
// choose the level from the viewing distance, fetch that level's vertex blocks and indices and the
// fallback images (the mesh phase), then the texture tiles within what is left of the time limit under a
// scheduling policy, decoding each into the full texture; finally a standard GLB of what arrived and a
// report from which every figure can be recomputed.
#pragma once

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "texmesh/level_choice.h"
#include "texmesh/progress.h"
#include "texmesh/simulation.h"
#include "texmesh/tile_scheduler.h"
#include "texmesh/transport.h"

namespace texmesh {

struct StreamOptions {
  double timeLimit = 10;                // seconds, mesh and texture together
  double bandwidth = 0;                 // beta_0, bytes/s; 0 = the mesh phase's measured throughput
  std::optional<double> distance;       // viewing distance, model units; default: the model fills the view
  ViewSetup view;
  std::optional<std::size_t> level;     // force a level instead of choosing it
  SchedulePolicy policy = SchedulePolicy::Deadline;
  int assembledQuality = 92;            // JPEG quality of the assembled texture in the output
};

struct StreamResult {
  tinygltf::Model received;  // the chosen level with the assembled texture(s), self-contained
  nlohmann::json report;
  TransferOutcome texture;
  std::size_t level = 0;
  double meshSeconds = 0;
};

// `core` is the bundle's .gltf or .glb, relative to the transport's base. Throws UserError for a bundle
// that cannot be read, has no streaming extension, or whose mesh cannot be fetched; faults during the
// texture phase are retried while time allows and reported, never thrown.
StreamResult stream_bundle(Transport& transport, const std::string& core, const StreamOptions& options, Progress& progress);

}  // namespace texmesh
