#include "pursuit/learn/wfnn.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/learners.hpp"

namespace pursuit::learn {
namespace {

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (const double x : v) out[i++] = x;
  return out;
}

Eigen::VectorXd RandomVec(int n, std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

Matrix HeadObs(double theta, double theta_dot, double x, double dx, double visible = 1.0) {
  Matrix m(1, 5);
  m << theta, theta_dot, x, dx, visible;
  return m;
}

// A small multi-dimensional config for gradient checks.
WfnnConfig SmallConfig() {
  WfnnConfig c;
  c.state_size = 3;
  c.action_size = 2;
  c.action_low = {-1.0, 0.0};
  c.action_high = {1.0, 4.0};
  c.state_offset = {0.5, 0.0, -1.0};
  c.state_scale = {2.0, 1.0, 0.5};
  c.wires = 4;
  c.hidden = 6;
  c.smoothing = 0.1;
  return c;
}

TEST(WfnnConfig, DefaultsAreValidAndProblemsAreAllReported) {
  EXPECT_TRUE(ValidateWfnnConfig(WfnnConfig{}).empty());
  WfnnConfig bad;
  bad.gamma = 1.0;
  bad.wires = 0;
  bad.state_scale = {1.0, 2.0};
  bad.update = WfnnUpdate::kAdvantage;
  bad.advantage_k_per_second = 30.0;  // k = 2
  const auto problems = ValidateWfnnConfig(bad);
  EXPECT_EQ(problems.size(), 4u);
  try {
    WfnnLearner learner(bad);
    FAIL();
  } catch (const core::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gamma"), std::string::npos) << what;
    EXPECT_NE(what.find("wires"), std::string::npos) << what;
    EXPECT_NE(what.find("state_scale"), std::string::npos) << what;
    EXPECT_NE(what.find("advantage k"), std::string::npos) << what;
  }
  EXPECT_EQ(ParseWfnnUpdate("advantage"), WfnnUpdate::kAdvantage);
  EXPECT_EQ(ParseWfnnUpdate(WfnnUpdateName(WfnnUpdate::kQ)), WfnnUpdate::kQ);
  EXPECT_THROW(ParseWfnnUpdate("sarsa"), core::UsageError);
  EXPECT_EQ(ParseWfnnOptimizer(WfnnOptimizerName(WfnnOptimizer::kAdam)), WfnnOptimizer::kAdam);
  EXPECT_EQ(ParseWfnnOptimizer("sgd"), WfnnOptimizer::kSgd);
  EXPECT_THROW(ParseWfnnOptimizer("rmsprop"), core::UsageError);
  WfnnConfig negative_clip;
  negative_clip.td_error_clip = -1.0;
  ASSERT_EQ(ValidateWfnnConfig(negative_clip).size(), 1u);
  EXPECT_NE(ValidateWfnnConfig(negative_clip)[0].find("td_error_clip"), std::string::npos);
  WfnnConfig double_q_alone;
  double_q_alone.double_q = true;  // without a target network there is no second estimate
  ASSERT_EQ(ValidateWfnnConfig(double_q_alone).size(), 1u);
  EXPECT_NE(ValidateWfnnConfig(double_q_alone)[0].find("target_sync_every"), std::string::npos);
  double_q_alone.target_sync_every = 100;
  EXPECT_TRUE(ValidateWfnnConfig(double_q_alone).empty());
}

// Double Q-learning's bootstrap: the chooser's best wire, valued by the evaluator's wires.
TEST(WfnnQFunction, ValueOfChoiceIsTheEvaluatorsQAtTheChoosersBestWire) {
  WfnnConfig config;
  config.action_size = 2;
  config.action_low = {-1.0, -1.0};
  config.action_high = {1.0, 1.0};
  const WfnnQFunction q(config);
  std::mt19937_64 rng(3);
  const Mlp chooser = q.MakeNetwork(rng);
  const Mlp evaluator = q.MakeNetwork(rng);
  for (const double theta : {-0.5, 0.1, 0.6}) {
    const Eigen::VectorXd x = Vec({theta, 0.3, -20.0, 50.0, 1.0});
    const WireSet chosen = q.Forward(chooser, x).wires;
    const Eigen::VectorXd u = q.PhysicalAction(chosen.actions.row(BestWire(chosen.values)).transpose());
    EXPECT_NEAR(q.ValueOfChoice(chooser, evaluator, x), q.Value(evaluator, x, u), 1e-12);
    // Wire-fitting averages the wires' values, so the choice never beats the evaluator's best;
    // chosen by the evaluator itself, it is that best (to the fitter's epsilon).
    const double best = q.Forward(evaluator, x).wires.values.maxCoeff();
    EXPECT_LE(q.ValueOfChoice(chooser, evaluator, x), best + 1e-12);
    EXPECT_NEAR(q.ValueOfChoice(evaluator, evaluator, x), best, 1e-4);
  }
}

TEST(WfnnQFunction, ScalesStatesAndMapsActionsIntoBounds) {
  const WfnnConfig config;
  const WfnnQFunction q(config);
  const Matrix scaled = q.ScaleStates(HeadObs(0.7, -2.0, 40.0, 300.0, 1.0));
  EXPECT_NEAR((scaled - HeadObs(1.0, -1.0, 0.5, 1.0, 1.0)).norm(), 0.0, 1e-15);
  EXPECT_EQ(q.ScaleStates(HeadObs(std::nan(""), 0, 0, 0))(0, 0), 0.0);
  EXPECT_THROW(q.ScaleStates(Matrix::Zero(1, 4)), std::invalid_argument);
  EXPECT_NEAR(q.PhysicalAction(Vec({0.5}))[0], 1.0, 1e-15);
  EXPECT_NEAR(q.NormaliseAction(Vec({3.0}))[0], 1.0, 1e-15);  // clipped
  // Initial wires are spread over the action range and stay inside the bounds.
  std::mt19937_64 rng(1);
  const Mlp net = q.MakeNetwork(rng);
  const WfnnForward f = q.Forward(net, Vec({0, 0, 0, 0, 1}));
  EXPECT_LT(f.wires.actions.minCoeff(), -0.4);
  EXPECT_GT(f.wires.actions.maxCoeff(), 0.4);
  EXPECT_LE(f.wires.actions.cwiseAbs().maxCoeff(), 1.0);
}

// The learner acts on a batch of rows (one simulator's slots), and how many rows come together
// depends on timing: a row's action and value must be the same bits as the row's alone, or a run
// would not repeat. (Eigen's many-row and one-row products differ in the last bits.)
TEST(WfnnQFunction, ARowsActionIsTheSameInABatchAsAlone) {
  WfnnConfig config;  // the mobile servo's sizes: 6 state values, 2 actions, 9 wires, 30 hidden
  config.state_size = 6;
  config.action_size = 2;
  config.action_low = {-1.0, -1.0};
  config.action_high = {1.0, 1.0};
  config.state_offset.assign(6, 0.0);
  config.state_scale.assign(6, 1.0);
  config.wires = 9;
  config.hidden = 30;
  const WfnnQFunction q(config);
  std::mt19937_64 rng(5);
  const Mlp net = q.MakeNetwork(rng);
  Matrix batch(4, 6);
  for (Eigen::Index r = 0; r < batch.rows(); ++r) batch.row(r) = RandomVec(6, rng, 2.0).transpose();
  const Matrix actions = q.GreedyActions(net, batch);
  const Eigen::VectorXd values = q.BestValues(net, batch);
  for (Eigen::Index r = 0; r < batch.rows(); ++r) {
    const Matrix alone = batch.row(r);
    EXPECT_TRUE((q.GreedyActions(net, alone).row(0).array() == actions.row(r).array()).all())
        << "row " << r;
    EXPECT_EQ(q.BestValues(net, alone)[0], values[r]) << "row " << r;
    EXPECT_EQ(q.Forward(net, batch.row(r).transpose()).wires.values.maxCoeff(), values[r]);
  }
}

TEST(WfnnQFunction, TdLossGradientMatchesFiniteDifferencesThroughTheWireFitter) {
  const WfnnConfig config = SmallConfig();
  const WfnnQFunction q(config);
  std::mt19937_64 rng(77);
  for (int trial = 0; trial < 5; ++trial) {
    Mlp net = q.MakeNetwork(rng);
    const Eigen::VectorXd obs = RandomVec(3, rng, 2.0);
    const Eigen::VectorXd action = Vec({RandomVec(1, rng)[0], 2.0 + 2.0 * RandomVec(1, rng)[0]});
    const double target = RandomVec(1, rng, 3.0)[0];
    MlpGradients g;
    q.TdLoss(net, obs, action, target, &g);
    const Eigen::VectorXd analytic = g.Flatten();
    const Eigen::VectorXd p0 = net.Parameters();
    const double h = 1e-6;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < p0.size(); ++i) {
      Eigen::VectorXd p = p0;
      p[i] += h;
      net.SetParameters(p);
      const double up = q.TdLoss(net, obs, action, target, nullptr);
      p[i] -= 2 * h;
      net.SetParameters(p);
      const double down = q.TdLoss(net, obs, action, target, nullptr);
      const double numeric = (up - down) / (2 * h);
      worst = std::max(worst, std::abs(numeric - analytic[i]) /
                                  std::max(std::abs(numeric) + std::abs(analytic[i]), 1e-7));
    }
    net.SetParameters(p0);
    EXPECT_LT(worst, 1e-5) << "trial " << trial;
  }
}

TEST(WfnnQFunction, ClippedTdErrorIsTheHuberLossAndItsGradientMatchesFiniteDifferences) {
  WfnnConfig config = SmallConfig();
  config.td_error_clip = 0.5;
  const WfnnQFunction clipped(config);
  const WfnnQFunction plain(SmallConfig());
  std::mt19937_64 rng(78);
  Mlp net = clipped.MakeNetwork(rng);
  const Eigen::VectorXd obs = RandomVec(3, rng, 2.0);
  const Eigen::VectorXd action = Vec({0.3, 1.0});
  const double q = clipped.Value(net, obs, action);
  // Within the clip: the squared error, as without it.
  EXPECT_DOUBLE_EQ(clipped.TdLoss(net, obs, action, q + 0.2, nullptr), 0.5 * 0.2 * 0.2);
  // Beyond it: c (|e| - c / 2), and the gradient is the plain one scaled by c / |e|.
  const double target = q - 3.0;
  EXPECT_NEAR(clipped.TdLoss(net, obs, action, target, nullptr), 0.5 * (3.0 - 0.25), 1e-12);
  MlpGradients g_clipped;
  MlpGradients g_plain;
  clipped.TdLoss(net, obs, action, target, &g_clipped);
  plain.TdLoss(net, obs, action, target, &g_plain);
  EXPECT_NEAR((g_clipped.Flatten() - g_plain.Flatten() * (0.5 / 3.0)).norm(), 0.0, 1e-12);
  const Eigen::VectorXd p0 = net.Parameters();
  const Eigen::VectorXd analytic = g_clipped.Flatten();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < p0.size(); ++i) {
    Eigen::VectorXd p = p0;
    p[i] += 1e-6;
    net.SetParameters(p);
    const double up = clipped.TdLoss(net, obs, action, target, nullptr);
    p[i] -= 2e-6;
    net.SetParameters(p);
    const double down = clipped.TdLoss(net, obs, action, target, nullptr);
    const double numeric = (up - down) / 2e-6;
    worst = std::max(worst, std::abs(numeric - analytic[i]) /
                                std::max(std::abs(numeric) + std::abs(analytic[i]), 1e-7));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(WfnnTarget, QAndAdvantageFormulasOnAHandComputedExample) {
  // Q: r + gamma max Q(x') = -1 + 0.9 * -2 = -2.8; terminal: r = -1.
  EXPECT_DOUBLE_EQ(TdTarget(WfnnUpdate::kQ, -1.0, 0.9, 0.2, -2.0, -3.0, false), -2.8);
  EXPECT_DOUBLE_EQ(TdTarget(WfnnUpdate::kQ, -1.0, 0.9, 0.2, -2.0, -3.0, true), -1.0);
  // Advantage, k = 0.2: (-2.8) / 0.2 + (1 - 5) * -3 = -14 + 12 = -2.
  EXPECT_NEAR(TdTarget(WfnnUpdate::kAdvantage, -1.0, 0.9, 0.2, -2.0, -3.0, false), -2.0, 1e-12);
  // Terminal: -1 / 0.2 + 12 = 7.
  EXPECT_NEAR(TdTarget(WfnnUpdate::kAdvantage, -1.0, 0.9, 0.2, -2.0, -3.0, true), 7.0, 1e-12);
  // k = 1 is Q-learning.
  EXPECT_DOUBLE_EQ(TdTarget(WfnnUpdate::kAdvantage, -1.0, 0.9, 1.0, -2.0, -3.0, false), -2.8);
  WfnnConfig c;
  c.advantage_k_per_second = 3.0;
  EXPECT_NEAR(c.AdvantageK(), 0.2, 1e-15);  // 3/s at 15 Hz
}

// One TrainSteps(1) of the learner equals one SGD step on the loss with the eq. (3) target
// computed by hand from the learner's own outputs, k = k_per_second * control period.
TEST(WfnnLearner, AdvantageUpdateUsesEquationThree) {
  WfnnConfig config;
  config.update = WfnnUpdate::kAdvantage;
  config.advantage_k_per_second = 3.0;
  config.gamma = 0.8;
  config.learning_rate = 0.05;
  WfnnLearner learner(config);
  const Eigen::VectorXd x = Vec({0.1, 0.5, -20.0, 40.0, 1.0});
  const Eigen::VectorXd x2 = Vec({0.13, 0.4, -15.0, 60.0, 1.0});
  const Eigen::VectorXd u = Vec({0.4});
  ASSERT_TRUE(learner.Add(x, u, -0.3, x2, false));
  Mlp net = learner.LearnerNetwork();
  const WfnnQFunction& q = learner.QFunction();
  const double max_next = q.Forward(net, x2).wires.values.maxCoeff();
  const double max_here = q.Forward(net, x).wires.values.maxCoeff();
  const double k = 0.2;
  const double target = (-0.3 + 0.8 * max_next) / k + (1.0 - 1.0 / k) * max_here;
  MlpGradients g;
  q.TdLoss(net, x, u, target, &g);
  net.SgdStep(g, 0.05);
  const WfnnTrainStats stats = learner.TrainSteps(1);
  EXPECT_EQ(stats.updates, 1);
  EXPECT_EQ(learner.UpdateCount(), 1u);
  EXPECT_NEAR((learner.LearnerNetwork().Parameters() - net.Parameters()).norm(), 0.0, 1e-14);
}

TEST(WfnnLearner, TerminalTransitionsDoNotBootstrap) {
  WfnnConfig config;
  config.learning_rate = 0.05;
  WfnnLearner learner(config);
  const Eigen::VectorXd x = Vec({0.0, 0.0, 30.0, 0.0, 1.0});
  const Eigen::VectorXd u = Vec({1.0});
  learner.Add(x, u, -0.5, Vec({0.0, 0.0, 9999.0, 0.0, 1.0}), true);
  for (int i = 0; i < 400; ++i) learner.TrainSteps(1);
  EXPECT_NEAR(learner.QFunction().Value(learner.LearnerNetwork(), x, u), -0.5, 0.02);
}

TEST(WfnnLearner, ExplorationOffIsDeterministicAndOnStaysInBounds) {
  WfnnLearner learner;
  const Matrix obs = HeadObs(0.1, 0.2, -30.0, 10.0);
  learner.SetExploration(false);
  const Matrix a = learner.Act(obs);
  EXPECT_EQ(a, learner.Act(obs));
  EXPECT_EQ(a, learner.GreedyActions(obs));
  learner.SetExploration(true);
  Matrix batch(200, 5);
  for (int r = 0; r < 200; ++r) batch.row(r) = obs;
  const Matrix noisy = learner.Act(batch);
  EXPECT_GT(noisy.maxCoeff() - noisy.minCoeff(), 0.3);
  EXPECT_LE(noisy.cwiseAbs().maxCoeff(), 2.0);
  EXPECT_NEAR(noisy.mean(), a(0, 0), 0.1);
  EXPECT_THROW(learner.Act(Matrix::Zero(1, 4)), std::invalid_argument);
}

// Keyed noise: a row's noise depends on its (episode, step) only, not on the call order or on
// the other rows of the call, and keys spread it like the unkeyed stream does.
TEST(WfnnLearner, KeyedExplorationDependsOnlyOnEpisodeAndStep) {
  WfnnLearner learner;
  const Matrix obs = HeadObs(0.1, 0.2, -30.0, 10.0);
  const double greedy = learner.GreedyActions(obs)(0, 0);
  const WfnnLearner::NoiseKey key{7, 3};
  const Matrix alone = learner.Act(obs, {key});
  Matrix pair(2, 5);
  pair.row(0) = obs;
  pair.row(1) = obs;
  const Matrix with_other = learner.Act(pair, {{9, 1}, key});  // after another row
  EXPECT_EQ(alone(0, 0), with_other(1, 0));
  EXPECT_NE(alone(0, 0), with_other(0, 0));
  EXPECT_NE(alone(0, 0), greedy);
  Matrix batch(200, 5);
  std::vector<WfnnLearner::NoiseKey> keys;
  for (int r = 0; r < 200; ++r) {
    batch.row(r) = obs;
    keys.push_back({static_cast<uint64_t>(r / 20), static_cast<uint32_t>(r % 20)});
  }
  const Matrix noisy = learner.Act(batch, keys);
  EXPECT_GT(noisy.maxCoeff() - noisy.minCoeff(), 0.3);
  EXPECT_LE(noisy.cwiseAbs().maxCoeff(), 2.0);
  EXPECT_NEAR(noisy.mean(), greedy, 0.1);
  learner.SetExploration(false);
  EXPECT_EQ(learner.Act(obs, {key})(0, 0), greedy);
  EXPECT_THROW(learner.Act(pair, {key}), std::invalid_argument);
}

TEST(WfnnLearner, AddChecksSizesAndDropsNonFiniteTransitions) {
  WfnnLearner learner;
  const Eigen::VectorXd x = Vec({0, 0, 0, 0, 1});
  EXPECT_THROW(learner.Add(Vec({0, 0, 0, 0}), Vec({0}), 0.0, x, false), std::invalid_argument);
  EXPECT_THROW(learner.Add(x, Vec({0, 1}), 0.0, x, false), std::invalid_argument);
  EXPECT_FALSE(learner.Add(x, Vec({0}), std::nan(""), x, false));
  EXPECT_TRUE(learner.Add(x, Vec({5.0}), -1.0, x, false));  // out of bounds: clipped when used
  EXPECT_EQ(learner.ReplaySize(), 1u);
  EXPECT_EQ(learner.RejectedTransitions(), 1u);
  EXPECT_EQ(learner.TrainSteps(0).updates, 0);
  WfnnLearner empty;
  EXPECT_EQ(empty.TrainSteps(10).updates, 0);  // nothing to replay
}

TEST(WfnnLearner, PublishesEveryPublishEveryUpdates) {
  WfnnConfig config;
  config.publish_every = 10;
  WfnnLearner learner(config);
  learner.Add(Vec({0, 0, 10, 0, 1}), Vec({0.5}), -0.2, Vec({0, 0.5, 5, -75, 1}), false);
  const Matrix obs = HeadObs(0, 0, 10, 0);
  learner.SetExploration(false);
  const Matrix before = learner.Act(obs);
  learner.TrainSteps(9);
  EXPECT_EQ(learner.Version(), 0u);
  EXPECT_EQ(learner.Act(obs), before);  // acting copy unchanged until published
  EXPECT_EQ(learner.ActingNetwork().Parameters(),
            WfnnLearner(config).LearnerNetwork().Parameters());
  learner.TrainSteps(1);
  EXPECT_EQ(learner.Version(), 1u);
  EXPECT_EQ(learner.ActingNetwork().Parameters(), learner.LearnerNetwork().Parameters());
  learner.TrainSteps(25);
  EXPECT_EQ(learner.Version(), 3u);
  learner.Publish();
  EXPECT_EQ(learner.Version(), 4u);
}

// A contextual problem with a known optimum: x ~ U(-1, 1), u in [-1, 1], r = -|x + u|, next state
// independent of the action, so the optimal action is u* = -x for any gamma. Behaviour is uniform
// random (off-policy).
// The tiny problem: one state x and one action u in [-1, 1], reward -|x + u|, so the optimum is
// u* = -x; 3000 random transitions.
WfnnConfig TinyProblemConfig() {
  WfnnConfig config;
  config.state_size = 1;
  config.action_size = 1;
  config.action_low = {-1.0};
  config.action_high = {1.0};
  config.state_offset = {};
  config.state_scale = {};
  config.wires = 5;
  config.hidden = 12;
  config.gamma = 0.5;
  config.learning_rate = 0.02;
  config.seed = 3;
  return config;
}

void AddTinyProblemExperience(WfnnLearner& learner) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    const double x = unit(rng);
    const double u = unit(rng);
    learner.Add(Vec({x}), Vec({u}), -std::abs(x + u), Vec({unit(rng)}), false);
  }
}

