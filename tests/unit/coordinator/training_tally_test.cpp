// The coordinator's tally of a training run: episodes counted as the coordinator's loop counts
// them, and a resume's tally read back from the ledger of a checkpoint written mid-run is the
// tally that wrote it (plus the sessions before it), which is what makes a resumed run's
// report.json and metrics.csv continue the interrupted one's.
#include "pursuit/services/training_tally.hpp"

#include <gtest/gtest.h>

#include "pursuit/services/experiment.hpp"

namespace pursuit::services {
namespace {

// Four episodes of an episode run with batches of 3: ids 0, 2, 3 committed, 1 failed.
TrainingTally Counted() {
  TrainingTally t;
  const auto add = [&](uint64_t id, bool failed, double r, uint64_t steps) {
    t.CountEpisode(id, failed, r, steps);
    t.CountInBatch(id, failed, steps);
    if (t.BatchDone(3, 10)) t.EndBatch();
  };
  add(0, false, -2.0, 90);
  add(2, false, -1.0, 80);
  add(1, true, 0.0, 5);
  add(3, false, 4.0, 70);
  return t;
}

TEST(TrainingTally, CountsCommittedAndFailedEpisodesAndBatches) {
  const TrainingTally t = Counted();
  EXPECT_EQ(t.episodes_done, 4u);
  EXPECT_EQ(t.env_steps, 240u);  // the failed episode's steps are not counted
  EXPECT_EQ(t.returns.size(), 3u);
  EXPECT_EQ(t.failed_ids, std::vector<uint64_t>{1});
  EXPECT_EQ(t.lengths.at(2), 80u);
  EXPECT_EQ(t.metrics_rows, 1);     // one batch of 3 done
  EXPECT_EQ(t.batch_episodes, 1);   // the fourth episode is in the next
  EXPECT_DOUBLE_EQ(t.batch_reward, 4.0);
  EXPECT_DOUBLE_EQ(t.reward_sum, 1.0);
  EXPECT_EQ(t.DoneIds(), (std::set<uint64_t>{0, 1, 2, 3}));
  EXPECT_DOUBLE_EQ(t.Last100().reward, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(t.Last100().length, 80.0);
}

TEST(TrainingTally, TheLastRunEpisodeEndsABatch) {
  TrainingTally t;
  t.CountEpisode(0, false, 1.0, 10);
  t.CountInBatch(0, false, 10);
  EXPECT_FALSE(t.BatchDone(4, 2));
  t.CountEpisode(1, false, 1.0, 10);
  t.CountInBatch(1, false, 10);
  EXPECT_TRUE(t.BatchDone(4, 2));
}

TEST(TrainingTally, KeepsTheNewest100Episodes) {
  TrainingTally t;
  for (uint64_t i = 0; i < 150; ++i) t.CountEpisode(i, false, static_cast<double>(i), 1);
  EXPECT_EQ(t.last_100.size(), 100u);
  EXPECT_DOUBLE_EQ(t.Last100().reward, (50.0 + 149.0) / 2.0);
}

TEST(TrainingTally, AResumeReadsBackTheTallyItsLedgerSaved) {
  Experiment experiment;
  experiment.name = "head-swing-wfnn";
  experiment.seed = 7;
  experiment.train.behaviour = "wfnn";
  TrainingTally before = Counted();
  before.published_before = 100;  // this session itself continued a run
  before.train_s_before = 2.0;
  before.resumes = nlohmann::json::array({{{"from_checkpoint_seq", 1}}});
  const coord::RunLedger written = before.ToLedger(experiment, 10, 240, 3.5);
  EXPECT_EQ(written.experiment, "head-swing-wfnn");
  EXPECT_EQ(written.seed, 7u);
  EXPECT_EQ(written.episodes_planned, 10);
  EXPECT_EQ(written.transitions_published, 340u);
  EXPECT_DOUBLE_EQ(written.train_s, 5.5);

  const nlohmann::json resumed = {{"from_checkpoint_seq", 2}};
  const TrainingTally after = TrainingTally::FromLedger(
      coord::RunLedger::FromJson(written.ToJson(0.0)), resumed);
  EXPECT_EQ(after.episodes_done, before.episodes_done);
  EXPECT_EQ(after.env_steps, before.env_steps);
  EXPECT_EQ(after.env_steps_before, before.env_steps);
  EXPECT_EQ(after.returns, before.returns);
  EXPECT_EQ(after.lengths, before.lengths);
  EXPECT_EQ(after.failed_ids, before.failed_ids);
  EXPECT_EQ(after.metrics_rows, before.metrics_rows);
  EXPECT_DOUBLE_EQ(after.batch_reward, before.batch_reward);
  EXPECT_EQ(after.batch_episodes, before.batch_episodes);
  EXPECT_DOUBLE_EQ(after.reward_sum, before.reward_sum);
  EXPECT_EQ(after.last_100.size(), 3u);  // the committed ones, in episode-id order
  EXPECT_DOUBLE_EQ(after.last_100.back().first, 4.0);
  EXPECT_EQ(after.published_before, 340u);
  EXPECT_EQ(after.committed_before, 3u);
  EXPECT_DOUBLE_EQ(after.train_s_before, 5.5);
  ASSERT_EQ(after.resumes.size(), 2u);  // the earlier resume, then this one
  EXPECT_EQ(after.resumes[1], resumed);
  EXPECT_EQ(after.DoneIds(), before.DoneIds());
}

}  // namespace
}  // namespace pursuit::services
