#include "stream_report.h"

#include "texmesh/tile_addressing.h"

namespace texmesh {

nlohmann::json tile_event_json(const TileEvent& e, const StreamingExtension& ext) {
  const TileRect r = tile_rect(ext.textures[std::size_t(e.texture)], e.tile);
  nlohmann::json j{{"order", e.order}, {"texture", e.texture}, {"tile", e.tile}, {"x", r.column}, {"y", r.row},
                   {"quality", e.quality}, {"bytes", e.bytes}, {"start", e.start}, {"est", e.est}, {"act", e.act},
                   {"deltaT", e.deltaT}};
  if (e.scans) j["scans"] = e.scans;
  if (e.upgrade) j["upgrade"] = true;
  if (e.cancelled) j["cancelled"] = true;
  if (!e.fault.empty()) j["fault"] = e.fault;
  return j;
}

nlohmann::json texture_outcome_json(const TransferOutcome& o, const TilePlan& plan, const StreamingExtension& ext) {
  nlohmann::json tiles = nlohmann::json::array();
  nlohmann::json faults = nlohmann::json::array();
  for (const TileEvent& e : o.events) {
    tiles.push_back(tile_event_json(e, ext));
    if (!e.fault.empty()) faults.push_back({{"order", e.order}, {"texture", e.texture}, {"tile", e.tile}, {"fault", e.fault}});
  }
  return {
      {"T0", o.T0},
      {"beta0", plan.beta0},
      {"D1", plan.D1},
      {"gamma", plan.gammaValue},
      {"plannedBytes", plan.plannedBytes},
      {"defaultBytes", plan.defaultBytes},
      {"tilesInPlan", plan.items.size()},
      {"finish", o.finish},
      {"Pi", o.Pi},
      {"PiPercent", o.T0 > 0 ? o.Pi / o.T0 * 100 : 0.0},
      {"overrunPercent", o.overrun * 100},
      {"unusedPercent", o.unused * 100},
      {"Lambda", o.Lambda},
      {"bytes", o.bytes},
      {"wastedBytes", o.wasted},
      {"meanQuality", o.meanQuality},
      {"minQuality", o.minQuality},
      {"delivered", o.delivered},
      {"dropped", o.dropped},
      {"keptFallback", o.keptFallback},
      {"upgrades", o.upgrades},
      {"cancelled", o.cancelled},
      {"faults", faults},
      {"streamSteps", o.steps},
      {"streamStepCount", o.stepCount},
      {"tiles", tiles},
  };
}

}  // namespace texmesh
