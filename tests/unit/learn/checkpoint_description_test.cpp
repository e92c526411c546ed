// Self-describing checkpoints: the description round-trips, the learner's bytes follow it
// untouched, checkpoints without one still load, and a damaged one is a clear error.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "pursuit/core/errors.hpp"

#include "pursuit/learn/checkpoint_codec.hpp"
#include "pursuit/learn/checkpoint_description.hpp"

namespace pursuit::learn {
namespace {

CheckpointDescription Example() {
  CheckpointDescription d;
  d.algorithm = "wfnn";
  d.experiment = "head-swing-wfnn";
  d.experiment_yaml = "name: head-swing-wfnn\nscenarios:\n  head/swing: {action_delay_steps: 1}\n";
  d.trained_scenario = "head/swing";
  d.observation_size = 5;
  d.action_low = {-2.0};
  d.action_high = {2.0};
  return d;
}

TEST(CheckpointDescription, RoundTripsAndLeavesTheLearnerBytesUntouched) {
  const std::string learner("pursuit-wfnn\0\x01\x02 binary", 22);
  const std::string bytes = DescribeCheckpoint(Example(), learner);
  const DescribedCheckpoint split = SplitCheckpoint(bytes);
  ASSERT_TRUE(split.description.has_value());
  EXPECT_EQ(split.description->algorithm, "wfnn");
  EXPECT_EQ(split.description->experiment_yaml, Example().experiment_yaml);
  EXPECT_EQ(split.description->trained_scenario, "head/swing");
  EXPECT_EQ(split.description->observation_size, 5);
  EXPECT_EQ(split.description->action_high, std::vector<double>{2.0});
  EXPECT_EQ(std::string(split.learner_bytes), learner);
  // Described again, the same bytes: a restore can check itself byte for byte.
  EXPECT_EQ(DescribeCheckpoint(*split.description, std::string(split.learner_bytes)), bytes);
}

TEST(CheckpointDescription, ACheckpointWithoutOneIsTheLearnersBytesAlone) {
  const DescribedCheckpoint split = SplitCheckpoint("PURSPPO old checkpoint");
  EXPECT_FALSE(split.description.has_value());
  EXPECT_EQ(split.learner_bytes, "PURSPPO old checkpoint");
}

TEST(CheckpointDescription, ADamagedDescriptionIsRefused) {
  const std::string bytes = DescribeCheckpoint(Example(), "learner");
  EXPECT_THROW(SplitCheckpoint(bytes.substr(0, 40)), CheckpointFormatError);  // cut short
  std::string bad_json = bytes;
  bad_json[bytes.find('{')] = '[';
  EXPECT_THROW(SplitCheckpoint(bad_json), CheckpointFormatError);
  EXPECT_THROW(SplitCheckpoint("pursuit-checkpoint 1\nten\n{}"), CheckpointFormatError);
  EXPECT_THROW(SplitCheckpoint("pursuit-checkpoint 1\n"), CheckpointFormatError);
}

TEST(CheckpointDescription, IsReadFromAFileWithoutItsLearnerBytes) {
  const std::string dir = ::testing::TempDir();
  const std::string described = dir + "/pursuit-described.ckpt";
  std::ofstream(described, std::ios::binary)
      << DescribeCheckpoint(Example(), std::string(1U << 20U, 'x'));
  const auto d = ReadCheckpointDescription(described);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->experiment_yaml, Example().experiment_yaml);
  const std::string bare = dir + "/pursuit-bare.ckpt";
  std::ofstream(bare, std::ios::binary) << "pursuit-wfnn learner bytes";
  EXPECT_FALSE(ReadCheckpointDescription(bare).has_value());
  const std::string cut = dir + "/pursuit-cut.ckpt";
  std::ofstream(cut, std::ios::binary) << DescribeCheckpoint(Example(), "").substr(0, 40);
  EXPECT_THROW(ReadCheckpointDescription(cut), core::UsageError);
  EXPECT_THROW(ReadCheckpointDescription(dir + "/pursuit-missing.ckpt"), core::UsageError);
}

}  // namespace
}  // namespace pursuit::learn
