// The scheduler's equations one by one (paper, section VI), and Theorem 1 as a property.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "texmesh/simulation.h"
#include "texmesh/tile_plan.h"
#include "texmesh/tile_scheduler.h"

namespace texmesh {
namespace {

// A plan built by hand: n tiles, ladder 10..100 by 10, tile i of size (q + 1) * base_i bytes, eta
// descending, bounds 40..100, default 70, at Gamma index g the quality 100 - 10 g (clamped to the bounds).
TilePlan synthetic_plan(std::size_t n, double T0, double beta0, std::mt19937& rng) {
  TilePlan plan;
  std::uniform_real_distribution<double> base(800, 1600);
  for (std::size_t i = 0; i < n; ++i) {
    TileItem it;
    it.tile = std::uint32_t(i);
    it.eta = 1.0 - double(i) / double(n);
    const double b = base(rng);
    for (int q = 10; q <= 100; q += 10) {
      it.qualities.push_back(q);
      it.sizes.push_back(std::uint32_t(b * (1 + q / 25.0)));
    }
    it.low = 3;
    it.high = 9;
    it.defaultIndex = 6;
    for (std::size_t g = 0; g < 7; ++g) it.atGamma.push_back(std::uint8_t(9 - g));
    plan.items.push_back(it);
  }
  plan.T0 = T0;
  plan.beta0 = beta0;
  plan.D1 = T0 * beta0;
  plan.gammaCount = 7;
  plan.gamma = 6;
  for (std::size_t g = 0; g < 7; ++g) {
    std::uint64_t total = 0;
    for (const auto& it : plan.items) total += it.sizes[it.atGamma[g]];
    if (double(total) <= plan.D1) {
      plan.gamma = g;
      break;
    }
  }
  plan.gammaValue = 0.5;
  for (const auto& it : plan.items) plan.plannedBytes += it.sizes[it.atGamma[plan.gamma]], plan.defaultBytes += it.sizes[it.defaultIndex];
  return plan;
}

TEST(HarmonicWeights, AreOneOverJSigmaAndSumToOne) {
  for (std::size_t m : {1u, 2u, 5u, 255u}) {
    const auto w = harmonic_weights(m);
    double sigma = 0;
    for (std::size_t j = 2; j <= m + 1; ++j) sigma += 1.0 / double(j);  // sigma_k of Algorithm 1
    for (std::size_t j = 0; j < m; ++j) EXPECT_NEAR(w[j], 1.0 / (double(j + 2) * sigma), 1e-15);
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
    for (std::size_t j = 1; j < m; ++j) EXPECT_LT(w[j], w[j - 1]) << "later slots share less";
  }
}

TEST(ThroughputEstimate, HarmonicMeanOfTheLastFive) {
  ThroughputEstimate e(100, 5);
  EXPECT_DOUBLE_EQ(e.value(), 100);
  for (double x : {10.0, 20.0, 40.0, 40.0, 40.0, 20.0}) e.add(x);
  EXPECT_NEAR(e.value(), 5.0 / (1 / 20.0 + 1 / 40.0 + 1 / 40.0 + 1 / 40.0 + 1 / 20.0), 1e-12);  // the first sample has left
  EXPECT_DOUBLE_EQ(e.last(), 20);
}

TEST(PaperScheduler, FollowsEquations7To14) {
  std::mt19937 rng(3);
  const TilePlan plan = synthetic_plan(16, 10.0, 2000.0, rng);
  auto s = make_scheduler(SchedulePolicy::Paper, plan);
  // Eq. 7: the first tile is F-bar (eta closest to Gamma), at its planned quality, est_1 = d_1 / beta_0.
  const auto first = s->next(0);
  ASSERT_TRUE(first);
  EXPECT_NEAR(plan.items[first->item].eta, 0.5, 1.0 / 16);
  EXPECT_EQ(first->quality, plan.items[first->item].atGamma[plan.gamma]);
  EXPECT_DOUBLE_EQ(first->estimate, double(first->bytes) / plan.beta0);
  // It took twice its estimate: beta_1 = d_1 / act_1 (eq. 9) < beta_0, Delta T_1 = est_1 - act_1 (eq. 10).
  const double act = 2 * first->estimate;
  s->completed(*first, act);
  const double beta1 = double(first->bytes) / act, delta = first->estimate - act;
  const auto second = s->next(act);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->item, 0u) << "the link was slower: the leftmost (densest) remaining tile goes next";
  // Eq. 11 and 12: est_2 = est_g + Delta T_1 / (2 sigma_1), est_g = T0 d_g / D(Gamma) (eq. 8 over the chosen list).
  const double est_g = plan.T0 * double(plan.size(0, plan.items[0].atGamma[plan.gamma])) / double(plan.plannedBytes);
  const double w = harmonic_weights(15)[0];
  EXPECT_NEAR(second->compensation, delta * w, 1e-12);
  EXPECT_NEAR(second->estimate, est_g + delta * w, 1e-12);
  // Eq. 13 and 14: d_2 = beta_1 est_2; the quality is the ladder entry that fits d_2, within the bounds.
  EXPECT_EQ(second->quality, plan.fit(0, beta1 * second->estimate));
  EXPECT_GE(second->quality, plan.items[0].low);
  EXPECT_LE(second->quality, plan.items[0].high);
  // A faster link sends the rightmost (sparsest) tile next.
  s->completed(*second, second->estimate / 4);
  EXPECT_EQ(s->next(act + second->estimate / 4)->item, 15u);
}

TEST(PaperScheduler, EqualShareSplitsTheDeficitEvenly) {
  std::mt19937 rng(4);
  const TilePlan plan = synthetic_plan(8, 5.0, 3000.0, rng);
  auto s = make_scheduler(SchedulePolicy::Equal, plan);
  const auto first = s->next(0);
  s->completed(*first, first->estimate + 0.7);
  EXPECT_NEAR(s->next(1)->compensation, -0.7 / 7, 1e-12);
}

// Theorem 1: |Pi| <= |Delta T_n| + |Delta T_{n-1}| / 2 + (1.088 + ln|ln n|) |Lambda|, once the part of Pi
// the plan itself leaves (its estimates not adding up to T0) is set aside; in fact Pi is then exactly
// Delta T_n: every other deviation is compensated in full by later tiles.
TEST(PaperScheduler, Theorem1HoldsOnGeneratedBandwidthSequences) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> noise(0.0, 0.35);
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 16 + std::size_t(trial % 240);
    const double beta0 = 2000 + 40 * (trial % 50), T0 = 5 + trial % 20;
    const TilePlan plan = synthetic_plan(n, T0, beta0, rng);
    // A link whose rate changes every 0.2 s around a mean off beta0 by up to +-30%.
    const double mean = beta0 * (0.7 + 0.6 * double(trial % 11) / 10);
    std::vector<double> rates;
    for (int k = 0; k < 4000; ++k) rates.push_back(mean * noise(rng));
    struct Link {
      std::vector<double> r;
      double end(double t, double bytes) const {
        auto segment = static_cast<std::size_t>(std::floor(t / 0.2));
        while (true) {
          const double until = double(segment + 1) * 0.2, rate = r[segment % r.size()];
          const double can = std::max(0.0, until - t) * rate;
          if (can >= bytes) return t + bytes / rate;
          bytes -= can;
          t = until;
          ++segment;  // by index, so rounding can never stall the walk
        }
      }
    } link{rates};
    auto s = make_scheduler(SchedulePolicy::Paper, plan);
    double t = 0, planned = 0;
    std::vector<double> delta;
    bool first = true;
    while (auto r = s->next(t)) {
      // What the plan itself budgets for this slot (est_1 for the first, est_g for the rest).
      planned += first ? r->estimate : r->estimate - r->compensation;
      first = false;
      const double act = link.end(t, double(r->bytes)) - t;
      delta.push_back(r->estimate - act);
      t += act;
      s->completed(*r, act);
    }
    ASSERT_EQ(delta.size(), n);
    const double Pi = planned - t;  // surplus against the plan's own total
    const double Lambda = std::accumulate(delta.begin(), delta.end() - 1, 0.0) / double(n - 1);
    const double bound = std::fabs(delta[n - 1]) + std::fabs(delta[n - 2]) / 2 + (1.088 + std::log(std::fabs(std::log(double(n))))) * std::fabs(Lambda);
    ASSERT_LE(std::fabs(Pi), bound + 1e-9) << "trial " << trial;
    ASSERT_NEAR(Pi, delta[n - 1], 1e-9) << "trial " << trial;
  }
}

