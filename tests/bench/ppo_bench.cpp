// PPO learner cost with seed 002's Table 5.1 shapes: 2048 samples per batch, 10 epochs of
// minibatches of 64, 49 inputs, 8 actions, 2x64 tanh policy and value networks.
//   BM_PpoIteration          one full Update() (GAE, normaliser, 320 Adam steps, statistics)
//   BM_PolicyForwardSingle   normalise + policy mean for one observation (networks only)
//   BM_PolicyActSingle       PpoLearner::ActSingle: sample, log-prob and value, no allocation
//   BM_PolicyActInterface    Policy::Act on a 1 x 49 matrix (allocates the returned matrix)
//   BM_PolicyForwardBatch2048  policy means for 2048 observations
// Reference on the development machine: Debian's PyTorch 1.13 takes ~0.5 s per iteration and
// ~17 us per single forward.

#include <benchmark/benchmark.h>

#include <random>

#include "pursuit/learn/ppo_learner.hpp"

namespace {

using pursuit::learn::Matrix;
using pursuit::learn::PpoConfig;
using pursuit::learn::PpoLearner;
using pursuit::learn::PpoStep;

void FillBatch(PpoLearner& learner, std::mt19937_64& rng) {
  const PpoConfig& c = learner.Config();
  std::normal_distribution<double> normal(0.0, 1.0);
  // 8 parallel episodes of 256 steps each, interleaved.
  const int envs = 8;
  PpoStep step;
  step.observation.resize(c.observation_size);
  step.action.resize(c.action_size);
  for (int t = 0; t < c.timesteps_per_batch; ++t) {
    for (int i = 0; i < c.observation_size; ++i) step.observation[i] = normal(rng);
    double value = 0.0;
    double log_prob = 0.0;
    learner.ActSingle(step.observation.data(), step.action.data(), nullptr, &log_prob, &value);
    step.episode_id = static_cast<uint64_t>(t % envs);
    step.reward = normal(rng);
    step.value = value;
    step.log_prob = log_prob;
    step.terminal = false;
    step.truncated = false;
    learner.AddStep(step);
  }
}

void BM_PpoIteration(benchmark::State& state) {
  PpoConfig config;
  config.seed = 1;
  PpoLearner learner(config);
  std::mt19937_64 rng(2);
  for (auto _ : state) {
    state.PauseTiming();
    FillBatch(learner, rng);
    state.ResumeTiming();
    auto stats = learner.Update();
    benchmark::DoNotOptimize(stats);
  }
  state.SetItemsProcessed(state.iterations() * config.timesteps_per_batch);
}
BENCHMARK(BM_PpoIteration)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_PolicyForwardSingle(benchmark::State& state) {
  PpoConfig config;
  PpoLearner learner(config);
  pursuit::learn::PpoNetworks& nets = learner.MutableNetworks();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd obs(config.observation_size);
  for (int i = 0; i < obs.size(); ++i) obs[i] = normal(rng);
  Eigen::VectorXf x(config.observation_size);
  for (auto _ : state) {
    learner.Normalizer().NormalizeInto(obs, x);
    const auto& mean = nets.PolicyMeanSingle(x);
    benchmark::DoNotOptimize(mean.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PolicyForwardSingle)->Unit(benchmark::kMicrosecond);

void BM_PolicyActSingle(benchmark::State& state) {
  PpoConfig config;
  PpoLearner learner(config);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd obs(config.observation_size);
  for (int i = 0; i < obs.size(); ++i) obs[i] = normal(rng);
  Eigen::VectorXd raw(config.action_size), act(config.action_size);
  double log_prob = 0.0, value = 0.0;
  for (auto _ : state) {
    learner.ActSingle(obs.data(), raw.data(), act.data(), &log_prob, &value);
    benchmark::DoNotOptimize(act.data());
    benchmark::DoNotOptimize(value);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PolicyActSingle)->Unit(benchmark::kMicrosecond);

void BM_PolicyActInterface(benchmark::State& state) {
  PpoConfig config;
  PpoLearner learner(config);
  learner.SetExploration(false);
  Matrix obs = Matrix::Random(1, config.observation_size);
  for (auto _ : state) {
    Matrix a = learner.Act(obs);
    benchmark::DoNotOptimize(a.data());
  }
}
BENCHMARK(BM_PolicyActInterface)->Unit(benchmark::kMicrosecond);

void BM_PolicyForwardBatch2048(benchmark::State& state) {
  PpoConfig config;
  PpoLearner learner(config);
  pursuit::learn::PpoNetworks& nets = learner.MutableNetworks();
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(config.observation_size, 2048);
  for (auto _ : state) {
    const auto& means = nets.PolicyMeans(x);
    benchmark::DoNotOptimize(means.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 2048);
}
BENCHMARK(BM_PolicyForwardBatch2048)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
