// PpoLearner: acting contract, learning on toy continuous tasks with a fixed seed, and
// checkpoint round trips.

#include "pursuit/learn/ppo_learner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <sstream>
#include <string>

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
  // The learner keeps its own configuration (here its seed); the state is byte-identical.
  EXPECT_EQ(restored.Config().seed, 99U);
  std::stringstream again;
  restored.Serialize(again);
  const size_t state = checkpoint.str().find("PNET");
  ASSERT_NE(state, std::string::npos);
  EXPECT_EQ(again.str().substr(state), checkpoint.str().substr(state));
  EXPECT_NE(again.str(), checkpoint.str());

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
  expect_error(wide.str(), "observation_size 2 (this learner: 1)");
  PpoConfig two_actions_narrow = SmallConfig(1, 2);
  two_actions_narrow.hidden_sizes = {16};
  PpoLearner mismatched(two_actions_narrow);
  std::stringstream both;
  mismatched.Serialize(both);
  expect_error(both.str(),
               "differs from this learner's: action_size 2 (this learner: 1); hidden_sizes [16] "
               "(this learner: [64,64])");

  PpoLearner other(SmallConfig(1, 1));
  TrainOneBatch(other, 3);
  std::stringstream good;
  other.Serialize(good);
  expect_error(good.str().substr(0, good.str().size() / 2), "stream ended");
  std::string bumped = good.str();
  bumped[8] = 7;  // format version
  expect_error(bumped, "format version");
}

std::string Bytes(const PpoLearner& learner) {
  std::stringstream ss;
  learner.Serialize(ss);
  return ss.str();
}

std::unique_ptr<PpoLearner> LoadBytes(const std::string& bytes) {
  std::stringstream ss(bytes);
  return PpoLearner::Load(ss);
}

