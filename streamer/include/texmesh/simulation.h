// What a texture transfer produced, tile by tile, and its summary (the paper's Pi and Lambda, overrun,
// unused time), shared by the client's loop and the scheduler-only replay below.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "texmesh/bandwidth_trace.h"
#include "texmesh/tile_plan.h"
#include "texmesh/tile_scheduler.h"
#include "texmesh/tile_tables.h"

namespace texmesh {

struct TileEvent {
  std::size_t order = 0;  // position in the transmission
  int texture = 0;
  std::uint32_t tile = 0;
  int quality = 0;        // JPEG quality (0 for a step of the progressive stream)
  std::uint32_t scans = 0;  // a step of the progressive stream: the tile's scans after it
  std::uint64_t bytes = 0;
  double start = 0, est = 0, act = 0;  // seconds; est and act per the paper's notation
  double deltaT = 0;                  // est - act (eq. 10)
  bool upgrade = false;
  bool cancelled = false;
  std::string fault;                  // empty, or what went wrong (HTTP sessions)
};

struct TransferOutcome {
  double T0 = 0;
  double finish = 0;          // when the last tile arrived or was cancelled
  double Pi = 0;              // surplus (+) or deficit (-): T0 - finish
  double Lambda = 0;          // mean Delta T over all tiles but the last (Theorem 1)
  double overrun = 0;         // max(0, finish - T0) / T0
  double unused = 0;          // (T0 - finish) / T0 when finishing early with a tile below its upper bound, else 0
  std::uint64_t bytes = 0;    // delivered (cancelled transfers excluded)
  std::uint64_t wasted = 0;   // bytes of cancelled or superseded transfers
  double meanQuality = 0;     // of the tiles delivered, their final quality
  int minQuality = 0;
  std::size_t delivered = 0, dropped = 0, upgrades = 0, cancelled = 0;
  std::size_t keptFallback = 0;  // not fetched: the fallback is as good as the tile at any quality
  std::size_t steps = 0, stepCount = 0;  // the progressive stream: steps delivered, of all its steps
  std::vector<TileEvent> events;
};

// Summarises a transfer of the progressive stream (one event per step that came, and one per failed or
// cut-short request): each plan item delivered when some step of its tile came, its fallback kept when the
// stream has no step for it, dropped otherwise. `tables[t].progressive` must be read. Shared by the CLI's
// client and the browser runtime's.
TransferOutcome summarize_stream(const TilePlan& plan, const std::vector<TileTables>& tables, std::vector<TileEvent> events, double T0);

// The event of a request as it starts at `start` seconds into the texture phase (act and deltaT to follow).
TileEvent start_event(const TilePlan& plan, const TileRequest& request, std::size_t order, double start);

// Summarises a finished transfer from its events and final tile qualities (shared by every transport).
TransferOutcome summarize_transfer(const TilePlan& plan, std::vector<TileEvent> events, const std::vector<int>& final_quality, double T0);

// A scheduler-only replay over the tables alone (no files, no transport), for the schedulers' unit tests
// and the per-decision cost benchmark; `simulate` and the documented figures run the client's own loop
// instead (experiments.h). `offset`: where in the trace the texture phase begins (seconds); `latency`:
// per-request wait.
TransferOutcome simulate_transfer(const TilePlan& plan, SchedulePolicy policy, const BandwidthTrace& trace, double offset, double latency);

}  // namespace texmesh
