// The rate-distortion policy (tile_scheduler.h): equal-slope qualities from the bundle's lambda tables,
// fetched in an order that keeps the texture as good as the bytes so far allow.
#include <algorithm>
#include <cmath>

#include "rate_distortion_scheduler.h"

namespace texmesh {
namespace {

// A base costs at most this fraction of the tile at its target.
constexpr double kBaseSizeRatio = 0.35;

class RateDistortionScheduler final : public TileScheduler {
 public:
  RateDistortionScheduler(const TilePlan& plan, double base_share)
      : plan_(plan), base_share_(base_share), link_(plan.beta0, 8), delivered_(plan.items.size(), kKeepFallback), attempts_(plan.items.size(), 0),
        wanted_(plan.items.size(), false) {}

  std::optional<TileRequest> next(double elapsed) override {
    const double left = plan_.T0 * (1 - kDeadlineReserve) - elapsed;
    if (left <= 0) return std::nullopt;
    const std::size_t n = plan_.items.size();
    // Base row: the qualities every tile not yet fetched gets first, within base_share of what the time
    // left can carry. Target row: the best qualities whose fetches, bases included, fit the time left.
    const std::size_t base = base_row(left);
    const std::size_t target = first_row([&](std::size_t g) {
      const auto [bytes, requests] = cost(g, base);
      return link_.seconds(double(bytes), requests) <= left;
    });
    for (std::size_t i = 0; i < n; ++i) wanted_[i] = live(i) && better(i, target_choice(i, target), delivered_[i]);
    // First every tile's base, best gain per byte first; then upgrades to the target, the same way.
    std::optional<TileRequest> best;
    double best_gain = 0;
    for (int phase = 0; phase < 2 && !best; ++phase)
      for (std::size_t i = 0; i < n; ++i) {
        if (!wanted_[i]) continue;
        std::size_t q = phase == 0 ? base_choice(i, base, target) : target_choice(i, target);
        if (phase == 0 && (delivered_[i] != kKeepFallback || q == kKeepFallback)) continue;
        q = affordable(i, q, target, left);
        if (q == kKeepFallback || !better(i, q, delivered_[i])) continue;
        const double gain = (plan_.distortion(i, delivered_[i]) - plan_.distortion(i, q)) / double(plan_.size(i, q));
        if (!best || gain > best_gain) {
          best = request(i, q);
          best_gain = gain;
        }
      }
    // Time to spare, yet not enough to take every tile to a better row: of all upgrades that fit, the one
    // of the most gain per byte (a jump of several steps included, so a tile is not fetched at every
    // step on the way).
    const bool spare = !best && !wanted_any();
    for (std::size_t i = 0; spare && i < n; ++i) {
      if (!live(i)) continue;
      for (std::size_t q = 0; q < plan_.items[i].sizes.size(); ++q) {
        if (!better(i, q, delivered_[i]) || link_.seconds(double(plan_.size(i, q)), 1) > left) continue;
        const double gain = (plan_.distortion(i, delivered_[i]) - plan_.distortion(i, q)) / double(plan_.size(i, q));
        if (!best || gain > best_gain) {
          best = request(i, q);
          best_gain = gain;
        }
      }
    }
    return best;
  }

  void completed(const TileRequest& r, double actual) override {
    link_.add(r.bytes, actual);
    delivered_[r.item] = std::uint8_t(r.quality);
  }

  void failed(const TileRequest& r, double) override { ++attempts_[r.item]; }

  // Tiles the last plan wanted but that did not arrive (or failed too often): they keep what they have.
  std::vector<std::size_t> dropped() const override {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < plan_.items.size(); ++i)
      if (delivered_[i] == kKeepFallback && (wanted_[i] || attempts_[i] >= kMaxTileAttempts)) out.push_back(i);
    return out;
  }

 private:
  bool live(std::size_t i) const { return attempts_[i] < kMaxTileAttempts; }
  bool wanted_any() const { return std::find(wanted_.begin(), wanted_.end(), true) != wanted_.end(); }

  // Tile i's choice at row g. Still at its fallback: the table's. Fetched already: the equal-slope choice
  // among what is left, where staying costs nothing and any better quality costs the whole tile again;
  // the table's choice would price an upgrade as the step between two sizes, which a baseline JPEG
  // cannot be fetched as.
  std::size_t target_choice(std::size_t i, std::size_t g) const {
    const std::size_t have = delivered_[i];
    if (have == kKeepFallback) return plan_.items[i].atLambda[g];
    const TileItem& it = plan_.items[i];
    const double lambda = plan_.lambdas[g];
    std::size_t best = have;
    double best_cost = it.distortions[have];
    for (std::size_t k = 0; k < it.distortions.size(); ++k) {
      const double c = it.distortions[k] + lambda * double(it.sizes[k]);
      if (it.distortions[k] < it.distortions[have] && c < best_cost) best = k, best_cost = c;
    }
    return best;
  }
  bool better(std::size_t i, std::size_t q, std::size_t than) const { return q != kKeepFallback && plan_.distortion(i, q) < plan_.distortion(i, than); }

