#include "texmesh/bandwidth_trace.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

constexpr double kMahimahiBin = 0.1;  // seconds: delivery opportunities are binned to 100 ms rates

bool parse_number(const std::string& s, double& v) {
  const char* b = s.data();
  const auto [end, ec] = std::from_chars(b, b + s.size(), v);
  return ec == std::errc() && end == b + s.size() && std::isfinite(v);
}

}  // namespace

BandwidthTrace::BandwidthTrace(std::vector<double> times, std::vector<double> rates, std::string name)
    : times_(std::move(times)), rates_(std::move(rates)), name_(std::move(name)) {
  cumulative_.assign(times_.size(), 0.0);
  for (std::size_t i = 0; i + 1 < times_.size(); ++i) cumulative_[i + 1] = cumulative_[i] + rates_[i] * (times_[i + 1] - times_[i]);
}

BandwidthTrace BandwidthTrace::constant(double rate) {
  if (!(rate > 0) || !std::isfinite(rate)) throw UserError("bandwidth must be a positive number of bytes per second");
  return BandwidthTrace({0.0, 1.0}, {rate}, "constant");
}

BandwidthTrace BandwidthTrace::scaled(double factor) const {
  std::vector<double> r = rates_;
  for (double& x : r) x *= factor;
  return BandwidthTrace(times_, r, name_);
}

BandwidthTrace BandwidthTrace::load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw UserError(path.string() + ": cannot read the trace");
  std::vector<std::vector<double>> rows;
  std::string line;
  std::uint64_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream fields(line);
    std::vector<double> row;
    for (std::string f; fields >> f;) {
      double v = 0;
      if (!parse_number(f, v)) throw InputError(path.string(), number, "'" + f + "' is not a number");
      row.push_back(v);
    }
    if (row.empty()) continue;
    if (row.size() > 2) throw InputError(path.string(), number, "expected 'seconds Mbit/s' or one millisecond timestamp per line");
    rows.push_back(row);
  }
  if (rows.empty()) throw InputError(path.string(), 0, "the trace is empty");
  const bool mahimahi = rows.front().size() == 1;
  std::vector<double> times, rates;
  if (mahimahi) {
    double last = 0;
    for (const auto& r : rows) {
      if (r.size() != 1 || r[0] < last || r[0] < 0) throw InputError(path.string(), 0, "Mahimahi timestamps must be one per line and not decrease");
      last = r[0];
    }
    const auto bins = static_cast<std::size_t>(std::floor(last / 1000.0 / kMahimahiBin)) + 1;
    std::vector<double> packets(bins, 0.0);
    for (const auto& r : rows) packets[static_cast<std::size_t>(r[0] / 1000.0 / kMahimahiBin)] += 1;
    for (std::size_t b = 0; b < bins; ++b) {
      times.push_back(double(b) * kMahimahiBin);
      rates.push_back(packets[b] * 1500.0 / kMahimahiBin);
    }
    times.push_back(double(bins) * kMahimahiBin);
  } else {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != 2) throw InputError(path.string(), 0, "every line needs 'seconds Mbit/s'");
      if (rows[i][1] < 0) throw InputError(path.string(), 0, "negative bandwidth");
      if (i && rows[i][0] <= rows[i - 1][0]) throw InputError(path.string(), 0, "times must increase");
      times.push_back(rows[i][0] - rows[0][0]);  // Oboe traces do not start at 0
      rates.push_back(rows[i][1] * 1e6 / 8.0);
    }
    // The last sample lasts as long as the typical interval.
    std::vector<double> gaps;
    for (std::size_t i = 1; i < times.size(); ++i) gaps.push_back(times[i] - times[i - 1]);
    std::sort(gaps.begin(), gaps.end());
    times.push_back(times.back() + (gaps.empty() ? 1.0 : gaps[gaps.size() / 2]));
  }
  BandwidthTrace t(times, rates, path.filename().string());
  if (!(t.cumulative_.back() > 0)) throw InputError(path.string(), 0, "the trace carries no data at all");
  return t;
}

double BandwidthTrace::rate_at(double t) const {
  const double period = duration();
  t = std::fmod(std::max(0.0, t), period);
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t i = std::min<std::size_t>(rates_.size() - 1, std::size_t(std::max<std::ptrdiff_t>(0, it - times_.begin() - 1)));
  return rates_[i];
}

double BandwidthTrace::cumulative(double t) const {
  const double period = duration(), total = cumulative_.back();
  const double loops = std::floor(t / period);
  const double local = t - loops * period;
  const auto it = std::upper_bound(times_.begin(), times_.end(), local);
  const std::size_t i = std::min<std::size_t>(rates_.size() - 1, std::size_t(std::max<std::ptrdiff_t>(0, it - times_.begin() - 1)));
  return loops * total + cumulative_[i] + rates_[i] * (local - times_[i]);
}

double BandwidthTrace::bytes_between(double from, double to) const { return cumulative(std::max(0.0, to)) - cumulative(std::max(0.0, from)); }

double BandwidthTrace::mean_rate(double from, double to) const { return to > from ? bytes_between(from, to) / (to - from) : rate_at(from); }

double BandwidthTrace::transfer_end(double start, double bytes) const {
  const double period = duration(), total = cumulative_.back();
  const double target = cumulative(std::max(0.0, start)) + std::max(0.0, bytes);
  const double loops = std::floor(target / total);
  double rem = target - loops * total;
  // The first segment boundary past `rem` bytes; zero-rate segments add time, not bytes.
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), rem);
  std::size_t j = std::size_t(it - cumulative_.begin());
  if (j == 0) j = 1;
  std::size_t i = j - 1;
  while (i < rates_.size() && rates_[i] <= 0) ++i;  // cannot happen after upper_bound, kept for safety
  if (i >= rates_.size()) return loops * period + period;
  rem -= cumulative_[i];
  return std::max(start, loops * period + times_[i] + rem / rates_[i]);
}

}  // namespace texmesh
