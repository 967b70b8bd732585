// The two simulation protocols of `texmesh-gltf simulate`.
// Both replay the client's own texture loop over a trace transport (replay_texture).
//  - paper (section VI-B, Fig. 6.2): one stable trace, beta_0 swept below and above its mean, the
//    texture budget T_0 = D / beta_0 with D the bytes at the default qualities; per beta_0 the
//    surplus or deficit Pi of each policy as % of T_0, Lambda of the paper's policy, and the static plan's.
//  - realistic: every trace, started at seeded random offsets; beta_0 is the mean of the 30 s before
//    the start (the "historic average"); T_0 is fixed (10 s and 30 s by default); every policy runs on
//    identical conditions. Per policy: overrun and unused time as % of T_0 (median, 95th percentile,
//    maximum), delivered mean quality and bytes, over all runs and over those where the link could
//    carry every tile at its lowest quality at all.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "texmesh/bandwidth_trace.h"
#include "texmesh/extension.h"
#include "texmesh/simulation.h"
#include "texmesh/tile_scheduler.h"
#include "texmesh/tile_tables.h"

namespace texmesh {

struct StreamingBundle {
  std::filesystem::path folder;  // where its files are: the replays fetch them
  StreamingExtension ext;
  std::vector<TileTables> tables;
};

// One texture transfer of the client's own loop (texture_transfer.h) over `trace` from `offset`, the
// bundle's files served by a trace transport, tiles checked but not decoded. The policies' own limits
// apply; the client's hard deadline does not, so overruns can be measured.
TransferOutcome replay_texture(const StreamingBundle& bundle, std::size_t level, SchedulePolicy policy, const BandwidthTrace& trace, double offset,
                               double latency, double T0, double beta0);

struct PaperRow {
  double beta0 = 0;   // bytes/s
  double T0 = 0;      // seconds
  double Lambda = 0;  // of the paper's policy
  std::vector<std::pair<SchedulePolicy, double>> piPercent;  // Pi / T0 * 100 per policy (static included)
};

// The paper protocol on level `level`: one row per `beta0s` entry (bytes/s), each policy replayed from
// the trace's start with `latency` seconds per request. Deterministic for a given trace.
std::vector<PaperRow> paper_protocol(const StreamingBundle& bundle, std::size_t level, const BandwidthTrace& trace,
                                     const std::vector<double>& beta0s, const std::vector<SchedulePolicy>& policies, double latency);

struct RealisticOptions {
  std::vector<double> limits{10, 30};
  int offsetsPerTrace = 40;
  std::uint64_t seed = 20261214;
  double history = 30;  // seconds of trace before the start that beta_0 averages
  double latency = 0;
};

struct RealisticRun {
  std::string trace;
  double offset = 0, T0 = 0, beta0 = 0;
  bool feasible = false;  // every tile at its lowest quality would have fit
  SchedulePolicy policy{};
  double overrunPercent = 0, unusedPercent = 0, meanQuality = 0;
  std::uint64_t bytes = 0;
  std::size_t dropped = 0;
};

struct Quantiles {
  double median = 0, p95 = 0, max = 0;
};

struct PolicySummary {
  SchedulePolicy policy{};
  double T0 = 0;
  bool feasibleOnly = false;
  std::size_t runs = 0;
  Quantiles overrun, unused;  // % of T0
  double meanQuality = 0, meanBytes = 0, meanDropped = 0;
};

// The realistic protocol: per trace, `offsetsPerTrace` start offsets drawn from options.seed (the same
// offsets for every policy and limit), one run per offset, limit and policy. Offsets whose history has no
// bandwidth at all are skipped (no estimate to plan with). Deterministic for a given seed.
std::vector<RealisticRun> realistic_protocol(const StreamingBundle& bundle, std::size_t level, const std::vector<BandwidthTrace>& traces,
                                             const std::vector<SchedulePolicy>& policies, const RealisticOptions& options);
// One summary per policy and limit over all its runs, and one more over its feasible runs when any were.
std::vector<PolicySummary> summarize_runs(const std::vector<RealisticRun>& runs);

// Median, 95th percentile (linear between the nearest ranks) and maximum; all 0 for no values.
Quantiles quantiles(std::vector<double> values);

// The rows and runs as `simulate --json` writes them (times in seconds, rates in bytes/s, % of T0).
nlohmann::json to_json(const std::vector<PaperRow>& rows);
nlohmann::json to_json(const std::vector<RealisticRun>& runs, const std::vector<PolicySummary>& summary);

}  // namespace texmesh
