// PpoLearner: acting contract, learning on toy continuous tasks with a fixed seed, and
// checkpoint round trips.

#include "pursuit/learn/ppo_learner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {
namespace {

PpoConfig SmallConfig(int obs, int act) {
  PpoConfig c;
  c.observation_size = obs;
  c.action_size = act;
  c.action_low.assign(static_cast<size_t>(act), -2.0);
  c.action_high.assign(static_cast<size_t>(act), 2.0);
  c.timesteps_per_batch = 256;
  c.optim_batch_size = 64;
  c.seed = 17;
  return c;
}

// Contextual bandit: observation = target in [-1, 1], reward -(a - target)^2, one-step
// episodes. The initial policy (mean ~0, std 1) earns about -1.33 per step.
double RunBanditBatch(PpoLearner& learner, std::mt19937_64& rng, uint64_t& episode) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  double total = 0.0;
  int n = 0;
  while (!learner.ReadyToUpdate()) {
    PpoStep s;
    s.episode_id = episode++;
    s.observation = Eigen::VectorXd::Constant(1, uni(rng));
    s.action.resize(1);
    double applied = 0.0;
    learner.ActSingle(s.observation.data(), s.action.data(), &applied, &s.log_prob, &s.value);
    s.reward = -std::pow(applied - s.observation[0], 2);
    s.terminal = true;
    learner.AddStep(s);
    total += s.reward;
    ++n;
  }
  return total / n;
}

TEST(PpoLearnerTest, ImprovesOnContinuousBandit) {
  PpoConfig c = SmallConfig(1, 1);
  c.optim_stepsize = 3e-3;
  c.schedule = PpoSchedule::kConstant;
  PpoLearner learner(c);
  std::mt19937_64 rng(5);
  uint64_t episode = 0;
  const double first = RunBanditBatch(learner, rng, episode);
  double last = first;
  for (int i = 0; i < 8; ++i) {
    const PpoUpdateStats stats = learner.Update();
    EXPECT_TRUE(std::isfinite(stats.policy_loss));
    EXPECT_GE(stats.kl, 0.0);
    last = RunBanditBatch(learner, rng, episode);
  }
  EXPECT_LT(first, -1.0);
  EXPECT_GT(last, first + 0.5) << "first batch " << first << ", last " << last;
  // The greedy policy tracks the target.
  learner.SetExploration(false);
  double err = 0.0;
  for (double t : {-0.8, -0.3, 0.4, 0.9}) {
    Matrix obs(1, 1);
    obs(0, 0) = t;
    err += std::abs(learner.Act(obs)(0, 0) - t);
  }
  EXPECT_LT(err / 4.0, 0.3);
}

// 1-D reach: x' = x + 0.25 clip(a, -1, 1), reward -|x'|, episodes of 16 steps ending truncated,
// 4 environments interleaved.
double RunReachBatch(PpoLearner& learner, std::mt19937_64& rng, std::vector<double>& xs,
                     std::vector<int>& steps, std::vector<uint64_t>& ids, uint64_t& next_id) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  double total = 0.0;
  int n = 0;
  while (!learner.ReadyToUpdate()) {
    for (size_t e = 0; e < xs.size() && !learner.ReadyToUpdate(); ++e) {
      PpoStep s;
      s.episode_id = ids[e];
      s.observation = Eigen::VectorXd::Constant(1, xs[e]);
      s.action.resize(1);
      double applied = 0.0;
      learner.ActSingle(s.observation.data(), s.action.data(), &applied, &s.log_prob, &s.value);
      xs[e] += 0.25 * std::clamp(applied, -1.0, 1.0);
      s.reward = -std::abs(xs[e]);
      s.next_observation = Eigen::VectorXd::Constant(1, xs[e]);
      s.truncated = ++steps[e] == 16;
      learner.AddStep(s);
      total += s.reward;
      ++n;
      if (s.truncated) {
        xs[e] = uni(rng);
        steps[e] = 0;
        ids[e] = next_id++;
      }
    }
  }
  return total / n;
}

TEST(PpoLearnerTest, ImprovesOnReachTaskWithTruncatedInterleavedEpisodes) {
  PpoConfig c = SmallConfig(1, 1);
  c.timesteps_per_batch = 512;
  c.optim_stepsize = 1e-3;
  c.schedule = PpoSchedule::kConstant;
  PpoLearner learner(c);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> xs = {uni(rng), uni(rng), uni(rng), uni(rng)};
  std::vector<int> steps(4, 0);
  std::vector<uint64_t> ids = {0, 1, 2, 3};
  uint64_t next_id = 4;
  const double first = RunReachBatch(learner, rng, xs, steps, ids, next_id);
  double last = first;
  for (int i = 0; i < 8; ++i) {
    learner.Update();
    last = RunReachBatch(learner, rng, xs, steps, ids, next_id);
  }
  EXPECT_GT(last, first + 0.1) << "first batch " << first << ", last " << last;
}

