#include "texmesh/experiments.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "texmesh/simulation.h"
#include "texmesh/texture_transfer.h"
#include "texmesh/tile_plan.h"
#include "texmesh/transport.h"

namespace texmesh {

TransferOutcome replay_texture(const StreamingBundle& b, std::size_t level, SchedulePolicy policy, const BandwidthTrace& trace, double offset, double latency,
                               double T0, double beta0) {
  auto transport = make_trace_transport(b.folder, trace, offset, latency);
  TextureTransferOptions o;
  o.policy = policy;
  o.T0 = T0;
  o.beta0 = beta0;
  SilentProgress quiet;
  return transfer_texture(*transport, b.ext, b.tables, level, o, nullptr, quiet).outcome;
}

std::vector<PaperRow> paper_protocol(const StreamingBundle& b, std::size_t level, const BandwidthTrace& trace, const std::vector<double>& beta0s,
                                     const std::vector<SchedulePolicy>& policies, double latency) {
  std::vector<PaperRow> rows;
  for (double beta0 : beta0s) {
    // T0 = D / beta0, D the default-quality size: the budget a static plan believes it needs.
    const TilePlan probe = plan_tiles(b.ext, b.tables, level, 1.0, beta0);
    const double T0 = double(probe.defaultBytes) / beta0;
    PaperRow row;
    row.beta0 = beta0;
    row.T0 = T0;
    for (SchedulePolicy p : policies) {
      const TransferOutcome o = replay_texture(b, level, p, trace, 0, latency, T0, beta0);
      row.piPercent.push_back({p, 100 * o.Pi / T0});
      if (p == SchedulePolicy::Paper) row.Lambda = o.Lambda;
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<RealisticRun> realistic_protocol(const StreamingBundle& b, std::size_t level, const std::vector<BandwidthTrace>& traces,
                                             const std::vector<SchedulePolicy>& policies, const RealisticOptions& o) {
  std::vector<RealisticRun> runs;
  std::mt19937_64 rng(o.seed);
  for (const BandwidthTrace& trace : traces) {
    std::uniform_real_distribution<double> start(o.history, o.history + trace.duration());
    for (int k = 0; k < o.offsetsPerTrace; ++k) {
      const double offset = start(rng);
      const double beta0 = trace.mean_rate(offset - o.history, offset);
      for (double T0 : o.limits) {
        if (!(beta0 > 0)) continue;  // an outage before the start: no estimate to plan with
        const TilePlan plan = plan_tiles(b.ext, b.tables, level, T0, beta0);
        // Could the link have carried every tile at its lowest quality, requests included?
        double t = offset;
        for (const TileItem& it : plan.items) t = trace.transfer_end(t + o.latency, double(it.sizes[it.low]));
        const bool feasible = t - offset <= T0;
        for (SchedulePolicy p : policies) {
          const TransferOutcome out = replay_texture(b, level, p, trace, offset, o.latency, T0, beta0);
          RealisticRun r;
          r.trace = trace.name();
          r.offset = offset;
          r.T0 = T0;
          r.beta0 = beta0;
          r.feasible = feasible;
          r.policy = p;
          r.overrunPercent = 100 * out.overrun;
          r.unusedPercent = 100 * out.unused;
          r.meanQuality = out.meanQuality;
          r.bytes = out.bytes;
          r.dropped = out.dropped;
          runs.push_back(r);
        }
      }
    }
  }
  return runs;
}

Quantiles quantiles(std::vector<double> v) {
  Quantiles q;
  if (v.empty()) return q;
  std::sort(v.begin(), v.end());
  auto at = [&](double p) {
    const double pos = p * double(v.size() - 1);
    const auto i = std::size_t(std::floor(pos));
    const double f = pos - double(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
  };
  q.median = at(0.5);
  q.p95 = at(0.95);
  q.max = v.back();
  return q;
}

std::vector<PolicySummary> summarize_runs(const std::vector<RealisticRun>& runs) {
  std::map<std::tuple<double, int, bool>, std::vector<const RealisticRun*>> groups;
  for (const RealisticRun& r : runs) {
    groups[{r.T0, int(r.policy), false}].push_back(&r);
    if (r.feasible) groups[{r.T0, int(r.policy), true}].push_back(&r);
  }
  std::vector<PolicySummary> out;
  for (const auto& [key, members] : groups) {
    PolicySummary s;
    s.T0 = std::get<0>(key);
    s.policy = SchedulePolicy(std::get<1>(key));
    s.feasibleOnly = std::get<2>(key);
    s.runs = members.size();
    std::vector<double> overrun, unused;
    for (const RealisticRun* r : members) {
      overrun.push_back(r->overrunPercent);
      unused.push_back(r->unusedPercent);
      s.meanQuality += r->meanQuality;
      s.meanBytes += double(r->bytes);
      s.meanDropped += double(r->dropped);
    }
    s.overrun = quantiles(overrun);
    s.unused = quantiles(unused);
    s.meanQuality /= double(s.runs);
    s.meanBytes /= double(s.runs);
    s.meanDropped /= double(s.runs);
    out.push_back(s);
  }
  return out;
}

nlohmann::json to_json(const std::vector<PaperRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const PaperRow& r : rows) {
    nlohmann::json pi = nlohmann::json::object();
    for (const auto& [p, v] : r.piPercent) pi[policy_name(p)] = v;
    j.push_back({{"beta0KBps", r.beta0 / 1000}, {"timeLimitS", r.T0}, {"lambdaS", r.Lambda}, {"surplusPercentOfLimit", pi}});
  }
  return j;
}

nlohmann::json to_json(const std::vector<RealisticRun>& runs, const std::vector<PolicySummary>& summary) {
  nlohmann::json j;
  j["units"] = "KB = 1000 bytes; percentages of the time limit T0";
  for (const RealisticRun& r : runs)
    j["runs"].push_back({{"trace", r.trace}, {"offsetS", r.offset}, {"timeLimitS", r.T0}, {"beta0KBps", r.beta0 / 1000}, {"feasible", r.feasible},
                         {"policy", policy_name(r.policy)}, {"overrunPercent", r.overrunPercent}, {"unusedPercent", r.unusedPercent},
                         {"meanQuality", r.meanQuality}, {"bytes", r.bytes}, {"droppedTiles", r.dropped}});
  for (const PolicySummary& s : summary)
    j["summary"].push_back({{"policy", policy_name(s.policy)},
                            {"timeLimitS", s.T0},
                            {"feasibleOnly", s.feasibleOnly},
                            {"runs", s.runs},
                            {"overrunPercent", {{"median", s.overrun.median}, {"p95", s.overrun.p95}, {"max", s.overrun.max}}},
                            {"unusedPercent", {{"median", s.unused.median}, {"p95", s.unused.p95}, {"max", s.unused.max}}},
                            {"meanQuality", s.meanQuality},
                            {"meanBytes", s.meanBytes},
                            {"meanDroppedTiles", s.meanDropped}});
  return j;
}

}  // namespace texmesh
