// SnakeEnv: the gait's speed and turning radii in the physics, head correction, reward and
// failure rules, action decoding and validation, proprioception (cost per control step:
// tests/bench/sim_step_bench.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/snake/snake_env.hpp"
#include "../sim_test_util.hpp"

namespace pursuit::sim {
namespace {

using testing::Term;
using testing::Truth;

// A world with the target far ahead and no failure, to measure locomotion.
SnakeScenarioConfig Open(SnakeControlMode mode = SnakeControlMode::kIndirect) {
  SnakeScenarioConfig c = DefaultSnakeScenario("snake/train", mode);
  c.episode.failure_distance_m = 1e9;
  c.episode.max_steps = 100000;
  c.track.segments.clear();
  c.track.start_x_m = 1e6;
  c.track.pace_m_per_step = 0.0;
  c.track.lead_m = 0.0;
  return c;
}

struct Xy {
  double x;
  double y;
};

Xy Head(const Env& env) { return {Truth(env, "head_x_m"), Truth(env, "head_y_m")}; }

void RunGait(SnakeEnv& env, double bias, int steps, std::vector<Xy>* path = nullptr) {
  const double a[1] = {bias};
  for (int k = 0; k < steps; ++k) {
    env.Step(a);
    if (path) path->push_back(Head(env));
  }
}

// Radius of the circle through points (least squares, Kasa fit).
double FitRadius(const std::vector<Xy>& p) {
  double mx = 0, my = 0;
  for (const auto& q : p) {
    mx += q.x;
    my += q.y;
  }
  mx /= p.size();
  my /= p.size();
  double suu = 0, svv = 0, suv = 0, suuu = 0, svvv = 0, suvv = 0, svuu = 0;
  for (const auto& q : p) {
    const double u = q.x - mx, v = q.y - my;
    suu += u * u;
    svv += v * v;
    suv += u * v;
    suuu += u * u * u;
    svvv += v * v * v;
    suvv += u * v * v;
    svuu += v * u * u;
  }
  const double b1 = 0.5 * (suuu + suvv), b2 = 0.5 * (svvv + svuu);
  const double det = suu * svv - suv * suv;
  const double uc = (b1 * svv - b2 * suv) / det, vc = (suu * b2 - suv * b1) / det;
  return std::sqrt(uc * uc + vc * vc + (suu + svv) / p.size());
}

TEST(SnakeEnv, GaitSpeed) {
  SnakeEnv env(Open());
  double sum = 0.0;
  constexpr int kSeeds = 3;
  for (int seed = 0; seed < kSeeds; ++seed) {
    env.Reset(static_cast<uint64_t>(seed));
    RunGait(env, 0.0, 100);  // 5 s: through most of the smoothing ramp
    const Xy a = Head(env);
    RunGait(env, 0.0, 100);
    const Xy b = Head(env);
    const double speed = std::hypot(b.x - a.x, b.y - a.y) / 5.0;
    std::printf("[ snake    ] Table 3.1 gait, b = 0, seed %d: %.3f m/s over 5-10 s (%.3f m/s over "
                "0-5 s), heading drift %.1f deg\n",
                seed, speed, std::hypot(a.x, a.y) / 5.0,
                std::atan2(b.y - a.y, b.x - a.x) * 180.0 / std::numbers::pi);
    EXPECT_GT(speed, 1.0);
    EXPECT_LT(speed, 2.5);
    EXPECT_GT(b.x - a.x, 0.9 * std::hypot(b.x - a.x, b.y - a.y));  // forward, roughly straight
    sum += speed;
  }
  std::printf("[ snake    ] mean speed %.3f m/s\n", sum / kSeeds);
}

TEST(SnakeEnv, TurningRadius) {
  std::vector<double> radii;
  for (double bias : {0.5, 1.0, 2.0, 5.0, 10.0}) {
    double r_signed[2];
    for (int sign = 0; sign < 2; ++sign) {
      SnakeEnv env(Open());
      const double b = sign == 0 ? bias : -bias;
      RunGait(env, b, 100);
      std::vector<Xy> path;
      RunGait(env, b, 200, &path);
      const double radius = FitRadius(path);
      // Turning direction from the heading change of the path.
      const double h0 = std::atan2(path[20].y - path[0].y, path[20].x - path[0].x);
      const double h1 = std::atan2(path[40].y - path[20].y, path[40].x - path[20].x);
      const double turn = std::remainder(h1 - h0, 2 * std::numbers::pi);
      r_signed[sign] = turn >= 0 ? radius : -radius;
    }
    std::printf("[ snake    ] b = +-%.1f: turning radius %+.2f m / %+.2f m (+ = left)\n", bias,
                r_signed[0], r_signed[1]);
    EXPECT_GT(r_signed[0], 0.0) << "b > 0 turns left";
    EXPECT_LT(r_signed[1], 0.0) << "b < 0 turns right";
    radii.push_back(0.5 * (r_signed[0] - r_signed[1]));
  }
  // b = 0.5 and 1 both curl the body near its joint limits (tightest turn, about 0.6 m, within
  // noise of each other); from 1 on the radius grows with |b|.
  for (size_t k = 2; k < radii.size(); ++k) EXPECT_GT(radii[k], radii[k - 1]);
  EXPECT_LT(radii[0], radii[2]);
}

// Swing of the head link's yaw about its running mean over one gait period (0.68 s, 14 steps),
// max - min over 5 s of steady gait, averaged over a few seeds.
double HeadYawSwing(SnakeHeadCorrection correction) {
  SnakeScenarioConfig c = Open();
  c.gait.head_correction = correction;
  SnakeEnv env(c);
  double total = 0.0;
  constexpr int kSeeds = 3;
  for (int seed = 0; seed < kSeeds; ++seed) {
    env.Reset(static_cast<uint64_t>(seed));
    RunGait(env, 0.0, 100);
    std::vector<double> yaw;
    const double a[1] = {0.0};
    for (int k = 0; k < 114; ++k) {
      env.Step(a);
      yaw.push_back(Truth(env, "heading_rad"));
    }
    double lo = 1e9;
    double hi = -1e9;
    for (size_t k = 7; k + 7 < yaw.size(); ++k) {
      double mean = 0.0;
      for (size_t j = k - 7; j < k + 7; ++j) mean += yaw[j] / 14.0;
      lo = std::min(lo, yaw[k] - mean);
      hi = std::max(hi, yaw[k] - mean);
    }
    total += (hi - lo) * 180.0 / std::numbers::pi;
  }
  return total / kSeeds;
}

TEST(SnakeEnv, HeadCorrection) {
  const double none = HeadYawSwing(SnakeHeadCorrection::kNone);
  const double joint_mean = HeadYawSwing(SnakeHeadCorrection::kJointMean);
  const double body_mean = HeadYawSwing(SnakeHeadCorrection::kBodyMeanHeading);
  std::printf("[ snake    ] head yaw swing about its 1-period running mean: none %.1f deg, "
              "joint mean %.1f deg, body mean heading %.1f deg\n",
              none, joint_mean, body_mean);
  EXPECT_LT(body_mean, 0.5 * none);
}

TEST(SnakeEnv, SizesAndNames) {
  SnakeEnv direct(DefaultSnakeScenario("snake/train", SnakeControlMode::kDirect));
  SnakeEnv indirect(DefaultSnakeScenario("snake/train", SnakeControlMode::kIndirect));
  SnakeEnv plus(DefaultSnakeScenario("snake/eval", SnakeControlMode::kIndirectPlus));
  EXPECT_EQ(direct.ActionSize(), 8);
  EXPECT_EQ(indirect.ActionSize(), 1);
  EXPECT_EQ(plus.ActionSize(), 3);
  EXPECT_EQ(indirect.MaxSteps(), 1024);
  EXPECT_DOUBLE_EQ(indirect.ControlPeriod(), 0.05);
  EXPECT_EQ(indirect.Reading().proprioception.size(), 17U);
  EXPECT_EQ(indirect.Reading().image.type(), CV_8UC3);
  std::vector<std::string> names;
  for (const auto& entry : indirect.GroundTruth()) names.push_back(entry.first);
  std::vector<std::string> expected{"head_x_m",           "head_y_m",      "target_x_m",
                                    "target_y_m",         "distance_m",    "heading_rad",
                                    "target_bearing_rad", "head_speed_mps"};
  for (int k = 0; k < 9; ++k) {
    expected.push_back("link_" + std::to_string(k) + "_x_m");
    expected.push_back("link_" + std::to_string(k) + "_y_m");
  }
  EXPECT_EQ(names, expected);
  EXPECT_NEAR(Truth(indirect, "distance_m"), 6.0, 1e-3);
  EXPECT_NEAR(Truth(indirect, "target_bearing_rad"), 0.0, 1e-3);
  EXPECT_THROW(DefaultSnakeScenario("snake/nope"), core::UsageError);
  SnakeScenarioConfig bad = DefaultSnakeScenario("snake/train");
  bad.robot.links = 1;
  bad.camera.far_clip_m = -1.0;
  try {
    SnakeEnv env(bad);
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.Problems().size(), 2U);
  }
}

// Link centres in the ground truth: head first, link 0 at head_*, neighbours about one link
// length (0.35 m) apart, at reset in a row along -x and after a turning gait too.
TEST(SnakeEnv, GroundTruthHasLinkCentres) {
  SnakeEnv env(Open());
  const auto links = [&] {
    std::vector<Xy> p;
    for (int k = 0; k < 9; ++k) {
      const std::string prefix = "link_" + std::to_string(k);
      p.push_back({Truth(env, prefix + "_x_m"), Truth(env, prefix + "_y_m")});
    }
    EXPECT_THROW(Truth(env, "link_9_x_m"), std::out_of_range);
    return p;
  };
  const auto check = [&](const char* when, bool straight) {
    SCOPED_TRACE(when);
    const std::vector<Xy> p = links();
    EXPECT_DOUBLE_EQ(p[0].x, Truth(env, "head_x_m"));
    EXPECT_DOUBLE_EQ(p[0].y, Truth(env, "head_y_m"));
    for (size_t k = 1; k < p.size(); ++k) {
      const double gap = std::hypot(p[k].x - p[k - 1].x, p[k].y - p[k - 1].y);
      // The hinge sits at the middle of the shared face, 0.175 m from either centre, so the
      // centres are 0.35 cos(angle / 2) apart (1.5 cm for the hinges' slack under load, up to
      // 8 mm seen at the tail).
      const double angle = env.Reading().proprioception[k - 1];
      EXPECT_NEAR(gap, 0.35 * std::cos(angle / 2.0), 0.015) << "links " << k - 1 << " and " << k;
      if (straight) {
        EXPECT_NEAR(p[k].x, -0.35 * static_cast<double>(k), 1e-3);
        EXPECT_NEAR(p[k].y, 0.0, 1e-3);
      }
    }
  };
  check("at reset", true);
  RunGait(env, 1.0, 120);
  check("after 6 s of a turning gait", false);
  // The links moved with the head (not stuck at their reset places) and the body is bent: the
  // head-to-tail chord is shorter than the stretched 2.8 m.
  const std::vector<Xy> p = links();
  const double chord = std::hypot(p[8].x - p[0].x, p[8].y - p[0].y);
  std::printf("[ snake    ] after 6 s at b = 1: head (%.2f, %.2f), tail (%.2f, %.2f), chord "
              "%.2f m\n",
              p[0].x, p[0].y, p[8].x, p[8].y, chord);
  EXPECT_GT(std::hypot(p[8].x + 8 * 0.35, p[8].y), 1.0);
  EXPECT_GT(chord, 1.0);
  EXPECT_LT(chord, 8 * 0.35 - 0.05);
}

TEST(SnakeEnv, InvalidActionThrows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (auto mode : {SnakeControlMode::kDirect, SnakeControlMode::kIndirect,
                    SnakeControlMode::kIndirectPlus}) {
    SnakeEnv env(DefaultSnakeScenario("snake/train", mode));
    std::vector<double> a(static_cast<size_t>(env.ActionSize()), 0.0);
    std::vector<double> longer(a.size() + 1, 0.0);
    EXPECT_THROW(env.Step(longer), std::invalid_argument);
    EXPECT_THROW(env.Step(std::span<const double>()), std::invalid_argument);
    a.back() = nan;
    EXPECT_THROW(env.Step(a), std::invalid_argument);
    a.back() = inf;
    EXPECT_THROW(env.Step(a), std::invalid_argument);
    a.back() = 0.0;
    EXPECT_NO_THROW(env.Step(a));
    EXPECT_EQ(env.Reading().step, 1);  // the throwing calls did not step
  }
}

TEST(SnakeEnv, DirectModeClipsToJointLimits) {
  SnakeEnv env(Open(SnakeControlMode::kDirect));
  const double half_pi = std::numbers::pi / 2;
  std::vector<double> a{5.0, -5.0, 0.3, -0.3, 1.6, -1.6, 0.0, 100.0};
  for (int k = 0; k < 40; ++k) env.Step(a);
  const auto& p = env.Reading().proprioception;
  const double expected[8] = {half_pi, -half_pi, 0.3, -0.3, half_pi, -half_pi, 0.0, half_pi};
  for (int j = 0; j < 8; ++j) {
    EXPECT_DOUBLE_EQ(p[8 + j], expected[j]) << "target " << j;
    EXPECT_LE(std::abs(p[j]), half_pi + 0.05) << "joint " << j;  // held at the stop
  }
  EXPECT_NEAR(p[2], 0.3, 0.05);  // the servo reaches an in-range target
  EXPECT_NEAR(p[3], -0.3, 0.05);
}

TEST(SnakeEnv, IndirectPlusScalesAreClipped) {
  SnakeScenarioConfig c = Open(SnakeControlMode::kIndirectPlus);
  c.gait.head_correction = SnakeHeadCorrection::kNone;
  // The default gain: -30 units of action are -3 in scale, clipped to amplitude 0.
  SnakeEnv still(c);
  const double zero_amplitude[3] = {0.0, 0.0, -30.0};
  for (int k = 0; k < 20; ++k) still.Step(zero_amplitude);
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(still.Reading().proprioception[8 + j], 0.0, 1e-12);
  // -3 units are only -0.3 in scale: the gait still moves the joints.
  SnakeEnv damped(c);
  const double less_amplitude[3] = {0.0, 0.0, -3.0};
  for (int k = 0; k < 20; ++k) damped.Step(less_amplitude);
  double largest = 0.0;
  for (int j = 0; j < 8; ++j) {
    largest = std::max(largest, std::abs(damped.Reading().proprioception[8 + j]));
  }
  EXPECT_GT(largest, 0.02);
  c.gait.scale_action_gain = 1.0;  // one unit of action is one unit of scale
  SnakeEnv biased(c);
  const double far_bias[3] = {-50.0, 0.0, -1.0};  // b clipped to -10: offset -0.035 rad
  for (int k = 0; k < 20; ++k) biased.Step(far_bias);
  const double ramp = 1.0 - std::exp(-0.3 * 1.0);  // t = 1 s
  for (int j = 0; j < 8; ++j) {
    EXPECT_NEAR(biased.Reading().proprioception[8 + j], -0.035 * ramp, 1e-9);
  }
}

TEST(SnakeEnv, RewardIsDistanceDecrease) {
  SnakeScenarioConfig c = Open();
  c.track.start_x_m = 20.0;  // a still target ahead
  SnakeEnv env(c);
  double total = 0.0;
  const double a[1] = {0.0};
  for (int k = 0; k < 100; ++k) {
    const double hx = Truth(env, "head_x_m");
    const double hy = Truth(env, "head_y_m");
    const double tx = Truth(env, "target_x_m");
    const double ty = Truth(env, "target_y_m");
    const StepOutcome out = env.Step(a);
    const double expected = std::hypot(tx - hx, ty - hy) -
                            std::hypot(tx - Truth(env, "head_x_m"), ty - Truth(env, "head_y_m"));
    EXPECT_NEAR(out.reward, expected, 1e-12);
    EXPECT_EQ(Term(out, "distance_decrease"), out.reward);
    total += out.reward;
  }
  EXPECT_GT(total, 2.0);  // moving towards it
  c.track.start_x_m = -20.0;  // behind
  SnakeEnv away(c);
  total = 0.0;
  for (int k = 0; k < 100; ++k) total += away.Step(a).reward;
  EXPECT_LT(total, -2.0);
}

TEST(SnakeEnv, FailureBeyondFifteenMetres) {
  SnakeScenarioConfig c = DefaultSnakeScenario("snake/train");
  c.track.pace_m_per_step = 0.5;  // runs away
  SnakeEnv env(c);
  const double a[1] = {0.0};
  for (int k = 0; k < 100; ++k) {
    const StepOutcome out = env.Step(a);
    const double d = Truth(env, "distance_m");
    EXPECT_EQ(out.terminated, d > 15.0) << "step " << k;
    EXPECT_FALSE(out.truncated);
    EXPECT_FALSE(out.success);
    if (out.terminated) {
      EXPECT_LT(d, 15.6);
      return;
    }
  }
  FAIL() << "never failed";
}

TEST(SnakeEnv, SuccessAtStepLimitOrFinish) {
  SnakeScenarioConfig c = DefaultSnakeScenario("snake/train");
  c.episode.max_steps = 30;
  SnakeEnv env(c);
  const double a[1] = {0.0};
  for (int k = 1; k <= 30; ++k) {
    const StepOutcome out = env.Step(a);
    EXPECT_EQ(out.truncated, k == 30);
    EXPECT_EQ(out.success, k == 30);
    EXPECT_FALSE(out.terminated);
  }
  // The evaluation track ends once the target passes x = -8 (a fast target, no failure).
  SnakeScenarioConfig e = DefaultSnakeScenario("snake/eval");
  e.track.pace_m_per_step = 2.0;
  e.episode.failure_distance_m = 1e9;
  SnakeEnv eval(e);
  int steps = 0;
  StepOutcome out;
  while (!out.terminated && steps < 100) {
    out = eval.Step(a);
    ++steps;
  }
  EXPECT_TRUE(out.terminated);
  EXPECT_TRUE(out.success);
  EXPECT_LT(Truth(eval, "target_x_m"), -8.0);
}

TEST(SnakeEnv, ResetIsDeterministicPerSeed) {
  SnakeEnv env(DefaultSnakeScenario("snake/train"));
  auto run = [&](uint64_t seed) {
    env.Reset(seed);
    const double a[1] = {0.5};
    for (int k = 0; k < 300; ++k) env.Step(a);
    return std::vector<double>{Truth(env, "head_x_m"), Truth(env, "head_y_m"),
                               Truth(env, "target_x_m"), Truth(env, "target_y_m")};
  };
  const auto first = run(5);
  EXPECT_EQ(run(5), first);
  EXPECT_NE(run(6), first);  // another track and solver order
  EXPECT_EQ(env.Reading().step, 300);
}

}  // namespace
}  // namespace pursuit::sim
