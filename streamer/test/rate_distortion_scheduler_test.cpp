// The rd policy on plans with rate-distortion tables: the deadline holds, every fetch improves its tile,
// a tile whose fallback is as good is never fetched, every tile is fetched once before any again, and
// the picture at the end beats one uniform quality at the bytes the link carried.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "texmesh/rate_distortion.h"
#include "texmesh/simulation.h"
#include "texmesh/tile_plan.h"
#include "texmesh/tile_scheduler.h"

namespace texmesh {
namespace {

// n tiles, ladder 10..100 by 10; error falls by a tile-specific factor per step, sizes grow per step; the
// lambda grid log-spaced, each row the equal-slope choice (fallback included). Tile 3's fallback is perfect.
TilePlan rd_plan(std::size_t n, double T0, double beta0, std::mt19937& rng) {
  TilePlan plan;
  std::uniform_real_distribution<double> u(0.5, 2.0);
  const std::size_t qualities = 10;
  std::vector<float> d(qualities * n), fb(n);
  std::vector<std::uint32_t> s(qualities * n);
  for (std::size_t i = 0; i < n; ++i) {
    TileItem it;
    it.tile = std::uint32_t(i);
    const double detail = u(rng), cost = u(rng), fall = 0.5 + 0.2 * u(rng);
    for (std::size_t k = 0; k < qualities; ++k) {
      it.qualities.push_back(int(10 * (k + 1)));
      it.sizes.push_back(std::uint32_t(800 * cost * (1 + 0.45 * double(k))));
      it.distortions.push_back(1e6 * detail * std::pow(fall, double(k)));
      s[k * n + i] = it.sizes.back();
      d[k * n + i] = float(it.distortions.back());
    }
    it.fallbackDistortion = i == 3 ? 0 : 1.5e6 * detail;
    fb[i] = float(it.fallbackDistortion);
    it.low = 0;
    it.high = qualities - 1;
    it.defaultIndex = 6;
    it.atGamma = {std::uint8_t(qualities - 1)};
    plan.items.push_back(it);
  }
  const TileRateDistortion table{d.data(), s.data(), fb.data(), qualities, n};
  for (int g = 0; g < 80; ++g) {
    const double lambda = std::pow(10.0, -2 + 6.0 * g / 79);
    for (std::size_t i = 0; i < n; ++i) plan.items[i].atLambda.push_back(std::uint8_t(equal_slope_index(table, i, lambda)));
    plan.lambdas.push_back(lambda);
  }
  plan.lambdaCount = 80;
  plan.gammaCount = 1;
  plan.T0 = T0;
  plan.beta0 = beta0;
  plan.D1 = T0 * beta0;
  return plan;
}

double final_distortion(const TilePlan& plan, const TransferOutcome& o) {
  std::vector<double> d(plan.items.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = plan.items[i].fallbackDistortion;
  for (const TileEvent& e : o.events)
    if (!e.cancelled && e.fault.empty()) d[e.tile] = std::min(d[e.tile], plan.items[e.tile].distortions[std::size_t(e.quality / 10 - 1)]);
  double total = 0;
  for (double x : d) total += x;
  return total;
}

TEST(RateDistortionScheduler, KeepsTheDeadlineAndEveryFetchImprovesItsTile) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    const TilePlan plan = rd_plan(48, 8, 4000 + 150 * trial, rng);
    const BandwidthTrace link = BandwidthTrace::constant(plan.beta0 * (0.3 + 0.045 * trial));
    const TransferOutcome o = simulate_transfer(plan, SchedulePolicy::RateDistortion, link, 0, 0.01);
    ASSERT_LE(o.finish, plan.T0 + 1e-9) << "trial " << trial;
    std::vector<double> have(plan.items.size());
    for (std::size_t i = 0; i < have.size(); ++i) have[i] = plan.items[i].fallbackDistortion;
    for (const TileEvent& e : o.events) {
      ASSERT_NE(e.tile, 3u) << "the tile whose fallback is perfect is never fetched";
      const double d = plan.items[e.tile].distortions[std::size_t(e.quality / 10 - 1)];
      ASSERT_LT(d, have[e.tile]) << "trial " << trial << ": tile " << e.tile << " fetched at q" << e.quality << " without improving it";
      if (!e.cancelled) have[e.tile] = d;
    }
    EXPECT_EQ(o.keptFallback, 1u);
  }
}

TEST(RateDistortionScheduler, EveryTileIsFetchedOnceBeforeAnyIsFetchedAgain) {
  std::mt19937 rng(9);
  // Links that carry every tile at some quality (on a slower one the plan leaves some at their fallback
  // and may rightly raise others first).
  for (double rate : {20000.0, 60000.0}) {
    const TilePlan plan = rd_plan(48, 10, rate, rng);
    const TransferOutcome o = simulate_transfer(plan, SchedulePolicy::RateDistortion, BandwidthTrace::constant(rate), 0, 0.0);
    std::vector<bool> seen(plan.items.size(), false);
    std::size_t first_fetches = 0;
    bool upgraded = false;
    for (const TileEvent& e : o.events) {
      if (e.upgrade) {
        upgraded = true;
        continue;
      }
      EXPECT_FALSE(upgraded) << rate << " B/s: tile " << e.tile << " fetched the first time after an upgrade";
      EXPECT_FALSE(seen[e.tile]);
      seen[e.tile] = true;
      ++first_fetches;
    }
    EXPECT_EQ(first_fetches, plan.items.size() - 1) << rate << " B/s: every tile but the perfect one";
    EXPECT_GT(o.upgrades, 0u) << rate << " B/s: the rest of the time raises qualities";
  }
}

TEST(RateDistortionScheduler, BeatsUniformQualityAtTheBytesTheLinkCarried) {
  std::mt19937 rng(3);
  // Where the link binds, the equal-slope plan wins outright; where it carries nearly every tile at its
  // best (25 KB/s here), the bases fetched first cost up to their share and the end stays within 1 dB.
  for (double rate : {6000.0, 12000.0, 25000.0}) {
    const TilePlan plan = rd_plan(48, 10, rate, rng);
    const TransferOutcome o = simulate_transfer(plan, SchedulePolicy::RateDistortion, BandwidthTrace::constant(rate), 0, 0.0);
    double carried = 0;
    for (const TileEvent& e : o.events) carried += double(e.bytes);
    // Uniform: every tile at one quality, linear between the two ladder steps around `carried`.
    std::vector<double> bytes(1, 0.0), dist(1, 0.0);
    for (const TileItem& it : plan.items) dist[0] += it.fallbackDistortion;
    for (std::size_t k = 0; k < 10; ++k) {
      double b = 0, dd = 0;
      for (const TileItem& it : plan.items) b += it.sizes[k], dd += it.distortions[k];
      bytes.push_back(b);
      dist.push_back(dd);
    }
    double uniform = dist.back();
    for (std::size_t k = 1; k < bytes.size(); ++k)
      if (carried <= bytes[k]) {
        const double f = (carried - bytes[k - 1]) / (bytes[k] - bytes[k - 1]);
        uniform = std::exp(std::log(dist[k - 1]) + f * (std::log(dist[k]) - std::log(dist[k - 1])));  // linear in dB
        break;
      }
    EXPECT_LT(final_distortion(plan, o), uniform * (rate > 20000 ? 1.26 : 1.0)) << rate << " B/s, " << carried << " bytes carried";
  }
}

}  // namespace
}  // namespace texmesh
