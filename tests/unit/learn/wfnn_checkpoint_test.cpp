#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "pursuit/learn/checkpoint_codec.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {
namespace {

Eigen::VectorXd RandomVec(int n, std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

// A learner with some history: a wrapped replay buffer, training, a pending (unpublished) part.
std::unique_ptr<WfnnLearner> TrainedLearner(WfnnConfig config = {}) {
  config.replay_capacity = 300;
  config.publish_every = 40;
  config.seed = 99;
  auto learner = std::make_unique<WfnnLearner>(config);
  std::mt19937_64 rng(8);
  for (int i = 0; i < 450; ++i) {
    learner->Add(RandomVec(5, rng), RandomVec(1, rng, 2.0), -std::abs(RandomVec(1, rng)[0]),
                 RandomVec(5, rng), i % 37 == 0);
  }
  learner->TrainSteps(1010);
  learner->Act(Matrix::Zero(3, 5));  // advances the exploration RNG
  return learner;
}

void ExpectSameState(const WfnnLearner& a, const WfnnLearner& b) {
  EXPECT_EQ(a.LearnerNetwork().Parameters(), b.LearnerNetwork().Parameters());
  EXPECT_EQ(a.ActingNetwork().Parameters(), b.ActingNetwork().Parameters());
  EXPECT_EQ(a.Version(), b.Version());
  EXPECT_EQ(a.UpdateCount(), b.UpdateCount());
  const ReplayBuffer ra = a.ReplayContents();
  const ReplayBuffer rb = b.ReplayContents();
  ASSERT_EQ(ra.Size(), rb.Size());
  EXPECT_EQ(ra.NextSlot(), rb.NextSlot());
  for (std::size_t i = 0; i < ra.Size(); ++i) {
    EXPECT_EQ(ra.Slot(i).observation, rb.Slot(i).observation);
    EXPECT_EQ(ra.Slot(i).action, rb.Slot(i).action);
    EXPECT_EQ(ra.Slot(i).reward, rb.Slot(i).reward);
    EXPECT_EQ(ra.Slot(i).next_observation, rb.Slot(i).next_observation);
    EXPECT_EQ(ra.Slot(i).terminated, rb.Slot(i).terminated);
  }
}

std::string ErrorOf(const std::string& bytes) {
  try {
    WfnnLearner::Deserialize(bytes);
  } catch (const CheckpointFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(WfnnCheckpoint, RoundTripIsBitForBitAndContinuesIdentically) {
  WfnnConfig config;
  config.update = WfnnUpdate::kAdvantage;
  config.target_sync_every = 100;
  const auto original = TrainedLearner(config);
  const std::string bytes = original->Serialize();
  EXPECT_EQ(bytes.compare(0, 12, "pursuit-wfnn"), 0);
  const auto restored = WfnnLearner::Deserialize(bytes);
  EXPECT_EQ(restored->Serialize(), bytes);
  ExpectSameState(*original, *restored);
  EXPECT_EQ(restored->Config().update, WfnnUpdate::kAdvantage);
  EXPECT_EQ(restored->Config().replay_capacity, 300);
  EXPECT_EQ(restored->Config().state_scale, config.state_scale);
  EXPECT_EQ(original->ReplaySize(), 300u);

  // Subsequent exploring actions and training are identical.
  std::mt19937_64 rng(3);
  Matrix obs(6, 5);
  for (int r = 0; r < 6; ++r) obs.row(r) = RandomVec(5, rng, 1.0).transpose();
  EXPECT_EQ(original->Act(obs), restored->Act(obs));
  const WfnnTrainStats sa = original->TrainSteps(333);
  const WfnnTrainStats sb = restored->TrainSteps(333);
  EXPECT_EQ(sa.mean_loss, sb.mean_loss);
  ExpectSameState(*original, *restored);
  EXPECT_EQ(original->Act(obs), restored->Act(obs));
  EXPECT_EQ(original->Serialize(), restored->Serialize());
}

TEST(WfnnCheckpoint, AdamStateAndTheClipRoundTripAndTrainingContinuesIdentically) {
  WfnnConfig config;
  config.optimizer = WfnnOptimizer::kAdam;
  config.learning_rate = 0.001;
  config.td_error_clip = 2.0;
  const auto original = TrainedLearner(config);
  const std::string bytes = original->Serialize();
  const auto restored = WfnnLearner::Deserialize(bytes);
  EXPECT_EQ(restored->Serialize(), bytes);
  EXPECT_EQ(restored->Config().optimizer, WfnnOptimizer::kAdam);
  EXPECT_EQ(restored->Config().td_error_clip, 2.0);
  original->TrainSteps(200);
  restored->TrainSteps(200);
  ExpectSameState(*original, *restored);  // only if Adam's moments and step count came back
}

// `current` (this build's format) as an older format would have written it: the config's last
// `dropped` bytes, from `at` on, taken out, and the header's version, size and hash mended.
std::string AsOlderFormat(const std::string& current, std::size_t at, std::size_t dropped,
                          uint32_t version) {
  std::string older = current;
  older.erase(at, dropped);
  std::memcpy(older.data() + 12, &version, sizeof(version));
  const uint64_t total = older.size();
  std::memcpy(older.data() + 16, &total, sizeof(total));
  const uint64_t hash = codec::Fnv1a64(std::string_view(older.data(), older.size() - 8));
  std::memcpy(older.data() + older.size() - 8, &hash, sizeof(hash));
  return older;
}

// Where the config's optimizer name starts ("sgd"; the config's fields after it: the clip
// (f64) and double_q (u8)).
std::size_t OptimizerField(const std::string& bytes) {
  return bytes.find(std::string("\x03\0\0\0sgd", 7));
}
constexpr std::size_t kOptimizerFieldSize = 7;

// Checkpoints written before the optimizer and clip keys (format 1) still load, as plain SGD
// without clipping or double Q-learning. Format 1 is format 3 without the config's last three
// fields.
TEST(WfnnCheckpoint, AFormatOneCheckpointLoadsAsPlainSgd) {
  const auto original = TrainedLearner();
  const std::string v3 = original->Serialize();
  const std::size_t at = OptimizerField(v3);
  ASSERT_NE(at, std::string::npos);
  const std::string v1 = AsOlderFormat(v3, at, kOptimizerFieldSize + sizeof(double) + 1, 1);
  const auto restored = WfnnLearner::Deserialize(v1);
  EXPECT_EQ(restored->Config().optimizer, WfnnOptimizer::kSgd);
  EXPECT_EQ(restored->Config().td_error_clip, 0.0);
  EXPECT_FALSE(restored->Config().double_q);
  ExpectSameState(*original, *restored);
  EXPECT_EQ(restored->Serialize(), v3);
}

// Format 2 (before double_q) loads without double Q-learning and keeps its optimizer and clip.
TEST(WfnnCheckpoint, AFormatTwoCheckpointLoadsWithoutDoubleQ) {
  WfnnConfig config;
  config.td_error_clip = 2.0;
  const auto original = TrainedLearner(config);
  const std::string v3 = original->Serialize();
  const std::size_t at = OptimizerField(v3);
  ASSERT_NE(at, std::string::npos);
  const std::string v2 = AsOlderFormat(v3, at + kOptimizerFieldSize + sizeof(double), 1, 2);
  const auto restored = WfnnLearner::Deserialize(v2);
  EXPECT_EQ(restored->Config().td_error_clip, 2.0);
  EXPECT_FALSE(restored->Config().double_q);
  ExpectSameState(*original, *restored);
  EXPECT_EQ(restored->Serialize(), v3);
}

TEST(WfnnCheckpoint, DoubleQRoundTripsAndTrainingContinuesIdentically) {
  WfnnConfig config;
  config.target_sync_every = 40;
  config.double_q = true;
  const auto original = TrainedLearner(config);
  const std::string bytes = original->Serialize();
  const auto restored = WfnnLearner::Deserialize(bytes);
  EXPECT_TRUE(restored->Config().double_q);
  EXPECT_EQ(restored->Serialize(), bytes);
  original->TrainSteps(200);
  restored->TrainSteps(200);
  ExpectSameState(*original, *restored);
}

TEST(WfnnCheckpoint, KeepsTheExplorationSwitch) {
  WfnnLearner learner;
  learner.SetExploration(false);
  EXPECT_FALSE(WfnnLearner::Deserialize(learner.Serialize())->Exploration());
}

TEST(WfnnCheckpoint, CorruptDataGivesClearErrors) {
  const std::string good = TrainedLearner()->Serialize();
  ASSERT_EQ(ErrorOf(good), "");

  std::string magic = good;
  magic[0] = 'X';
  EXPECT_NE(ErrorOf(magic).find("magic 'pursuit-wfnn'"), std::string::npos) << ErrorOf(magic);
  EXPECT_NE(ErrorOf("").find("magic"), std::string::npos);
  EXPECT_NE(ErrorOf("{\"weights\": []}").find("not a WFNN checkpoint"), std::string::npos);

  std::string version = good;
  const uint32_t v99 = 99;
  std::memcpy(version.data() + 12, &v99, sizeof(v99));
  EXPECT_NE(ErrorOf(version).find("format version 99 is not supported"), std::string::npos)
      << ErrorOf(version);

  const std::string truncated = good.substr(0, good.size() - 100);
  EXPECT_NE(ErrorOf(truncated).find("truncated"), std::string::npos) << ErrorOf(truncated);
  EXPECT_NE(ErrorOf(good.substr(0, 14)).find("truncated"), std::string::npos)
      << ErrorOf(good.substr(0, 14));

  // The algorithm name follows magic (12), version (4), size (8) and its length (4).
  std::string algorithm = good;
  algorithm.replace(28, 4, "ppo_");
  EXPECT_NE(ErrorOf(algorithm).find("algorithm is 'ppo_', expected 'wfnn'"), std::string::npos)
      << ErrorOf(algorithm);

  // A choice stored by name that this build does not know (the checksum made to match).
  std::string optimizer = good;
  const std::size_t at = optimizer.find(std::string("\x03\0\0\0sgd", 7));
  ASSERT_NE(at, std::string::npos);
  optimizer[at + 6] = 'x';
  const uint64_t hash = codec::Fnv1a64(std::string_view(optimizer.data(), optimizer.size() - 8));
  std::memcpy(optimizer.data() + optimizer.size() - 8, &hash, sizeof(hash));
  EXPECT_NE(ErrorOf(optimizer).find("config.optimizer: unknown wfnn optimizer 'sgx'; accepted "
                                    "values are: sgd, adam"),
            std::string::npos)
      << ErrorOf(optimizer);

  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
  EXPECT_NE(ErrorOf(flipped).find("checksum"), std::string::npos) << ErrorOf(flipped);
}

TEST(WfnnCheckpoint, CheckCompatibleNamesExpectedAndFoundSizes) {
  WfnnLearner learner;
  EXPECT_NO_THROW(learner.CheckCompatible(5, 1));
  try {
    learner.CheckCompatible(4, 2);
    FAIL();
  } catch (const CheckpointFormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("expects observation size 5 and action size 1"), std::string::npos) << what;
    EXPECT_NE(what.find("found observation size 4 and action size 2"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace pursuit::learn
