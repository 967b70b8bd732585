#include "texmesh/tile_scheduler.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "rate_distortion_scheduler.h"

namespace texmesh {

const char* policy_name(SchedulePolicy p) {
  switch (p) {
    case SchedulePolicy::Paper: return "paper";
    case SchedulePolicy::Smoothed: return "smoothed";
    case SchedulePolicy::Equal: return "equal";
    case SchedulePolicy::Static: return "static";
    case SchedulePolicy::Deadline: return "deadline";
    case SchedulePolicy::RateDistortion: return "rd";
    case SchedulePolicy::Progressive: return "progressive";
  }
  return "?";
}

std::optional<SchedulePolicy> parse_policy(const std::string& name) {
  for (SchedulePolicy p : {SchedulePolicy::Paper, SchedulePolicy::Smoothed, SchedulePolicy::Equal, SchedulePolicy::Static, SchedulePolicy::Deadline,
                          SchedulePolicy::RateDistortion, SchedulePolicy::Progressive})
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

void LinkModel::add(std::uint64_t bytes, double seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds)) return;
  throughput_.add(double(bytes) / seconds);
  samples_.emplace_back(double(bytes), seconds);
  if (samples_.size() > window_) samples_.erase(samples_.begin());
  fit();
}

void LinkModel::fit() {
  overhead_ = 0;
  rate_ = 0;
  const double n = double(samples_.size());
  if (samples_.size() < 3) return;
  double mb = 0, mt = 0;
  for (const auto& [b, t] : samples_) {
    mb += b / n;
    mt += t / n;
  }
  double sbb = 0, sbt = 0, min_t = samples_.front().second;
  for (const auto& [b, t] : samples_) {
    sbb += (b - mb) * (b - mb);
    sbt += (b - mb) * (t - mt);
    min_t = std::min(min_t, t);
  }
  // Sizes within 20% of each other cannot tell overhead from rate.
  if (sbb < 0.04 * mb * mb * n || !(sbt > 0)) return;
  const double per_byte = sbt / sbb;
  const double overhead = std::clamp(mt - per_byte * mb, 0.0, min_t);
  // Refit the rate with the overhead fixed, so the model passes through the samples' mean.
  const double rate = mb / std::max(mt - overhead, 1e-9);
  if (overhead > 0 && rate > 0 && std::isfinite(rate)) {
    overhead_ = overhead;
    rate_ = rate;
  }
}

namespace {

// Algorithm 1 and its two variants, which differ only in how they read the bandwidth and share Delta T.
class HarmonicScheduler final : public TileScheduler {
 public:
  enum class Share { Harmonic, Equal };
  HarmonicScheduler(const TilePlan& plan, Share share, std::size_t window)
      : plan_(plan), share_(share), bandwidth_(plan.beta0, window), attempts_(plan.items.size(), 0), slot_compensation_(plan.items.size(), 0.0) {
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
    // Eq. 8 over the chosen list's own total D_i(Gamma) rather than D_1: the estimates then add up to T_0
    // exactly, where D_1's gap to the nearest grid point (1.7% on the paper-like bundle) would remain
    // as a systematic surplus no compensation sees.
    const double planned = plan_.T0 * double(plan_.size(r.item, plan_.items[r.item].atGamma[plan_.gamma])) / double(plan_.plannedBytes);
    r.compensation = slot_compensation_[std::min(slot_, slot_compensation_.size() - 1)];
    r.estimate = planned + r.compensation;                        // eq. 12
    const double affordable = bandwidth_.value() * r.estimate;     // eq. 13, 14
    r.quality = plan_.fit(r.item, affordable);
    r.bytes = plan_.size(r.item, r.quality);
    return r;
  }

  void completed(const TileRequest& r, double actual) override {
    bandwidth_.add(double(r.bytes) / std::max(actual, 1e-9));  // eq. 9
    remaining_.erase(std::find(remaining_.begin(), remaining_.end(), r.item));
    spread(r.estimate - actual);                               // eq. 10, 11
    retry_ = false;
  }

  void failed(const TileRequest& r, double spent) override {
    retry_ = ++attempts_[r.item] < kMaxTileAttempts;
    if (!retry_) {  // it keeps the fallback texture
      remaining_.erase(std::find(remaining_.begin(), remaining_.end(), r.item));
      dropped_.push_back(r.item);
    }
    spread(r.estimate - spent);  // the time is gone all the same; a retried tile takes another slot
  }

  std::vector<std::size_t> dropped() const override { return dropped_; }

 private:
  // Spreads the last slot's Delta T over the slots still to come: one per tile not yet delivered (a
  // retried tile is among them), however many slots failures have added.
  void spread(double delta) {
    const std::size_t left = remaining_.size();
    if (slot_compensation_.size() < slot_ + 1 + left) slot_compensation_.resize(slot_ + 1 + left, 0.0);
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
  std::vector<std::size_t> dropped_;
  std::vector<int> attempts_;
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
  void completed(const TileRequest&, double) override {
    ++next_;
    attempts_ = 0;
  }
  void failed(const TileRequest&, double) override {
    if (++attempts_ < kMaxTileAttempts) return;
    dropped_.push_back(next_++);
    attempts_ = 0;
  }
  std::vector<std::size_t> dropped() const override { return dropped_; }

 private:
  const TilePlan& plan_;
  std::size_t next_ = 0;
  int attempts_ = 0;
  std::vector<std::size_t> dropped_;
};

class DeadlineScheduler final : public TileScheduler {
 public:
  explicit DeadlineScheduler(const TilePlan& plan) : plan_(plan), link_(plan.beta0, 8), delivered_(plan.items.size(), -1), attempts_(plan.items.size(), 0) {
    for (std::size_t i = 0; i < plan.items.size(); ++i) remaining_.push_back(i);
  }

