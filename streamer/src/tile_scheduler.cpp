#include "texmesh/tile_scheduler.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace texmesh {

const char* policy_name(SchedulePolicy p) {
  switch (p) {
    case SchedulePolicy::Paper: return "paper";
    case SchedulePolicy::Smoothed: return "smoothed";
    case SchedulePolicy::Equal: return "equal";
    case SchedulePolicy::Static: return "static";
    case SchedulePolicy::Deadline: return "deadline";
  }
  return "?";
}

std::optional<SchedulePolicy> parse_policy(const std::string& name) {
  for (SchedulePolicy p : {SchedulePolicy::Paper, SchedulePolicy::Smoothed, SchedulePolicy::Equal, SchedulePolicy::Static, SchedulePolicy::Deadline})
    if (name == policy_name(p)) return p;
  return std::nullopt;
}

std::vector<double> harmonic_weights(std::size_t remaining) {
  std::vector<double> w(remaining);
  double sigma = 0;
  for (std::size_t j = 0; j < remaining; ++j) sigma += 1.0 / double(j + 2);
  for (std::size_t j = 0; j < remaining; ++j) w[j] = 1.0 / (double(j + 2) * sigma);
  return w;
}

void ThroughputEstimate::add(double bps) {
  if (!(bps > 0) || !std::isfinite(bps)) return;
  samples_.push_back(bps);
  if (samples_.size() > window_) samples_.erase(samples_.begin());
}

double ThroughputEstimate::value() const {
  if (samples_.empty()) return initial_;
  double inv = 0;
  for (double s : samples_) inv += 1.0 / s;
  return double(samples_.size()) / inv;
}

namespace {

// Algorithm 1 and its two variants, which differ only in how they read the bandwidth and share Delta T.
class HarmonicScheduler final : public TileScheduler {
 public:
  enum class Share { Harmonic, Equal };
  HarmonicScheduler(const TilePlan& plan, Share share, std::size_t window)
      : plan_(plan), share_(share), bandwidth_(plan.beta0, window), slot_compensation_(plan.items.size(), 0.0) {
    for (std::size_t i = 0; i < plan.items.size(); ++i) remaining_.push_back(i);
    // F-bar: the tile of quality Q_i, eta closest to Gamma (the middle of F_list).
    std::size_t best = 0;
    for (std::size_t i = 1; i < plan.items.size(); ++i)
      if (std::fabs(plan.items[i].eta - plan.gammaValue) < std::fabs(plan.items[best].eta - plan.gammaValue)) best = i;
    first_ = best;
  }

  std::optional<TileRequest> next(double) override {
    if (remaining_.empty()) return std::nullopt;
    TileRequest r;
    if (slot_ == 0 && !retry_) {
      r.item = first_;
      r.quality = plan_.items[first_].atGamma[plan_.gamma];
      r.bytes = plan_.size(first_, r.quality);
      r.estimate = double(r.bytes) / plan_.beta0;  // eq. 7
      return r;
    }
    // Leftmost (densest, sent at reduced quality) when the link has been slower than estimated, else
    // rightmost (sparsest, raised quality).
    const bool slower = bandwidth_.value() <= plan_.beta0;
    r.item = slower ? remaining_.front() : remaining_.back();
    const double planned = plan_.T0 * double(plan_.size(r.item, plan_.items[r.item].atGamma[plan_.gamma])) / plan_.D1;  // eq. 8
    r.compensation = slot_compensation_[std::min(slot_, slot_compensation_.size() - 1)];
    r.estimate = planned + r.compensation;                        // eq. 12
    const double affordable = bandwidth_.value() * r.estimate;     // eq. 13, 14
    r.quality = plan_.fit(r.item, affordable);
    r.bytes = plan_.size(r.item, r.quality);
    return r;
  }

  void completed(const TileRequest& r, double actual) override {
    bandwidth_.add(double(r.bytes) / std::max(actual, 1e-9));  // eq. 9
    spread(r.estimate - actual);                               // eq. 10, 11
    remaining_.erase(std::find(remaining_.begin(), remaining_.end(), r.item));
    retry_ = false;
  }