TEST(DeadlineScheduler, NeverOverrunsAndUsesTheTime) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const TilePlan plan = synthetic_plan(64, 8, 5000 + 100 * trial, rng);
    // The real link is 0.3x to 3x the estimate, constant.
    const BandwidthTrace link = BandwidthTrace::constant(plan.beta0 * (0.3 + 0.027 * trial));
    const double latency = 0.01;  // per request
    const TransferOutcome o = simulate_transfer(plan, SchedulePolicy::Deadline, link, 0, latency);
    ASSERT_LE(o.finish, plan.T0 + 1e-9) << "trial " << trial;
    // Finishing early is only allowed when not even the smallest missing piece (a dropped tile at its
    // lowest quality, or a step up for a delivered one) could have crossed the link in the time left,
    // its request's latency and the policy's reserve included.
    std::vector<int> final_q(plan.items.size(), -1);
    for (const TileEvent& e : o.events)
      if (!e.cancelled) final_q[e.tile] = e.quality;
    double smallest = 1e300;
    for (std::size_t i = 0; i < plan.items.size(); ++i) {
      const TileItem& it = plan.items[i];
      for (std::size_t q = it.low; q <= it.high; ++q)
        if (it.qualities[q] > final_q[i]) {
          smallest = std::min(smallest, double(it.sizes[q]));
          break;
        }
    }
    const double could_fit = (plan.T0 * (1 - kDeadlineReserve) - o.finish - latency) * link.rate_at(0);
    EXPECT_TRUE(o.unused < 0.02 || could_fit < smallest * 1.05) << "trial " << trial << ": finished " << 100 * o.unused << "% early with room to improve";
  }
}

