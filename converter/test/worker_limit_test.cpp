// The ladder's workers beside the level chain: never more at once than allowed, more as soon as the
// limit rises, the chain's own urgent turns first and decimation's spare ones last; a waiter can give up.
#include "worker_limit.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <utility>
#include <vector>

namespace texmesh {
namespace {

TEST(WorkerLimit, NeverLetsMoreWorkersInThanAllowed) {
  WorkerLimit limit(2);
  std::atomic<int> inside{0}, most{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < 6; ++w)
    workers.emplace_back([&] {
      for (int i = 0; i < 200; ++i) {
        const WorkerTurn turn(&limit);
        const int now = ++inside;
        for (int seen = most.load(); now > seen && !most.compare_exchange_weak(seen, now);) {
        }
        std::this_thread::yield();
        --inside;
      }
    });
  for (std::thread& t : workers) t.join();
  EXPECT_EQ(most.load(), 2);
}

TEST(WorkerLimit, ASecondWorkerGetsInAsSoonAsTheLimitRises) {
  WorkerLimit limit(1);
  const WorkerTurn first(&limit);  // this thread holds the only turn for the whole test
  std::atomic<bool> second_in{false};
  std::thread second([&] {
    const WorkerTurn turn(&limit);
    second_in = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(second_in) << "one turn, held: the second worker waits";
  limit.set(2);
  second.join();  // would hang if raising the limit did not wake it
  EXPECT_TRUE(second_in);
}

// Two workers wait for the one turn, held meanwhile, the first asking before the second; where each went
// in the order they were let in (0 first).
std::pair<int, int> let_in_after(Turn first, Turn second) {
  WorkerLimit limit(1);
  std::atomic<int> order{0}, first_at{-1}, second_at{-1};
  std::thread a, b;
  {
    const WorkerTurn held(&limit);
    a = std::thread([&] {
      const WorkerTurn turn(&limit, first);
      first_at = order++;
    });
    while (!limit.waiting(first)) std::this_thread::yield();
    b = std::thread([&] {
      const WorkerTurn turn(&limit, second);
      second_at = order++;
    });
    while (!limit.waiting(second)) std::this_thread::yield();
    EXPECT_EQ(order.load(), 0) << "one turn, held: both wait";
  }
  a.join();
  b.join();
  return {first_at.load(), second_at.load()};
}

TEST(WorkerLimit, AnUrgentTurnGoesBeforeOrdinaryOnesWaiting) {
  // Without the rule, who goes first is a race the ordinary worker, which asked first, wins about half
  // the time: 20 rounds.
  for (int round = 0; round < 20; ++round) {
    const auto [ordinary_at, urgent_at] = let_in_after(Turn::Ordinary, Turn::Urgent);
    ASSERT_EQ(urgent_at, 0) << "round " << round << ": the urgent turn was asked for while the turn was held, so it goes first";
    EXPECT_EQ(ordinary_at, 1);
  }
}

TEST(WorkerLimit, ASpareTurnGoesOnlyWhenNoOrdinaryOneWaits) {
  // Decimation's second worker must not take the core from the ladder: the spare worker asks first and
  // still goes last, in every round.
  for (int round = 0; round < 20; ++round) {
    const auto [spare_at, ordinary_at] = let_in_after(Turn::Spare, Turn::Ordinary);
    ASSERT_EQ(ordinary_at, 0) << "round " << round << ": an ordinary turn waited, so the spare one comes after it";
    EXPECT_EQ(spare_at, 1);
  }
}

// A worker that no longer needs its turn (decimation ended) stops waiting when told to look again, takes
// no turn, and holds nothing back: the next worker gets in once the held turn is left.
TEST(WorkerLimit, AWaiterThatGivesUpLeavesWithoutATurn) {
  WorkerLimit limit(1);
  std::atomic<bool> done{false};
  std::atomic<int> got{-1};
  {
    const WorkerTurn held(&limit, Turn::Urgent);
    std::thread spare([&] {
      const WorkerTurn turn(&limit, Turn::Spare, [&] { return done.load(); });
      got = turn.held() ? 1 : 0;
    });
    while (!limit.waiting(Turn::Spare)) std::this_thread::yield();
    done = true;
    limit.wake();
    spare.join();  // would hang if the waiter did not look at give_up again
    EXPECT_EQ(got.load(), 0) << "gave up: no turn";
    EXPECT_FALSE(limit.waiting(Turn::Spare));
  }
  std::thread next([&] { const WorkerTurn turn(&limit); });
  next.join();  // would hang had the waiter that gave up kept a turn
}

}  // namespace
}  // namespace texmesh
