#include "texmesh/simulation.h"

#include <algorithm>
#include <cmath>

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

TransferOutcome simulate_transfer(const TilePlan& plan, SchedulePolicy policy, const BandwidthTrace& trace, double offset, double latency) {
  auto scheduler = make_scheduler(policy, plan);
  std::vector<TileEvent> events;
  std::vector<int> quality(plan.items.size(), -1);
  double t = 0;
  // A guard against a policy that never stops: no plan needs more requests than this.
  const std::size_t max_requests = plan.items.size() * 8 + 16;
  while (events.size() < max_requests) {
    const auto request = scheduler->next(t);
    if (!request) break;
    TileEvent e = start_event(plan, *request, events.size(), t);
    const double end = trace.transfer_end(offset + t + latency, double(request->bytes)) - offset;
    if (end > request->cancelAt) {
      e.cancelled = true;
      e.act = std::max(0.0, request->cancelAt - t);
      e.deltaT = e.est - e.act;
      events.push_back(e);
      t = std::max(t, request->cancelAt);
      scheduler->failed(*request, e.act);
      continue;
    }
    e.act = end - t;
    e.deltaT = e.est - e.act;
    events.push_back(e);
    t = end;
    quality[request->item] = e.quality;
    scheduler->completed(*request, e.act);
  }
  return summarize_transfer(plan, std::move(events), quality, plan.T0);
}

}  // namespace texmesh
