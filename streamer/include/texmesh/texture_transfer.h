// The client's texture loop: a scheduler picks the next tile and quality, the tile fetcher gets it through
// the transport (tables, pack range or tile file, size check, splice, decode), the canvas receives it, the
// scheduler learns how long it took. `stream` runs it on a real or replayed link; `simulate` runs the same
// loop over a trace transport with decoding off, so every policy figure comes from the code that ships.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/progress.h"
#include "texmesh/recorded_tiles.h"
#include "texmesh/simulation.h"
#include "texmesh/tile_plan.h"
#include "texmesh/tile_scheduler.h"
#include "texmesh/tile_tables.h"
#include "texmesh/transport.h"

namespace texmesh {

class TextureCanvas;

struct TextureTransferOptions {
  SchedulePolicy policy = SchedulePolicy::RateDistortion;
  double baseShare = kAnytimeBaseShare;  // the rd policy's base phase
  double T0 = 0;      // seconds the plan budgets for the texture, from the loop's start
  double beta0 = 0;   // bytes per second, the estimate the plan starts from
  // Transport-clock time after which no byte is fetched under any policy (infinity: the policies' own
  // limits only, as the paper's experiments measure overruns).
  double hardDeadline = std::numeric_limits<double>::infinity();
  std::function<bool()> cancelled;  // polled before every request: true ends the loop
  const std::vector<RecordedTile>* recorded = nullptr;  // fetch exactly these, instead of `policy`'s choice
  std::optional<std::size_t> stepLimit;  // progressive: fetch the stream's first this many steps, no more
};

struct TextureTransfer {
  TilePlan plan;
  TransferOutcome outcome;
  std::uint64_t wireBytes = 0;   // every byte that crossed the link, tables and failed tiles included
  bool packsRefused = false;     // the server answered a Range request with the whole file
  bool interrupted = false;      // `cancelled` said stop
  std::size_t corruptTiles = 0;  // the progressive stream: tiles whose bytes did not decode (they keep what they showed)
  std::vector<std::string> problems;  // recorded tiles that the plan does not have
};

// Whether the progressive policy can read the bundle's stream: every texture has one and its tables
// were read (read_progressive_tables); else that policy runs the ladder as `rd`.
bool streams_ready(const StreamingExtension& ext, const std::vector<TileTables>& tables);

// `canvases[t]` receives texture t's decoded tiles; pass nullptr to fetch and check without decoding.
TextureTransfer transfer_texture(Transport& transport, const StreamingExtension& ext, const std::vector<TileTables>& tables, std::size_t level,
                                 const TextureTransferOptions& options, std::vector<TextureCanvas>* canvases, Progress& progress);

}  // namespace texmesh