// Mean |x + u*| of the greedy actions over 21 states in [-0.9, 0.9].
double TinyProblemGreedyError(WfnnLearner& learner) {
  Matrix xs(21, 1);
  for (int i = 0; i <= 20; ++i) xs(i, 0) = -0.9 + 1.8 * i / 20.0;
  learner.Publish();
  return (learner.GreedyActions(xs) + xs).cwiseAbs().mean();
}

TEST(WfnnLearner, QLearningFindsTheOptimumOfATinyProblem) {
  WfnnLearner learner(TinyProblemConfig());
  AddTinyProblemExperience(learner);
  const double untrained = TinyProblemGreedyError(learner);
  learner.TrainSteps(60000);
  const double trained = TinyProblemGreedyError(learner);
  RecordProperty("untrained_mean_abs_x_plus_u", std::to_string(untrained));
  RecordProperty("trained_mean_abs_x_plus_u", std::to_string(trained));
  std::printf("tiny problem: mean |x + u*| untrained %.3f, trained %.3f\n", untrained, trained);
  EXPECT_GT(untrained, 0.3);
  EXPECT_LT(trained, 0.1);
}

// Trains `config` on the tiny problem for `updates` and checks that it learned it; `what` names
// the variant in the printed figures.
void ExpectLearnsTheTinyProblem(const WfnnConfig& config, int updates, const char* what) {
  WfnnLearner learner(config);
  AddTinyProblemExperience(learner);
  const double untrained = TinyProblemGreedyError(learner);
  learner.TrainSteps(updates);
  const double trained = TinyProblemGreedyError(learner);
  std::printf("tiny problem, %s: mean |x + u*| untrained %.3f, trained %.3f\n", what, untrained,
              trained);
  EXPECT_GT(untrained, 0.3);
  EXPECT_LT(trained, 0.1);
}

