// A tile list a client recorded: the tiles that arrived, in their order and at their qualities, and the
// level it reached, read from a stream report (the CLI's, or the browser runtime's onComplete report,
// which has the same fields). StreamOptions::recordedTiles fetches exactly that list instead of
// scheduling, so what a viewer had can be had again as a GLB (the browser test compares its final frame
// with one).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "texmesh/tile_plan.h"
#include "texmesh/tile_scheduler.h"

namespace texmesh {

struct RecordedTile {
  int texture = 0;
  std::uint32_t tile = 0;
  int quality = 0;  // JPEG quality, a value of the bundle's ladder
};

struct RecordedTiles {
  std::optional<std::size_t> level;  // the level the recording reached, when it says
  std::vector<RecordedTile> tiles;   // arrived copies only (failed and cancelled requests left out)
  // A session of the progressive stream instead: how many of its steps came (its first ones, so the count
  // says it all); `tiles` is then empty.
  std::optional<std::size_t> streamSteps;
};

// Reads the report at `path`. Throws UserError naming the file when it is not such a report.
RecordedTiles read_recorded_tiles(const std::string& path);

// A scheduler that asks for `tiles` in order (a failed one again, up to kMaxTileAttempts). A tile or
// quality that is not in `plan` is skipped, with a line in `problems`.
std::unique_ptr<TileScheduler> make_recorded_scheduler(const TilePlan& plan, const std::vector<RecordedTile>& tiles, std::vector<std::string>& problems);

}  // namespace texmesh