  void failed(const TileRequest& r, double spent) override {
    spread(r.estimate - spent);  // the time is gone all the same; the tile is asked for again
    retry_ = true;
  }

 private:
  void spread(double delta) {
    const std::size_t left = plan_.items.size() - slot_ - 1;
    if (left > 0) {
      if (share_ == Share::Harmonic) {
        const std::vector<double> w = harmonic_weights(left);
        for (std::size_t j = 0; j < left; ++j) slot_compensation_[slot_ + 1 + j] += delta * w[j];
      } else {
        for (std::size_t j = 0; j < left; ++j) slot_compensation_[slot_ + 1 + j] += delta / double(left);
      }
    }
    ++slot_;
    if (slot_ >= slot_compensation_.size()) slot_compensation_.push_back(0.0);  // retries add slots
  }

  const TilePlan& plan_;
  Share share_;
  ThroughputEstimate bandwidth_;
  std::deque<std::size_t> remaining_;
  std::vector<double> slot_compensation_;  // Delta t per transmission slot
  std::size_t slot_ = 0, first_ = 0;
  bool retry_ = false;
};

class StaticScheduler final : public TileScheduler {
 public:
  explicit StaticScheduler(const TilePlan& plan) : plan_(plan) {}
  std::optional<TileRequest> next(double) override {
    if (next_ >= plan_.items.size()) return std::nullopt;
    TileRequest r;
    r.item = next_;
    r.quality = plan_.items[next_].defaultIndex;
    r.bytes = plan_.size(next_, r.quality);
    r.estimate = double(r.bytes) / plan_.beta0;
    return r;
  }
  void completed(const TileRequest&, double) override { ++next_; }
  void failed(const TileRequest&, double) override {}

 private:
  const TilePlan& plan_;
  std::size_t next_ = 0;
};

class DeadlineScheduler final : public TileScheduler {
 public:
  explicit DeadlineScheduler(const TilePlan& plan) : plan_(plan), bandwidth_(plan.beta0, 5), delivered_(plan.items.size(), -1), attempts_(plan.items.size(), 0) {
    for (std::size_t i = 0; i < plan.items.size(); ++i) remaining_.push_back(i);
  }

  std::optional<TileRequest> next(double elapsed) override {
    const double left = plan_.T0 * (1 - kReserve) - elapsed;
    if (left <= 0) return give_up();
    const double rate = bandwidth_.value();
    while (!remaining_.empty()) {
      const double budget = rate * left;
      // The highest qualities (lowest Gamma index) whose remaining total fits the budget.
      std::size_t lo = 0, hi = plan_.gammaCount;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (double(remaining_bytes(mid)) <= budget) hi = mid;
        else lo = mid + 1;
      }
      std::size_t quality;
      const std::size_t item = remaining_.front();
      if (lo < plan_.gammaCount) {
        quality = plan_.items[item].atGamma[lo];
      } else {
        // Not even the lowest qualities fit: drop the sparsest tiles until the rest can make it.
        std::uint64_t lowest = 0;
        for (std::size_t i : remaining_) lowest += plan_.size(i, plan_.items[i].low);
        while (remaining_.size() > 1 && double(lowest) > budget) {
          lowest -= plan_.size(remaining_.back(), plan_.items[remaining_.back()].low);
          drop(remaining_.back());
        }
        quality = plan_.items[item].low;
      }
      // The next tile itself must fit in the time left, else a lower quality, else it is dropped.
      while (quality > plan_.items[item].low && double(plan_.size(item, quality)) > budget) --quality;
      if (double(plan_.size(item, quality)) > budget || attempts_[item] >= kMaxAttempts) {
        drop(item);
        continue;
      }
      TileRequest r;
      r.item = item;
      r.quality = quality;
      r.bytes = plan_.size(item, quality);
      r.estimate = double(r.bytes) / rate;
      r.cancelAt = plan_.T0;
      return r;
    }
    return upgrade(left, rate);
  }

  void completed(const TileRequest& r, double actual) override {
    bandwidth_.add(double(r.bytes) / std::max(actual, 1e-9));
    delivered_[r.item] = int(r.quality);
    if (!r.upgrade) remaining_.erase(std::find(remaining_.begin(), remaining_.end(), r.item));
  }