  // Bytes and requests that take every live tile to row `target`, through its base (row `base`) when it
  // has nothing yet.
  std::pair<std::uint64_t, std::size_t> cost(std::size_t target, std::size_t base) const {
    std::uint64_t bytes = 0;
    std::size_t requests = 0;
    for (std::size_t i = 0; i < plan_.items.size(); ++i) {
      if (!live(i)) continue;
      std::size_t have = delivered_[i];
      const std::size_t b = base_choice(i, base, target);
      if (have == kKeepFallback && better(i, b, have)) {
        bytes += plan_.size(i, b), ++requests;
        have = b;
      }
      const std::size_t t = target_choice(i, target);
      if (better(i, t, have)) bytes += plan_.size(i, t), ++requests;
    }
    return {bytes, requests};
  }

  // The base of tile i: its choice at the base row, never above its target (the plan never lowers a tile
  // it has fetched).
  std::size_t base_choice(std::size_t i, std::size_t base, std::size_t target) const {
    const std::size_t b = plan_.items[i].atLambda[std::max(base, target)], t = target_choice(i, target);
    // A base that is not much cheaper than the target would make its upgrade fetch the tile twice for
    // little: the tile goes straight to its target.
    if (b == kKeepFallback || t == kKeepFallback || double(plan_.size(i, b)) > kBaseSizeRatio * double(plan_.size(i, t))) return t;
    return b;
  }

  // The row whose bytes over the tiles still at their fallback stay within base_share of what the time
  // left carries; with base_share 0 there is no base phase (row 0: bases are the targets).
  std::size_t base_row(double left) const {
    if (!(base_share_ > 0)) return 0;
    std::size_t waiting = 0, alive = 0;
    for (std::size_t i = 0; i < plan_.items.size(); ++i) waiting += live(i) && delivered_[i] == kKeepFallback, alive += live(i);
    if (waiting == 0) return 0;
    // The share shrinks with the tiles still waiting, so the last bases are no richer than the first.
    const double budget = base_share_ * link_.affordable(left) * double(waiting) / double(alive);
    return first_row([&](std::size_t g) {
      std::uint64_t bytes = 0;
      std::size_t requests = 0;
      for (std::size_t i = 0; i < plan_.items.size(); ++i) {
        const std::size_t q = plan_.items[i].atLambda[g];
        if (live(i) && delivered_[i] == kKeepFallback && q != kKeepFallback) bytes += plan_.size(i, q), ++requests;
      }
      return double(bytes) + double(requests) * link_.overhead() * link_.rate() <= budget;
    });
  }

  // The first (best) row that fits, by bisection: the rows' bytes fall with the row index, so fitting
  // is monotone (the last row when none fits).
  template <typename Fits>
  std::size_t first_row(Fits&& fits) const {
    std::size_t lo = 0, hi = plan_.lambdaCount - 1;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (fits(mid)) hi = mid;
      else lo = mid + 1;
    }
    return lo;
  }

  // Quality q of tile i if it arrives in the time left, else its choice at the next cheaper rows that does.
  std::size_t affordable(std::size_t i, std::size_t q, std::size_t row, double left) const {
    for (std::size_t g = row; q != kKeepFallback && link_.seconds(double(plan_.size(i, q)), 1) > left; ++g) {
      if (g + 1 >= plan_.lambdaCount) return kKeepFallback;
      const std::size_t cheaper = target_choice(i, g + 1);
      if (cheaper == kKeepFallback || plan_.size(i, cheaper) < plan_.size(i, q)) q = cheaper;
    }
    return q;
  }

  TileRequest request(std::size_t item, std::size_t quality) const {
    TileRequest r;
    r.item = item;
    r.quality = quality;
    r.bytes = plan_.size(item, quality);
    r.estimate = link_.seconds(double(r.bytes), 1);
    r.upgrade = delivered_[item] != kKeepFallback;
    r.cancelAt = plan_.T0;
    return r;
  }

  const TilePlan& plan_;
  double base_share_;
  LinkModel link_;
  std::vector<std::uint8_t> delivered_;  // ladder index, or kKeepFallback
  std::vector<int> attempts_;
  std::vector<bool> wanted_;  // the last plan would fetch it
};

}  // namespace

std::unique_ptr<TileScheduler> make_rate_distortion_scheduler(const TilePlan& plan, double base_share) {
  return std::make_unique<RateDistortionScheduler>(plan, base_share);
}

}  // namespace texmesh
