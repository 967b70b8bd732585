// A streaming client from start to finish (spec/README.md, "Streaming client"), under one deadline:
//  1. the core (the .gltf/.glb, the core buffer, the fallback images and the fallback level's blocks and
//     indices): the floor, without which there is nothing to show;
//  2. mesh refinement: the finest level that the view asks for and that the link, as measured so far, can
//     carry within its share of the time left, level by level (each step only the new vertex blocks and
//     the new indices), so a step that fails leaves the last complete level;
//  3. that level's rows of the tile tables (byte ranges; the whole buffer from a host without Range);
//  4. the texture tiles under a scheduling policy until the deadline;
//  5. a standard GLB of the best model that arrived, and a report of what arrived, what is missing and why.
// Every request carries the deadline. Only a core that cannot be had is an error; later faults shrink the
// result and are reported.
#pragma once

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "texmesh/level_choice.h"
#include "texmesh/progress.h"
#include "texmesh/recorded_tiles.h"
#include "texmesh/simulation.h"
#include "texmesh/tile_scheduler.h"
#include "texmesh/transport.h"

namespace texmesh {

struct StreamOptions {
  double timeLimit = 10;      // seconds on the user's clock: everything, the output included
  // Where the user's clock started, on the transport's clock (the process started before the transport
  // existed, so this is usually a little below 0).
  double clockOrigin = 0;
  // Seconds to plan for making and writing the output once the transfer stops, given the texels of the
  // assembled textures; none = 0.
  std::function<double(std::uint64_t texels)> outputSeconds;
  double meshShare = 0.5;     // at most this share of the time left after the core goes to mesh refinement
  double bandwidth = 0;       // beta_0, bytes/s; 0 = measured on the core's requests
  std::optional<double> distance;  // viewing distance, model units; default: the model fills the view
  ViewSetup view;
  std::optional<std::size_t> level;  // the level the view asks for, instead of choosing it by distance
  SchedulePolicy policy = SchedulePolicy::Progressive;  // the bundle's progressive stream, else rd
  // Instead of `policy`: exactly these tiles, in order (a recorded session reproduced; see recorded_tiles.h).
  std::optional<std::vector<RecordedTile>> recordedTiles;
  // Instead of `policy`: the first this many steps of the bundle's progressive stream (a recorded session
  // of the progressive client reproduced).
  std::optional<std::size_t> recordedSteps;
  std::function<bool()> cancelled;   // polled throughout: true ends the transfer, and what arrived is kept
};

enum class StreamStatus {
  Complete,      // the transfer ran to its plan or to the deadline
  SourceFailed,  // the source failed (HTTP errors, resets, stalls): the output holds less than planned
  Interrupted,   // `cancelled` said stop
};

struct StreamResult {
  tinygltf::Model received;  // the level reached with the assembled texture(s), self-contained
  nlohmann::json report;
  TransferOutcome texture;
  std::size_t level = 0;        // reached
  std::size_t wantedLevel = 0;  // what the view asked for
  double meshSeconds = 0;       // from the user's clock's start to the texture phase
  StreamStatus status = StreamStatus::Complete;
  std::vector<std::string> problems;  // what is missing and why, one line each
};

// `core` is the bundle's .gltf or .glb, relative to the transport's base. Throws UserError when the core
// cannot be had (unreadable, no streaming extension, a core file missing or too slow for the deadline),
// and Cancelled when the user stops before the core arrived; never after.
StreamResult stream_bundle(Transport& transport, const std::string& core, const StreamOptions& options, Progress& progress);

// "complete", "source failed" or "interrupted", as reports and the command line print the status.
const char* status_name(StreamStatus status);

}  // namespace texmesh
