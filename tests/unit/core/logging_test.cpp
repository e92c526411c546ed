// core::Logger: threads asking for one new logger at once all get it (Fast DDS calls the
// discovery listener, which logs, from several receive threads).
#include "pursuit/core/logging.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

namespace pursuit::core {
namespace {

TEST(Logger, ThreadsAskingForOneNewNameAtOnceAllGetTheSameLogger) {
  for (int round = 0; round < 100; ++round) {
    const std::string name = "logging-test-" + std::to_string(round);
    std::atomic<bool> go{false};
    std::vector<std::shared_ptr<spdlog::logger>> got(8);
    std::vector<std::thread> threads;
    for (size_t t = 0; t < got.size(); ++t) {
      threads.emplace_back([&, t] {
        while (!go) std::this_thread::yield();
        got[t] = Logger(name);  // before the fix, all but one could throw spdlog_ex
      });
    }
    go = true;
    for (auto& t : threads) t.join();
    for (const auto& logger : got) EXPECT_EQ(logger, got.front());
    EXPECT_EQ(got.front()->name(), name);
  }
}

}  // namespace
}  // namespace pursuit::core
