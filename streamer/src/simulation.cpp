#include "texmesh/simulation.h"

#include <algorithm>
#include <cmath>

namespace texmesh {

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