  std::optional<TileRequest> next(double elapsed) override {
    const double left = plan_.T0 * (1 - kDeadlineReserve) - elapsed;
    if (left <= 0) return give_up();
    auto fits = [&](double bytes, std::size_t requests) { return link_.seconds(bytes, requests) <= left; };
    while (!remaining_.empty()) {
      // The highest qualities (lowest Gamma index) at which every remaining tile still arrives in time.
      std::size_t lo = 0, hi = plan_.gammaCount;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (fits(double(remaining_bytes(mid)), remaining_.size())) hi = mid;
        else lo = mid + 1;
      }
      std::size_t quality;
      const std::size_t item = remaining_.front();
      if (lo < plan_.gammaCount) {
        quality = plan_.items[item].atGamma[lo];
      } else {
        // Not even the lowest qualities fit: the densest tiles go first at their lowest quality. The sparsest
        // are not dropped yet: they are dropped only when the time runs out, so a link that recovers (or a
        // first estimate that was too gloomy) still gets them.
        quality = plan_.items[item].low;
      }
      // The next tile itself must fit in the time left, else a lower quality, else it is dropped.
      while (quality > plan_.items[item].low && !fits(double(plan_.size(item, quality)), 1)) --quality;
      if (!fits(double(plan_.size(item, quality)), 1) || attempts_[item] >= kMaxTileAttempts) {
        drop(item);
        continue;
      }
      return request(item, quality, false);
    }
    return upgrade(left);
  }

  void completed(const TileRequest& r, double actual) override {
    link_.add(r.bytes, actual);
    delivered_[r.item] = int(r.quality);
    if (!r.upgrade) remaining_.erase(std::find(remaining_.begin(), remaining_.end(), r.item));
  }

  // A failed request says nothing reliable about the link (a 404 is quick, a stall slow); its time is
  // gone all the same and the next plan sees that through `elapsed`.
  void failed(const TileRequest& r, double) override {
    ++attempts_[r.item];
    if (r.upgrade) upgraded_out_.push_back(r.item);
  }

  std::vector<std::size_t> dropped() const override { return dropped_; }

 private:
  TileRequest request(std::size_t item, std::size_t quality, bool upgrade) const {
    TileRequest r;
    r.item = item;
    r.quality = quality;
    r.bytes = plan_.size(item, quality);
    r.estimate = link_.seconds(double(r.bytes), 1);
    r.upgrade = upgrade;
    r.cancelAt = plan_.T0;
    return r;
  }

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
  std::optional<TileRequest> upgrade(double left) {
    double time = 0;
    std::vector<std::size_t> revived;
    for (std::size_t item : dropped_) {
      const double cost = link_.seconds(double(plan_.size(item, plan_.items[item].low)), 1);
      if (attempts_[item] >= kMaxTileAttempts || time + cost > left) continue;
      revived.push_back(item);
      time += cost;
    }
    if (!revived.empty() && !reviving_) {
      for (std::size_t item : revived) dropped_.erase(std::find(dropped_.begin(), dropped_.end(), item));
      remaining_ = revived;
      std::sort(remaining_.begin(), remaining_.end());  // F_list order is item order
      reviving_ = true;  // one revival per call: the re-plan cannot bounce back here
      auto r = next(plan_.T0 * (1 - kDeadlineReserve) - left);  // planned like any other remaining tiles
      reviving_ = false;
      return r;
    }
    const double affordable = link_.affordable(left);
    for (std::size_t item = 0; item < plan_.items.size(); ++item) {
      if (delivered_[item] < 0 || std::find(upgraded_out_.begin(), upgraded_out_.end(), item) != upgraded_out_.end()) continue;
      const std::size_t best = plan_.fit(item, affordable);
      if (best <= std::size_t(delivered_[item]) || double(plan_.size(item, best)) > affordable) continue;
      return request(item, best, true);
    }
    return std::nullopt;
  }

  const TilePlan& plan_;
  LinkModel link_;
  std::vector<std::size_t> remaining_, dropped_, upgraded_out_;
  std::vector<int> delivered_;
  std::vector<int> attempts_;
  bool reviving_ = false;
};

}  // namespace

std::unique_ptr<TileScheduler> make_scheduler(SchedulePolicy p, const TilePlan& plan, double base_share) {
  switch (p) {
    case SchedulePolicy::Paper: return std::make_unique<HarmonicScheduler>(plan, HarmonicScheduler::Share::Harmonic, 1);
    case SchedulePolicy::Smoothed: return std::make_unique<HarmonicScheduler>(plan, HarmonicScheduler::Share::Harmonic, 5);
    case SchedulePolicy::Equal: return std::make_unique<HarmonicScheduler>(plan, HarmonicScheduler::Share::Equal, 1);
    case SchedulePolicy::Static: return std::make_unique<StaticScheduler>(plan);
    case SchedulePolicy::Deadline: return std::make_unique<DeadlineScheduler>(plan);
    case SchedulePolicy::RateDistortion:
    case SchedulePolicy::Progressive:  // the ladder's part of it: bundles without the stream
      if (plan.lambdaCount == 0) return std::make_unique<DeadlineScheduler>(plan);
      return make_rate_distortion_scheduler(plan, base_share);
  }
  return nullptr;
}

}  // namespace texmesh
