#include "pursuit/core/work_sharing.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>
#include <vector>

namespace pursuit::core {
namespace {

TEST(WorkSharing, EveryItemOfEveryBatchRunsExactlyOnce) {
  WorkSharing pool(3);
  ASSERT_EQ(pool.Threads(), 3);
  for (size_t batch = 0; batch < 5000; ++batch) {
    const size_t items = 1 + batch % 6;
    std::vector<std::atomic<int>> runs(items);
    pool.Run(items, [&](size_t i) { runs[i].fetch_add(1); });
    for (size_t i = 0; i < items; ++i) ASSERT_EQ(runs[i].load(), 1) << "batch " << batch;
  }
}

TEST(WorkSharing, AHelperTakesAnItemWhileTheCallerIsBusy) {
  WorkSharing pool(2);
  std::atomic<int> started{0};
  std::vector<std::thread::id> ran_on(2);
  std::vector<char> saw_both(2, 0);  // not vector<bool>: its elements share bytes
  pool.Run(2, [&](size_t i) {
    ran_on[i] = std::this_thread::get_id();
    // Each item holds its thread until the other item has started: on one thread alone this
    // would wait out the 5 s. Either thread may take either item (a helper already awake can
    // claim the first).
    started.fetch_add(1);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (started.load() < 2 && std::chrono::steady_clock::now() < until) {
      std::this_thread::yield();
    }
    saw_both[i] = started.load() == 2 ? 1 : 0;
  });
  EXPECT_TRUE(saw_both[0] == 1 && saw_both[1] == 1);
  EXPECT_NE(ran_on[0], ran_on[1]);
  const auto caller = std::this_thread::get_id();
  EXPECT_TRUE(ran_on[0] == caller || ran_on[1] == caller);
}

TEST(WorkSharing, TheCallerDoesNotWaitForAHelperThatHasNotStarted) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  // The helper is stuck in its set-up, as one that no core runs would be.
  WorkSharing pool(2, [released] { released.wait(); });
  std::vector<std::thread::id> ran_on(4);
  pool.Run(4, [&](size_t i) { ran_on[i] = std::this_thread::get_id(); });
  for (const auto& id : ran_on) EXPECT_EQ(id, std::this_thread::get_id());
  release.set_value();
  // Once it runs, it wakes for a batch long over and claims nothing of the next one twice.
  std::vector<std::atomic<int>> runs(3);
  pool.Run(3, [&](size_t i) { runs[i].fetch_add(1); });
  for (auto& r : runs) EXPECT_EQ(r.load(), 1);
}

TEST(WorkSharing, OneThreadRunsEverythingOnTheCaller) {
  WorkSharing pool(1);
  EXPECT_EQ(pool.Threads(), 1);
  std::vector<std::thread::id> ran_on(3);
  pool.Run(3, [&](size_t i) { ran_on[i] = std::this_thread::get_id(); });
  for (const auto& id : ran_on) EXPECT_EQ(id, std::this_thread::get_id());
}

}  // namespace
}  // namespace pursuit::core
