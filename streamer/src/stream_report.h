// The JSON report of a streaming session: the plan, every tile request with the paper's est, act and
// Delta T, and the totals (Pi, Pi as % of T0, bytes, qualities), every figure recomputable from the tiles.
#pragma once

#include <nlohmann/json.hpp>

#include "texmesh/extension.h"
#include "texmesh/simulation.h"
#include "texmesh/tile_plan.h"

namespace texmesh {

nlohmann::json tile_event_json(const TileEvent& event, const StreamingExtension& ext);
nlohmann::json texture_outcome_json(const TransferOutcome& outcome, const TilePlan& plan, const StreamingExtension& ext);

}  // namespace texmesh