// Loads `bytes`, expecting a UsageError whose message contains `fragment`.
void ExpectLoadError(const std::string& bytes, const std::string& fragment) {
  try {
    LoadBytes(bytes);
    FAIL() << "expected UsageError containing " << fragment;
  } catch (const core::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// A configuration unlike the defaults in every stored field.
PpoConfig UnusualConfig() {
  PpoConfig c = SmallConfig(3, 2);
  c.hidden_sizes = {8, 5, 4};
  c.action_low = {-10.0, 0.25};
  c.action_high = {10.0, 1.5};
  c.timesteps_per_batch = 96;
  c.clip_param = 0.1;
  c.entropy_coeff = 0.01;
  c.optim_epochs = 3;
  c.optim_stepsize = 1e-3;
  c.optim_batch_size = 32;
  c.gamma = 0.9;
  c.lambda = 0.8;
  c.schedule = PpoSchedule::kConstant;
  c.total_timesteps = 12345;
  c.seed = 4242;
  c.adam.beta1 = 0.8;
  c.adam.beta2 = 0.99;
  c.adam.epsilon = 1e-6;
  c.normalizer.epsilon = 0.5;
  c.normalizer.min_variance = 0.04;
  c.normalizer.clip = 3.0;
  return c;
}

void TrainUnusual(PpoLearner& learner, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  uint64_t episode = 0;
  while (!learner.ReadyToUpdate()) {
    PpoStep s;
    s.episode_id = episode++;
    s.observation.resize(3);
    for (int k = 0; k < 3; ++k) s.observation[k] = normal(rng);
    s.action.resize(2);
    learner.ActSingle(s.observation.data(), s.action.data(), nullptr, &s.log_prob, &s.value);
    s.reward = -s.action.squaredNorm();
    s.terminal = true;
    learner.AddStep(s);
  }
  learner.Update();
}

TEST(PpoLearnerTest, LoadRebuildsTheLearnerFromTheStoredConfiguration) {
  const PpoConfig c = UnusualConfig();
  PpoLearner original(c);
  TrainUnusual(original, 1);
  const std::string checkpoint = Bytes(original);
  const auto loaded = LoadBytes(checkpoint);
  ASSERT_NE(loaded, nullptr);
  const PpoConfig& l = loaded->Config();
  EXPECT_EQ(l.observation_size, 3);
  EXPECT_EQ(l.action_size, 2);
  EXPECT_EQ(l.hidden_sizes, c.hidden_sizes);
  EXPECT_EQ(l.action_low, c.action_low);
  EXPECT_EQ(l.action_high, c.action_high);
  EXPECT_EQ(l.timesteps_per_batch, c.timesteps_per_batch);
  EXPECT_EQ(l.clip_param, c.clip_param);
  EXPECT_EQ(l.entropy_coeff, c.entropy_coeff);
  EXPECT_EQ(l.optim_epochs, c.optim_epochs);
  EXPECT_EQ(l.optim_stepsize, c.optim_stepsize);
  EXPECT_EQ(l.optim_batch_size, c.optim_batch_size);
  EXPECT_EQ(l.gamma, c.gamma);
  EXPECT_EQ(l.lambda, c.lambda);
  EXPECT_EQ(l.schedule, c.schedule);
  EXPECT_EQ(l.total_timesteps, c.total_timesteps);
  EXPECT_EQ(l.seed, c.seed);
  EXPECT_EQ(l.adam.beta1, c.adam.beta1);
  EXPECT_EQ(l.adam.beta2, c.adam.beta2);
  EXPECT_EQ(l.adam.epsilon, c.adam.epsilon);
  EXPECT_EQ(l.normalizer.epsilon, c.normalizer.epsilon);
  EXPECT_EQ(l.normalizer.min_variance, c.normalizer.min_variance);
  EXPECT_EQ(l.normalizer.clip, c.normalizer.clip);
  EXPECT_EQ(loaded->Networks().Parameters(), original.Networks().Parameters());
  EXPECT_EQ(loaded->Normalizer().Mean(), original.Normalizer().Mean());
  EXPECT_EQ(loaded->TimestepsSoFar(), original.TimestepsSoFar());
  EXPECT_EQ(loaded->Iterations(), 1);
  EXPECT_EQ(loaded->Version(), original.Version());
  EXPECT_TRUE(loaded->Exploration());
  EXPECT_EQ(Bytes(*loaded), checkpoint);  // byte-identical round trip

  // It acts (clipped to the stored bounds) and resumes training exactly like the original.
  const Matrix obs = Matrix::Random(4, 3) * 3.0;
  const Matrix a = loaded->Act(obs);
  EXPECT_EQ(a, original.Act(obs));
  EXPECT_GE(a.col(1).minCoeff(), 0.25);
  EXPECT_LE(a.col(1).maxCoeff(), 1.5);
  TrainUnusual(original, 2);
  TrainUnusual(*loaded, 2);
  EXPECT_EQ(loaded->Networks().Parameters(), original.Networks().Parameters());
}

TEST(PpoLearnerTest, LoadRejectsTruncatedCheckpointsAtEveryCut) {
  PpoConfig c = SmallConfig(2, 1);
  c.hidden_sizes = {4};
  PpoLearner original(c);
  const std::string checkpoint = Bytes(original);
  for (size_t n = 0; n < checkpoint.size(); ++n) {
    std::stringstream ss(checkpoint.substr(0, n));
    EXPECT_THROW(PpoLearner::Load(ss), core::UsageError) << "cut at " << n;
  }
  ExpectLoadError(checkpoint.substr(0, checkpoint.size() - 1), "end of checkpoint");
  ExpectLoadError(checkpoint.substr(0, 30), "stream ended");
  EXPECT_NO_THROW(LoadBytes(checkpoint));
}

TEST(PpoLearnerTest, LoadRejectsForeignAndCorruptCheckpoints) {
  ExpectLoadError("", "bad magic");
  ExpectLoadError("pursuit-wfnn....", "bad magic");
  const std::string good = Bytes(PpoLearner(SmallConfig(1, 1)));
  // Layout: magic (8), version (4), "CONF" (4), observation_size (4), action_size (4),
  // hidden layer count (4), hidden sizes...
  auto with_int32 = [&](size_t at, int32_t value) {
    std::string bytes = good;
    std::memcpy(bytes.data() + at, &value, sizeof(value));
    return bytes;
  };
  ExpectLoadError(with_int32(8, 9), "format version 9");
  ExpectLoadError(with_int32(12, 0x4e4f4358), "expected section 'CONF'");
  ExpectLoadError(with_int32(16, -3), "invalid stored configuration: ppo.observation_size");
  ExpectLoadError(with_int32(20, 1 << 24), "implausible action_size");
  ExpectLoadError(with_int32(24, 1000), "implausible hidden layer count 1000");
  ExpectLoadError(with_int32(28, 1 << 30), "implausible network size");
  ExpectLoadError(with_int32(28, 0), "ppo.hidden_sizes entries must be > 0");
}

TEST(PpoLearnerTest, VersionOneCheckpointsStillDeserializeButCannotBeLoaded) {
  // A version 1 checkpoint is today's with the version 1 and no configuration section.
  PpoLearner original(SmallConfig(1, 1));
  TrainOneBatch(original, 4);
  const std::string v2 = Bytes(original);
  const size_t networks = v2.find("PNET");
  ASSERT_NE(networks, std::string::npos);
  std::string v1 = v2.substr(0, 8) + std::string(4, '\0') + v2.substr(networks);
  v1[8] = 1;
  ExpectLoadError(v1, "format version 1 stores no configuration");
  PpoLearner restored(SmallConfig(1, 1));
  std::stringstream ss(v1);
  restored.Deserialize(ss);
  EXPECT_EQ(restored.Networks().Parameters(), original.Networks().Parameters());
  EXPECT_EQ(Bytes(restored), v2);
}

}  // namespace
}  // namespace pursuit::learn
