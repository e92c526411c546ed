// The coordinator's copy of the learner's rows goes in batches gathered over a few milliseconds
// (watch_batches.hpp): at once for a row that ends its attempt, once the oldest row is due,
// before a batch outgrows its cap, and always in the order the rows came.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "pursuit/services/watch_batches.hpp"

namespace pursuit::services {
namespace {

constexpr double kPeriodS = 0.004;

msg::ObservationBatch Answer(uint32_t env, uint32_t first_step, int rows, bool last_terminal) {
  msg::ObservationBatch b;
  b.simulator_id("simulator-a");
  b.actor("learner");
  for (int i = 0; i < rows; ++i) {
    msg::ObservationRow r;
    r.env_id(env);
    r.step(first_step + static_cast<uint32_t>(i));
    r.terminal(last_terminal && i == rows - 1);
    b.rows().push_back(r);
  }
  return b;
}

struct Sent {
  std::vector<msg::ObservationBatch> batches;
  WatchBatches::Send Sink() {
    return [this](const msg::ObservationBatch& b) { batches.push_back(b); };
  }
  // (env, step) of every row sent, in order.
  std::vector<std::pair<uint32_t, uint32_t>> Rows() const {
    std::vector<std::pair<uint32_t, uint32_t>> rows;
    for (const auto& b : batches) {
      for (const auto& r : b.rows()) rows.emplace_back(r.env_id(), r.step());
    }
    return rows;
  }
};

TEST(WatchBatches, RowsOfSeveralAnswersGoTogetherOnceTheOldestIsDue) {
  Sent sent;
  WatchBatches watch("learner", kPeriodS, 1024, sent.Sink());
  watch.Add(Answer(0, 0, 2, false), 10.000);
  watch.Add(Answer(1, 0, 2, false), 10.001);
  watch.Add(Answer(0, 2, 2, false), 10.003);
  EXPECT_TRUE(sent.batches.empty());
  watch.Add(Answer(1, 2, 2, false), 10.0041);
  ASSERT_EQ(sent.batches.size(), 1U);
  EXPECT_EQ(sent.batches[0].actor(), "learner");
  EXPECT_TRUE(sent.batches[0].simulator_id().empty());  // rows of any simulator
  const std::vector<std::pair<uint32_t, uint32_t>> expected{{0, 0}, {0, 1}, {1, 0}, {1, 1},
                                                            {0, 2}, {0, 3}, {1, 2}, {1, 3}};
  EXPECT_EQ(sent.Rows(), expected);
  // The next batch's period starts at its own first row.
  watch.Add(Answer(0, 4, 1, false), 10.005);
  watch.Add(Answer(0, 5, 1, false), 10.008);
  EXPECT_EQ(sent.batches.size(), 1U);
}

TEST(WatchBatches, ARowThatEndsItsAttemptGoesAtOnceWithTheRowsBeforeIt) {
  Sent sent;
  WatchBatches watch("learner", kPeriodS, 1024, sent.Sink());
  watch.Add(Answer(0, 7, 1, false), 1.0);
  watch.Add(Answer(1, 179, 1, true), 1.0005);
  ASSERT_EQ(sent.batches.size(), 1U);
  const std::vector<std::pair<uint32_t, uint32_t>> expected{{0, 7}, {1, 179}};
  EXPECT_EQ(sent.Rows(), expected);
}

TEST(WatchBatches, TheCallersClockSendsRowsThatNoFrameFollows) {
  Sent sent;
  WatchBatches watch("learner", kPeriodS, 1024, sent.Sink());
  watch.FlushIfDue(5.0);  // nothing gathered: nothing sent
  watch.Add(Answer(0, 0, 1, false), 5.0);
  watch.FlushIfDue(5.0039);
  EXPECT_TRUE(sent.batches.empty());
  watch.FlushIfDue(5.0041);
  ASSERT_EQ(sent.batches.size(), 1U);
  watch.FlushIfDue(6.0);
  EXPECT_EQ(sent.batches.size(), 1U);
  EXPECT_DOUBLE_EQ(watch.LastAddS(), 5.0);
}

TEST(WatchBatches, ABatchNeverHoldsMoreThanItsCapAndKeepsTheOrder) {
  Sent sent;
  WatchBatches watch("learner", kPeriodS, 3, sent.Sink());
  watch.Add(Answer(2, 0, 7, false), 0.0);
  ASSERT_EQ(sent.batches.size(), 2U);
  EXPECT_EQ(sent.batches[0].rows().size(), 3U);
  EXPECT_EQ(sent.batches[1].rows().size(), 3U);
  watch.Flush();  // at a stop: the rest
  ASSERT_EQ(sent.batches.size(), 3U);
  EXPECT_EQ(sent.batches[2].rows().size(), 1U);
  std::vector<std::pair<uint32_t, uint32_t>> expected;
  for (uint32_t s = 0; s < 7; ++s) expected.emplace_back(2, s);
  EXPECT_EQ(sent.Rows(), expected);
  watch.Flush();
  EXPECT_EQ(sent.batches.size(), 3U);
}

}  // namespace
}  // namespace pursuit::services