  void failed(const TileRequest& r, double spent) override {
    // A failure or cancellation says the link delivered less than hoped: count it as a slow sample.
    if (spent > 0) bandwidth_.add(double(r.bytes) / spent * 0.5);
    ++attempts_[r.item];
    if (r.upgrade) upgraded_out_.push_back(r.item);
  }

  std::vector<std::size_t> dropped() const override { return dropped_; }

 private:
  static constexpr double kReserve = 0.003;  // of T0: slack for the last tile's estimate
  static constexpr int kMaxAttempts = 3;

  std::uint64_t remaining_bytes(std::size_t g) const {
    std::uint64_t total = 0;
    for (std::size_t i : remaining_) total += plan_.size(i, plan_.items[i].atGamma[g]);
    return total;
  }

  void drop(std::size_t item) {
    remaining_.erase(std::find(remaining_.begin(), remaining_.end(), item));
    dropped_.push_back(item);
  }

  std::optional<TileRequest> give_up() {
    while (!remaining_.empty()) drop(remaining_.front());
    return std::nullopt;
  }

  // Every tile is in or dropped: spend what time is left first on dropped tiles (densest first, as many as
  // their lowest qualities allow, if the link turned out faster than feared), then on re-fetching the
  // densest tiles at a higher quality.
  std::optional<TileRequest> upgrade(double left, double rate) {
    double budget = rate * left;
    std::vector<std::size_t> revived;
    for (std::size_t item : dropped_) {
      const double low = double(plan_.size(item, plan_.items[item].low));
      if (attempts_[item] >= kMaxAttempts || low > budget) continue;
      revived.push_back(item);
      budget -= low;
    }
    if (!revived.empty() && !reviving_) {
      for (std::size_t item : revived) dropped_.erase(std::find(dropped_.begin(), dropped_.end(), item));
      remaining_ = revived;
      std::sort(remaining_.begin(), remaining_.end());  // F_list order is item order
      reviving_ = true;  // one revival per call: the re-plan cannot bounce back here
      auto r = next(plan_.T0 * (1 - kReserve) - left);  // planned like any other remaining tiles
      reviving_ = false;
      return r;
    }
    for (std::size_t item = 0; item < plan_.items.size(); ++item) {
      if (delivered_[item] < 0 || std::find(upgraded_out_.begin(), upgraded_out_.end(), item) != upgraded_out_.end()) continue;
      const std::size_t best = plan_.fit(item, rate * left);
      if (best <= std::size_t(delivered_[item]) || double(plan_.size(item, best)) > rate * left) continue;
      TileRequest r;
      r.item = item;
      r.quality = best;
      r.bytes = plan_.size(item, best);
      r.estimate = double(r.bytes) / rate;
      r.upgrade = true;
      r.cancelAt = plan_.T0;
      return r;
    }
    return std::nullopt;
  }

  const TilePlan& plan_;
  ThroughputEstimate bandwidth_;
  std::vector<std::size_t> remaining_, dropped_, upgraded_out_;
  std::vector<int> delivered_;
  std::vector<int> attempts_;
  bool reviving_ = false;
};

}  // namespace

std::unique_ptr<TileScheduler> make_scheduler(SchedulePolicy p, const TilePlan& plan) {
  switch (p) {
    case SchedulePolicy::Paper: return std::make_unique<HarmonicScheduler>(plan, HarmonicScheduler::Share::Harmonic, 1);
    case SchedulePolicy::Smoothed: return std::make_unique<HarmonicScheduler>(plan, HarmonicScheduler::Share::Harmonic, 5);
    case SchedulePolicy::Equal: return std::make_unique<HarmonicScheduler>(plan, HarmonicScheduler::Share::Equal, 1);
    case SchedulePolicy::Static: return std::make_unique<StaticScheduler>(plan);
    case SchedulePolicy::Deadline: return std::make_unique<DeadlineScheduler>(plan);
  }
  return nullptr;
}

}  // namespace texmesh
