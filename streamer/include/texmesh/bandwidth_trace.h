// A measured bandwidth trace as a piecewise-constant link: the formats of ../shared/data/traces
// (two columns "seconds  Mbit/s", Pensieve style; or Mahimahi's one millisecond timestamp per 1500-byte
// delivery opportunity), looping when a transfer outlasts it. Units: bytes and seconds, KB = 1000 bytes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace texmesh {

class BandwidthTrace {
 public:
  // Throws UserError for an unreadable, empty or malformed file, or one that carries no data at all.
  static BandwidthTrace load(const std::filesystem::path& path);
  // A constant link (for tests, and for a fixed bandwidth without a recorded trace).
  static BandwidthTrace constant(double bytes_per_second);
  // The same trace with every rate multiplied by `factor` (> 0; the name is kept).
  BandwidthTrace scaled(double factor) const;

  double duration() const { return times_.back(); }
  double rate_at(double t) const;                    // bytes per second at time t (looping)
  double mean_rate(double from, double to) const;    // average over [from, to) (looping)
  double bytes_between(double from, double to) const;  // bytes the link carries in [from, to); times < 0 count as 0
  // When `bytes` have crossed the link, starting at `start`.
  double transfer_end(double start, double bytes) const;
  const std::string& name() const { return name_; }

 private:
  BandwidthTrace(std::vector<double> times, std::vector<double> rates, std::string name);
  double cumulative(double t) const;  // bytes from 0 to t, t >= 0, looping
  std::vector<double> times_;       // segment starts, times_[0] = 0, last = the period
  std::vector<double> rates_;       // bytes/s of each segment (one fewer than times_)
  std::vector<double> cumulative_;  // bytes at each segment start (same size as times_)
  std::string name_;
};

}  // namespace texmesh
