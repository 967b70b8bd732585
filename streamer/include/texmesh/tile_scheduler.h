// Texture schedulers: given a TilePlan, which tile to send next at which quality, learning from how long
// each tile took. Independent of any transport: a trace replayer, local files or HTTP drive them alike.
//
// Policies:
//  - paper:    Harmonic Time Compensation (Algorithm 1, eq. 6 to 14): tile F-bar first, then the leftmost
//              or rightmost remaining tile of F_list by whether the last tile's bandwidth fell below
//              beta_0; each tile's time surplus or deficit Delta T_k is spread over the remaining
//              transmission slots with weights 1/(j * sigma_k); d_k = beta_{k-1} * est_k picks the quality.
//  - smoothed: the same, fed with the harmonic mean of the last five tile throughputs (as RobustMPC does)
//              instead of the last tile's alone.
//  - equal:    the same, with each Delta T_k shared equally over the remaining slots.
//  - static:   every tile at its default quality Q_i, in F_list order; the paper's baseline.
//  - deadline: texmesh's own: the limit is a deadline. Before every tile it re-plans the remaining tiles
//              with the tables (the highest Gamma grid point whose remaining D fits the smoothed bandwidth
//              times the remaining time less a small reserve), sends them in F_list order, drops the least
//              dense tiles when even their lowest quality cannot make it, cancels a transfer still running
//              at the deadline, and spends time left at the end on re-fetching the densest tiles at a
//              higher quality.
//  - rd:       the default: the deadline policy's re-planning over the bundle's rate-distortion tables
//              (lambda instead of Gamma: equal-slope qualities, least total distortion for the bytes).
//              The order is anytime: every tile first gets a base quality (the equal-slope choice for
//              kAnytimeBaseShare of what the time left carries), best distortion gain per byte first,
//              then upgrades to the target row, again by gain per byte; no tile is fetched at a quality
//              the plan would lower, and a tile whose fallback is as good as its bytes would buy is not
//              fetched. A bundle without the tables falls back to `deadline`.
//  - progressive: the bundle's progressive stream (spec, ProgressiveTiles), whose order is fixed at
//              convert time: no scheduler, only runs of its steps from the start of the file until the
//              deadline (progressive_transfer.h). A bundle without the stream falls back to `rd`.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "texmesh/tile_plan.h"

namespace texmesh {

// A tile that fails this many times is given up (it keeps the fallback texture), under every policy.
inline constexpr int kMaxTileAttempts = 3;
// The deadline policy plans to finish this fraction of T0 early: slack for the last tile's estimate.
inline constexpr double kDeadlineReserve = 0.003;

// The rd policy's base phase: the share of what the time left can carry that goes to every tile's base
// first (docs/streaming.md measures 0 to 0.3: more helps the picture early, and costs it at the end,
// since an upgrade fetches the whole tile again).
inline constexpr double kAnytimeBaseShare = 0.3;

enum class SchedulePolicy { Paper, Smoothed, Equal, Static, Deadline, RateDistortion, Progressive };

// A policy's name in reports and options ("rd", "progressive", "deadline", "paper", "smoothed", "equal",
// "static"), and
// back; parse_policy gives nothing for any other name.
const char* policy_name(SchedulePolicy policy);
std::optional<SchedulePolicy> parse_policy(const std::string& name);

struct TileRequest {
  std::size_t item = 0;     // index into TilePlan::items
  std::size_t quality = 0;  // ladder index
  std::uint64_t bytes = 0;
  double estimate = 0;      // est_k: seconds the scheduler expects the tile to take
  double compensation = 0;  // Delta t_k: the part of est_k that compensates earlier tiles (paper policies)
  bool upgrade = false;     // a second, better copy of a tile already delivered
  double cancelAt = std::numeric_limits<double>::infinity();  // texture-phase time at which to give up on it
};

class TileScheduler {
 public:
  virtual ~TileScheduler() = default;
  // The next tile, or nothing when the texture is done. `elapsed`: seconds since the texture phase began.
  virtual std::optional<TileRequest> next(double elapsed) = 0;
  // The tile arrived after `actual` seconds.
  virtual void completed(const TileRequest& request, double actual) = 0;
  // The tile failed, or was cancelled, after `spent` seconds; the scheduler may ask for it again.
  virtual void failed(const TileRequest& request, double spent) = 0;
  // Items the scheduler gave up on (they keep the fallback texture).
  virtual std::vector<std::size_t> dropped() const { return {}; }
};

// `base_share`: the rd policy's (0: no base phase), for the experiments that choose it.
std::unique_ptr<TileScheduler> make_scheduler(SchedulePolicy policy, const TilePlan& plan, double base_share = kAnytimeBaseShare);

// The harmonic weights of Algorithm 1 for `remaining` slots: weight j (0-based) = 1 / ((j + 2) sigma),
// sigma = sum over j of 1 / (j + 2). They sum to 1.
std::vector<double> harmonic_weights(std::size_t remaining);

// Harmonic mean of the last `window` throughputs (bytes per second); the initial value until any arrive.
class ThroughputEstimate {
 public:
  ThroughputEstimate(double initial, std::size_t window) : initial_(initial), window_(window) {}
  void add(double bytes_per_second);  // one tile's throughput; zero, negative or non-finite ones are ignored
  double value() const;               // bytes per second
  double last() const { return samples_.empty() ? initial_ : samples_.back(); }

 private:
  double initial_;
  std::size_t window_;
  std::vector<double> samples_;
};

// What a request costs on this link: a fixed overhead per request (latency, server time) plus bytes at a
// rate, fitted by least squares over the last `window` tiles (act = overhead + bytes / rate). Until the
// tiles differ enough in size to separate the two, the overhead is taken as zero and the rate is the
// harmonic mean throughput.
class LinkModel {
 public:
  LinkModel(double initial_rate, std::size_t window) : throughput_(initial_rate, window), window_(window) {}
  // One request's bytes and the seconds it took; a zero, negative or non-finite time is ignored.
  void add(std::uint64_t bytes, double seconds);
  double overhead() const { return overhead_; }
  double rate() const { return rate_ > 0 ? rate_ : throughput_.value(); }
  // Seconds for `requests` requests carrying `bytes` in total.
  double seconds(double bytes, std::size_t requests) const { return double(requests) * overhead() + bytes / rate(); }
  // Bytes one request can carry in `seconds`.
  double affordable(double seconds) const { return std::max(0.0, seconds - overhead()) * rate(); }

 private:
  void fit();
  ThroughputEstimate throughput_;
  std::size_t window_;
  std::vector<std::pair<double, double>> samples_;  // (bytes, seconds)
  double overhead_ = 0, rate_ = 0;
};

}  // namespace texmesh