TEST(PpoLearnerTest, ActClipsSampleButLogProbIsOfRawSample) {
  PpoConfig c = SmallConfig(2, 2);
  c.action_low = {-0.01, -0.01};
  c.action_high = {0.01, 0.01};
  PpoLearner learner(c);
  Matrix obs = Matrix::Random(5, 2);
  const PpoActResult r = learner.ActDetailed(obs);
  EXPECT_LE(r.actions.maxCoeff(), 0.01);
  EXPECT_GE(r.actions.minCoeff(), -0.01);
  EXPECT_GT(r.raw_actions.cwiseAbs().maxCoeff(), 0.01);  // std 1: raw samples leave the box
  EXPECT_TRUE(learner.LogProbs(obs, r.raw_actions).isApprox(r.log_probs, 1e-5));
  EXPECT_TRUE(learner.Values(obs).isApprox(r.values, 1e-6));
  // A single row goes through the allocation-free path and agrees with LogProbs too.
  const PpoActResult one = learner.ActDetailed(obs.topRows(1));
  EXPECT_NEAR(learner.LogProbs(obs.topRows(1), one.raw_actions)[0], one.log_probs[0], 1e-5);
  EXPECT_NEAR(learner.Values(obs.topRows(1))[0], r.values[0], 1e-6);
}

TEST(PpoLearnerTest, WithoutExplorationActsWithTheMean) {
  PpoLearner learner(SmallConfig(3, 2));
  learner.SetExploration(false);
  const Matrix obs = Matrix::Random(4, 3);
  const Matrix a1 = learner.Act(obs);
  const Matrix a2 = learner.Act(obs);
  EXPECT_EQ(a1, a2);
  EXPECT_TRUE(learner.Act(obs.topRows(1)).isApprox(a1.topRows(1), 1e-5));  // gemv vs gemm
  EXPECT_EQ(learner.Name(), "ppo");
  EXPECT_EQ(learner.Version(), 1U);
  EXPECT_THROW(learner.Act(Matrix::Zero(1, 4)), std::invalid_argument);
}

TEST(PpoLearnerTest, UpdateWithoutStepsThrows) {
  PpoLearner learner(SmallConfig(1, 1));
  EXPECT_THROW(learner.Update(), std::logic_error);
}

void TrainOneBatch(PpoLearner& learner, uint64_t seed) {
  std::mt19937_64 rng(seed);
  uint64_t episode = 0;
  RunBanditBatch(learner, rng, episode);
  learner.Update();
}

TEST(PpoLearnerTest, SerializeRoundTripIsIdentical) {
  PpoConfig c = SmallConfig(1, 1);
  PpoLearner original(c);
  TrainOneBatch(original, 1);
  std::stringstream checkpoint;
  original.Serialize(checkpoint);

  PpoConfig other_seed = c;
  other_seed.seed = 99;
  PpoLearner restored(other_seed);
  restored.Deserialize(checkpoint);
  EXPECT_EQ(restored.Networks().Parameters(), original.Networks().Parameters());
  EXPECT_EQ(restored.Optimizer().FirstMoment(), original.Optimizer().FirstMoment());
  EXPECT_EQ(restored.Optimizer().SecondMoment(), original.Optimizer().SecondMoment());
  EXPECT_EQ(restored.Optimizer().StepCount(), original.Optimizer().StepCount());
  EXPECT_EQ(restored.Normalizer().Mean(), original.Normalizer().Mean());
  EXPECT_EQ(restored.Normalizer().Count(), original.Normalizer().Count());
  EXPECT_EQ(restored.TimestepsSoFar(), original.TimestepsSoFar());
  EXPECT_EQ(restored.Iterations(), original.Iterations());
  EXPECT_EQ(restored.Version(), original.Version());
  std::stringstream again;
  restored.Serialize(again);
  EXPECT_EQ(again.str(), checkpoint.str());

  // Same RNG state: the same samples, and the same next update.
  const Matrix obs = Matrix::Random(3, 1);
  EXPECT_EQ(restored.Act(obs), original.Act(obs));
  TrainOneBatch(original, 2);
  TrainOneBatch(restored, 2);
  EXPECT_EQ(restored.Networks().Parameters(), original.Networks().Parameters());
}

TEST(PpoLearnerTest, DeserializeRejectsForeignOrMismatchedCheckpoints) {
  PpoLearner learner(SmallConfig(1, 1));
  const auto before = learner.Networks().Parameters();
  auto expect_error = [&](const std::string& bytes, const std::string& fragment) {
    std::stringstream ss(bytes);
    try {
      learner.Deserialize(ss);
      FAIL() << "expected UsageError containing " << fragment;
    } catch (const core::UsageError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
    EXPECT_EQ(learner.Networks().Parameters(), before);  // unchanged
  };
  expect_error("definitely not a checkpoint", "bad magic");
  expect_error("", "bad magic");

  PpoLearner wider(SmallConfig(2, 1));
  std::stringstream wide;
  wider.Serialize(wide);
  expect_error(wide.str(), "2 inputs");

  PpoLearner other(SmallConfig(1, 1));
  TrainOneBatch(other, 3);
  std::stringstream good;
  other.Serialize(good);
  expect_error(good.str().substr(0, good.str().size() / 2), "stream ended");
  std::string bumped = good.str();
  bumped[8] = 7;  // format version
  expect_error(bumped, "format version");
}

}  // namespace
}  // namespace pursuit::learn
