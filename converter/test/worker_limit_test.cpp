// The ladder's workers beside the level chain: never more at once than allowed, and more as soon as the
// limit rises.
#include "worker_limit.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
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

}  // namespace
}  // namespace texmesh
