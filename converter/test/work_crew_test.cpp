// The crew the level errors share their last measurements through: every chunk of every loop runs
// exactly once whoever joins and whenever, helpers take a share of a loop under way, and closing lets
// every helper go.
#include "work_crew.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace texmesh {
namespace {

using namespace std::chrono_literals;

TEST(WorkCrew, EveryIndexRunsOnceWhoeverJoinsAndWhenever) {
  WorkCrew crew;
  std::atomic<int> helped_chunks{0};
  auto helper = [&] {
    while (crew.help(10ms)) {
    }
  };
  std::vector<std::thread> helpers;
  helpers.emplace_back(helper);  // waiting before the first loop
  const std::vector<std::pair<std::size_t, std::size_t>> loops = {{0, 8}, {1, 8}, {1000, 1}, {1000, 7}, {4097, 512}, {300, 1000}, {5000, 64}};
  const std::thread::id owner = std::this_thread::get_id();
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (l == 3) helpers.emplace_back(helper);  // joining between loops
    const std::size_t n = loops[l].first, chunk = loops[l].second;
    std::vector<std::atomic<int>> runs(n);
    crew.run(n, chunk, [&](std::size_t b, std::size_t e) {
      ASSERT_LT(b, e);
      ASSERT_LE(e, n);
      ASSERT_LE(e - b, chunk);
      for (std::size_t i = b; i < e; ++i) runs[i].fetch_add(1);
      if (std::this_thread::get_id() != owner) helped_chunks.fetch_add(1);
      if (n == 1000 && chunk == 1) std::this_thread::sleep_for(200us);  // slow chunks: the helpers surely get some
    });
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "loop " << l << ", index " << i;
  }
  crew.close();
  for (auto& h : helpers) h.join();
  EXPECT_GT(helped_chunks.load(), 0) << "no helper ever took a chunk";
}

TEST(WorkCrew, ClosingLetsWaitingHelpersGo) {
  WorkCrew crew;
  std::thread waiting([&] {
    while (crew.help(std::chrono::hours(1))) {
    }
  });
  std::this_thread::sleep_for(5ms);
  crew.close();  // the helper would wait an hour for work that never comes
  waiting.join();
  EXPECT_FALSE(crew.help(std::chrono::hours(1)));
}

TEST(WorkCrew, ALoopWithoutHelpersRunsOnItsOwner) {
  WorkCrew crew;
  std::size_t sum = 0;  // not atomic: only the owner runs
  crew.run(100, 9, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) sum += i;
  });
  EXPECT_EQ(sum, 4950u);
}

}  // namespace
}  // namespace texmesh
