// A transfer's summary from its tile events, shared by the client's loop, the replay and the browser runtime.
#include <algorithm>
#include <cmath>

#include "texmesh/simulation.h"

namespace texmesh {

TransferOutcome summarize_transfer(const TilePlan& plan, std::vector<TileEvent> events, const std::vector<int>& final_quality, double T0) {
  TransferOutcome o;
  o.T0 = T0;
  for (const TileEvent& e : events) {
    o.finish = std::max(o.finish, e.start + e.act);
    if (e.cancelled || !e.fault.empty()) {
      o.wasted += e.cancelled ? e.bytes : 0;
      o.cancelled += e.cancelled;
      continue;
    }
    o.bytes += e.bytes;
    o.upgrades += e.upgrade;
  }
  o.Pi = T0 - o.finish;
  o.overrun = std::max(0.0, o.finish - T0) / T0;
  double sum_delta = 0;
  for (std::size_t i = 0; i + 1 < events.size(); ++i) sum_delta += events[i].deltaT;
  o.Lambda = events.size() > 1 ? sum_delta / double(events.size() - 1) : 0;
  bool below_top = false;
  double quality_sum = 0;
  o.minQuality = 101;
  for (std::size_t i = 0; i < plan.items.size(); ++i) {
    const TileItem& it = plan.items[i];
    // A tile no quality improves on its fallback (its choice even at the smallest slope) is complete as it is.
    if (final_quality[i] < 0 && plan.lambdaCount && it.atLambda[0] == kKeepFallback) {
      ++o.keptFallback;
      continue;
    }
    if (final_quality[i] < 0) {
      ++o.dropped;
      below_top = true;
      continue;
    }
    ++o.delivered;
    quality_sum += final_quality[i];
    o.minQuality = std::min(o.minQuality, final_quality[i]);
    below_top = below_top || final_quality[i] < it.qualities[it.high];
  }
  if (o.delivered == 0) o.minQuality = 0;
  o.meanQuality = o.delivered ? quality_sum / double(o.delivered) : 0;
  // Superseded copies (a tile delivered again at a higher quality) were not in vain for the time, but
  // their bytes no longer show.
  o.unused = (o.finish < T0 && below_top) ? (T0 - o.finish) / T0 : 0;
  o.events = std::move(events);
  return o;
}

TransferOutcome summarize_stream(const TilePlan& plan, const std::vector<TileTables>& tables, std::vector<TileEvent> events, double T0) {
  std::vector<std::vector<std::uint32_t>> scans(tables.size());
  std::vector<std::vector<bool>> in_stream(tables.size());
  std::size_t steps = 0, step_count = 0;
  for (std::size_t t = 0; t < tables.size(); ++t) {
    const ProgressiveTables& pt = *tables[t].progressive;
    scans[t].assign(pt.tileStrips.size(), 0);
    in_stream[t].assign(pt.tileStrips.size(), false);
    for (std::size_t i = 0; 2 * i + 1 < pt.steps.size(); ++i) in_stream[t][pt.steps[2 * i]] = true;
    step_count += pt.steps.size() / 2;
  }
  for (const TileEvent& e : events)
    if (e.fault.empty() && !e.cancelled && e.scans && std::size_t(e.texture) < scans.size() && e.tile < scans[std::size_t(e.texture)].size()) {
      auto& have = scans[std::size_t(e.texture)][e.tile];
      have = std::max(have, e.scans);
      ++steps;
    }
  std::vector<int> state(plan.items.size(), -1);
  for (std::size_t i = 0; i < plan.items.size(); ++i)
    if (scans[std::size_t(plan.items[i].texture)][plan.items[i].tile] > 0) state[i] = 0;
  TransferOutcome o = summarize_transfer(plan, std::move(events), state, T0);
  o.keptFallback = o.dropped = o.delivered = 0;
  for (const TileItem& it : plan.items) {
    if (scans[std::size_t(it.texture)][it.tile] > 0) ++o.delivered;
    else if (in_stream[std::size_t(it.texture)][it.tile]) ++o.dropped;
    else ++o.keptFallback;
  }
  o.meanQuality = 0;  // the stream's steps have scans, not ladder qualities
  o.minQuality = 0;
  o.steps = steps;
  o.stepCount = step_count;
  o.unused = o.finish < T0 && steps < step_count ? (T0 - o.finish) / T0 : 0;
  return o;
}

TileEvent start_event(const TilePlan& plan, const TileRequest& request, std::size_t order, double start) {
  const TileItem& item = plan.items[request.item];
  TileEvent e;
  e.order = order;
  e.texture = item.texture;
  e.tile = item.tile;
  e.quality = item.qualities[request.quality];
  e.bytes = request.bytes;
  e.start = start;
  e.est = request.estimate;
  e.upgrade = request.upgrade;
  return e;
}

}  // namespace texmesh