TEST(StaticScheduler, SendsEveryTileAtItsDefaultQuality) {
  std::mt19937 rng(5);
  const TilePlan plan = synthetic_plan(10, 4, 1000, rng);
  const TransferOutcome o = simulate_transfer(plan, SchedulePolicy::Static, BandwidthTrace::constant(1000), 0, 0);
  EXPECT_EQ(o.delivered, 10u);
  for (const TileEvent& e : o.events) EXPECT_EQ(e.quality, 70);
  EXPECT_NEAR(o.finish, double(plan.defaultBytes) / 1000, 1e-9);
}

}  // namespace
// Retries add transmission slots beyond the tile count; the compensation must go on spreading over the
// tiles still to come (it once indexed past its slots: a std::length_error after the 249th slot).
TEST(PaperScheduler, FailuresAddSlotsWithoutRunningOutOfThem) {
  std::mt19937 rng(11);
  const TilePlan plan = synthetic_plan(12, 6.0, 2000.0, rng);
  for (SchedulePolicy policy : {SchedulePolicy::Paper, SchedulePolicy::Smoothed, SchedulePolicy::Equal}) {
    auto s = make_scheduler(policy, plan);
    std::size_t delivered = 0, requests = 0;
    double t = 0;
    while (auto r = s->next(t)) {
      ASSERT_LT(++requests, 200u);
      ASSERT_TRUE(std::isfinite(r->estimate));
      const double took = double(r->bytes) / 2000.0;
      t += took;
      if (requests % 2 == 1) {
        s->failed(*r, took / 2);  // every tile's first attempt fails
      } else {
        s->completed(*r, took);
        ++delivered;
      }
    }
    EXPECT_EQ(delivered + s->dropped().size(), plan.items.size()) << policy_name(policy);
    EXPECT_GT(requests, plan.items.size() + 6) << policy_name(policy);
  }
}

}  // namespace texmesh
