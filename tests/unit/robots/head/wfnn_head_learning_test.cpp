// Learning check of the WFNN on a simplified active head (no simulator): one verge-like joint
// with an ideal velocity response, a static target at a random angle, a linear camera
// x = f (target - theta) px, 15 Hz. Reward per step: -|x'|/80 - 0.1 |u - theta_dot| (pixel
// error after the step, plus a smoothness penalty on the change of velocity command), as in seed
// 000 Fig. 4 without the target-velocity term. The greedy policy after a few thousand steps of
// experience must fixate far better than the untrained network.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "pursuit/robots/head/head_controllers.hpp"
#include "pursuit/learn/wfnn.hpp"

namespace pursuit::learn {
namespace {

constexpr double kFocalPx = 171.6;
constexpr double kDt = 1.0 / 15.0;
constexpr double kHalfWidthPx = 80.0;
constexpr int kEpisodeSteps = 30;      // 2 s
constexpr double kTargetRange = 0.35;  // rad, the target starts in view

class HeadModel {
 public:
  explicit HeadModel(double target) : target_(target) { x_ = Pixels(); }
  Matrix Observation() const {
    Matrix o(1, 5);
    const bool visible = std::abs(x_) <= kHalfWidthPx;
    o << theta_, theta_dot_, std::clamp(x_, -kHalfWidthPx, kHalfWidthPx), dx_, visible ? 1.0 : 0.0;
    return o;
  }
  double Step(double u) {
    const double reward_smooth = -0.1 * std::abs(u - theta_dot_);
    theta_ += u * kDt;
    theta_dot_ = u;
    const double x_new = Pixels();
    dx_ = (x_new - x_) / kDt;
    x_ = x_new;
    return -std::abs(x_) / kHalfWidthPx + reward_smooth;
  }
  double PixelError() const { return std::abs(x_); }

 private:
  double Pixels() const { return kFocalPx * (target_ - theta_); }
  double target_;
  double theta_ = 0.0;
  double theta_dot_ = 0.0;
  double x_ = 0.0;
  double dx_ = 0.0;
};

// Mean |x| over all steps of episodes towards 20 fixed targets, acting greedily.
template <typename ActFn>
double MeanPixelError(ActFn act) {
  double sum = 0.0;
  int n = 0;
  for (int e = 0; e < 20; ++e) {
    const double target = -kTargetRange + 2.0 * kTargetRange * (e + 0.5) / 20.0;
    HeadModel head(target);
    for (int s = 0; s < kEpisodeSteps; ++s) {
      head.Step(act(head.Observation()));
      sum += head.PixelError();
      ++n;
    }
  }
  return sum / n;
}

struct LearningResult {
  double untrained_px;
  double trained_px;
};

LearningResult Learn(WfnnConfig config, int episodes, int train_per_step) {
  WfnnLearner learner(config);
  auto greedy = [&learner](const Matrix& obs) { return learner.GreedyActions(obs)(0, 0); };
  LearningResult result{MeanPixelError(greedy), 0.0};
  std::mt19937_64 rng(config.seed + 1000);
  std::uniform_real_distribution<double> target_dist(-kTargetRange, kTargetRange);
  for (int e = 0; e < episodes; ++e) {
    HeadModel head(target_dist(rng));
    for (int s = 0; s < kEpisodeSteps; ++s) {
      const Matrix obs = head.Observation();
      const double u = learner.Act(obs)(0, 0);
      const double reward = head.Step(u);
      // Episodes end on a time limit: not terminal, so they bootstrap.
      learner.Add(obs.row(0).transpose(), Eigen::VectorXd::Constant(1, u), reward,
                  head.Observation().row(0).transpose(), false);
      learner.TrainSteps(train_per_step);
    }
  }
  learner.Publish();
  result.trained_px = MeanPixelError(greedy);
  return result;
}

TEST(WfnnHeadLearning, GreedyPolicyFixatesAfterAFewThousandSteps) {
  // Reference figures for the same episodes.
  ProportionalController p;
  const double proportional_px =
      MeanPixelError([&p](const Matrix& obs) { return p.Act(obs)(0, 0); });
  const double still_px = MeanPixelError([](const Matrix&) { return 0.0; });

  WfnnConfig config;         // the head defaults
  const int episodes = 150;  // 4,500 steps = 5 minutes at 15 Hz
  const LearningResult q = Learn(config, episodes, 10);
  config.update = WfnnUpdate::kAdvantage;
  const LearningResult adv = Learn(config, episodes, 10);
  std::printf(
      "head model, mean |x| px over 20 greedy episodes: not moving %.1f, proportional %.1f | "
      "Q-learning untrained %.1f -> trained %.1f | advantage untrained %.1f -> trained %.1f\n",
      still_px, proportional_px, q.untrained_px, q.trained_px, adv.untrained_px, adv.trained_px);
  // Seen with seed 1: not moving 30.0, proportional 2.8, Q 66.2 -> 2.7, advantage 66.2 -> 5.4;
  // over seeds 1-8 Q-learning ends at 2.7-5.6 px.
  EXPECT_LT(q.trained_px, 0.25 * q.untrained_px);
  EXPECT_LT(q.trained_px, 0.25 * still_px);
  EXPECT_LT(adv.trained_px, 0.25 * adv.untrained_px);
  EXPECT_LT(adv.trained_px, 0.5 * still_px);
}

}  // namespace
}  // namespace pursuit::learn