WfnnConfig TinyProblemAdamConfig() {
  WfnnConfig config = TinyProblemConfig();
  config.learning_rate = 0.001;
  config.optimizer = WfnnOptimizer::kAdam;
  return config;
}

// Adam takes the same TD gradients as SGD and learns the tiny problem too, with a tenth of
// SGD's updates.
TEST(WfnnLearner, AdamLearnsTheTinyProblem) {
  ExpectLearnsTheTinyProblem(TinyProblemAdamConfig(), 6000, "adam");
}

// With a target network and double Q-learning, the learner still learns the tiny problem.
TEST(WfnnLearner, DoubleQLearnsTheTinyProblem) {
  WfnnConfig config = TinyProblemAdamConfig();
  config.target_sync_every = 200;
  config.double_q = true;
  ExpectLearnsTheTinyProblem(config, 6000, "adam, double Q");
}

// Act must not wait for training: while one long TrainSteps batch runs on another thread (holding
// the learner lock throughout), Act keeps answering, and versions advance underneath it.
TEST(WfnnLearner, ActAndTrainStepsRunConcurrently) {
  WfnnConfig config;
  config.publish_every = 20;
  WfnnLearner learner(config);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 500; ++i) {
    learner.Add(RandomVec(5, rng, 1.0), RandomVec(1, rng, 2.0), -std::abs(RandomVec(1, rng)[0]),
                RandomVec(5, rng, 1.0), i % 50 == 0);
  }
  std::atomic<bool> training{false};
  std::atomic<bool> done{false};
  std::thread trainer([&] {
    training = true;
    for (int round = 0; round < 4; ++round) learner.TrainSteps(5000);
    done = true;
  });
  std::atomic<bool> checkpoint_ok{false};
  std::thread adder([&] {
    std::mt19937_64 r2(6);
    for (int i = 0; !done; ++i) {
      learner.Add(RandomVec(5, r2), RandomVec(1, r2), -0.1, RandomVec(5, r2), false);
      if (i == 20) {  // a checkpoint taken while the others run (takes every lock)
        checkpoint_ok = WfnnLearner::Deserialize(learner.Serialize())->ReplaySize() > 500u;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  while (!training) std::this_thread::yield();
  int acts_during_training = 0;
  bool all_ok = true;
  unsigned last_version = 0;
  bool versions_monotone = true;
  Matrix obs(4, 5);
  while (!done) {
    for (int r = 0; r < 4; ++r) obs.row(r) = RandomVec(5, rng).transpose();
    const Matrix a = learner.Act(obs);
    all_ok = all_ok && a.allFinite() && a.cwiseAbs().maxCoeff() <= 2.0;
    const unsigned v = learner.Version();
    versions_monotone = versions_monotone && v >= last_version;
    last_version = v;
    if (!done) ++acts_during_training;
  }
  trainer.join();
  adder.join();
  EXPECT_TRUE(all_ok);
  EXPECT_TRUE(versions_monotone);
  EXPECT_GT(acts_during_training, 100);
  EXPECT_EQ(learner.UpdateCount(), 20000u);
  EXPECT_EQ(learner.Version(), 1000u);
  EXPECT_GT(learner.ReplaySize(), 500u);
  EXPECT_TRUE(checkpoint_ok);
}

TEST(WfnnLearner, RegistryMakesAnUntrainedHeadLearner) {
  auto policy = MakeLearner("wfnn", LearnerSpec{5, {-1.5}, {1.5}, 1.0 / 15.0, {}, {}});
  ASSERT_NE(policy, nullptr);
  EXPECT_EQ(policy->Name(), "wfnn");
  EXPECT_EQ(policy->ObservationSize(), 5);
  EXPECT_EQ(policy->ActionSize(), 1);
  EXPECT_EQ(policy->Version(), 0u);
  auto* wfnn = dynamic_cast<WfnnLearner*>(policy.get());
  ASSERT_NE(wfnn, nullptr);
  EXPECT_EQ(wfnn->Config().action_high[0], 1.5);
  EXPECT_EQ(wfnn->UpdateCount(), 0u);
  EXPECT_LE(policy->Act(HeadObs(0, 0, 50, 0)).cwiseAbs().maxCoeff(), 1.5);
}

}  // namespace
}  // namespace pursuit::learn
