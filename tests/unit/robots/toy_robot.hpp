#pragma once
// A toy robot registered from the test tree, to show that a robot is one package and one
// registration: a point mass on a line (scenario toy/reach) reaching a target it sees in a
// 32 x 1 grey "camera" image, with a proportional-derivative baseline toy-pd. Header-only so
// that the unit tests (in-process episodes) and the integration test (through the services)
// share it.

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/robot.hpp"

namespace pursuit::testing {

inline constexpr int kToyPixels = 32;
inline constexpr double kToyPixelsPerMetre = 10.0;
inline constexpr int kToySteps = 40;

// x'' = a (a clipped to [-2, 2] m/s^2), 0.1 s steps; the camera rides on the mass and sees the
// target's offset as a bright pixel; reward -(target - x)^2; success within 5 cm at the end.
class ToyEnv final : public sim::Env {
 public:
  void Reset(uint64_t seed) override {
    std::mt19937_64 rng(seed);
    target_ = std::uniform_real_distribution<double>(-0.8, 0.8)(rng);
    x_ = 0.0;
    v_ = 0.0;
    reading_.step = 0;
    reading_.time_s = 0.0;
    Render();
  }
  sim::StepOutcome Step(std::span<const double> action) override {
    if (action.size() != 1 || !std::isfinite(action[0])) {
      throw std::invalid_argument("toy: one finite action");
    }
    const double a = std::clamp(action[0], -2.0, 2.0);
    v_ += a * kDt;
    x_ += v_ * kDt;
    ++reading_.step;
    reading_.time_s += kDt;
    Render();
    sim::StepOutcome out;
    out.reward = -(target_ - x_) * (target_ - x_);
    out.terms = {{"error", out.reward}};
    out.truncated = reading_.step >= kToySteps;
    out.success = out.truncated && std::abs(target_ - x_) < 0.05;
    return out;
  }
  const sim::SensorReading& Reading() const override { return reading_; }
  sim::NamedValues GroundTruth() const override { return {{"error_m", target_ - x_}}; }
  int ActionSize() const override { return 1; }
  int MaxSteps() const override { return kToySteps; }
  double ControlPeriod() const override { return kDt; }

 private:
  static constexpr double kDt = 0.1;
  void Render() {
    reading_.image = cv::Mat::zeros(1, kToyPixels, CV_8UC1);
    const int col = kToyPixels / 2 + static_cast<int>(std::lround((target_ - x_) * kToyPixelsPerMetre));
    if (col >= 0 && col < kToyPixels) reading_.image.at<uint8_t>(0, col) = 255;
    reading_.proprioception = {x_, v_};
  }
  double target_ = 0.0;
  double x_ = 0.0;
  double v_ = 0.0;
  sim::SensorReading reading_;
};

// Observation [error_m, v]: the bright pixel's offset from the image centre, and the velocity.
class ToyExtractor final : public robots::FeatureExtractor {
 public:
  void Reset() override {}
  bool Process(const cv::Mat& image, std::span<const double> p, robots::Features& out,
               std::string& error) override {
    if (image.type() != CV_8UC1 || image.cols != kToyPixels || p.size() != 2) {
      error = "toy frames are 32 x 1 mono8 with 2 proprioception values";
      return false;
    }
    cv::Point best;
    double peak = 0.0;
    cv::minMaxLoc(image, nullptr, &peak, nullptr, &best);
    out.visible = peak > 128;
    const double offset = out.visible ? (best.x - kToyPixels / 2) / kToyPixelsPerMetre : 0.0;
    out.values = {static_cast<float>(offset), static_cast<float>(p[1])};
    return true;
  }
};

// a = 4 error - 3 v: critically damped enough to settle within the episode's 4 s.
class ToyPd final : public learn::Policy {
 public:
  std::string Name() const override { return "toy-pd"; }
  int ObservationSize() const override { return 2; }
  int ActionSize() const override { return 1; }
  learn::Matrix Act(const learn::Matrix& o) override {
    learn::Matrix a(o.rows(), 1);
    for (Eigen::Index i = 0; i < o.rows(); ++i) a(i, 0) = 4.0 * o(i, 0) - 3.0 * o(i, 1);
    return a;
  }
};

class ToyEvaluation final : public robots::Evaluation {
 public:
  explicit ToyEvaluation(int repeats) : success_(static_cast<size_t>(repeats)) {}
  void AddEpisode(int repeat, const coord::CompletedEpisode& e) override {
    success_.at(static_cast<size_t>(repeat)).push_back(e.success ? 1.0 : 0.0);
  }
  void AddFailed(int repeat) override { success_.at(static_cast<size_t>(repeat)).push_back(0.0); }
  nlohmann::json Summary() const override {
    double sum = 0.0;
    int n = 0;
    for (const auto& r : success_) {
      for (double s : r) {
        sum += s;
        ++n;
      }
    }
    return {{"success_mean", n > 0 ? sum / n : 0.0}, {"episodes", n}};
  }

 private:
  std::vector<std::vector<double>> success_;
};

class ToyScenario final : public robots::Scenario {
 public:
  const std::string& Name() const override { return name_; }
  std::unique_ptr<sim::Env> MakeEnv() const override { return std::make_unique<ToyEnv>(); }
  robots::ObservationSpec Observation() const override { return {2, {"error_m", "v_mps"}}; }
  robots::ActionSpec Action() const override { return {{-2.0}, {2.0}, {"a_mps2"}}; }
  double ControlPeriodS() const override { return 0.1; }
  std::unique_ptr<learn::Policy> MakeBaseline(const std::string& name) const override {
    if (name != "toy-pd") throw core::UsageError("toy: no baseline " + name);
    return std::make_unique<ToyPd>();
  }
  std::unique_ptr<robots::Evaluation> MakeEvaluation(int repeats) const override {
    return std::make_unique<ToyEvaluation>(repeats);
  }
  nlohmann::json Trace(const coord::CompletedEpisode& e,
                       const std::map<uint32_t, cv::Mat>&) const override {
    return {{"steps", e.transitions.size()}};
  }

 private:
  std::string name_ = "toy/reach";
};

class ToyRobot final : public robots::Robot {
 public:
  std::string Name() const override { return "toy"; }
  std::vector<std::string> Scenarios() const override { return {"toy/reach"}; }
  std::vector<std::string> Baselines() const override { return {"toy-pd"}; }
  void CheckOverrides(const std::string&, const core::ConfigNode& node) const override {
    node.RejectUnknownKeys({});
  }
  std::unique_ptr<robots::Scenario> Build(const std::string& scenario, const std::string& yaml,
                                          const std::string& origin) const override {
    const auto node = core::ConfigNode::LoadString(yaml, origin);
    CheckOverrides(scenario, node);
    node.Problems().ThrowIfAny();
    return std::make_unique<ToyScenario>();
  }
  std::unique_ptr<robots::FeatureExtractor> MakeFeatureExtractor(
      const robots::PerceptionOptions&) const override {
    return std::make_unique<ToyExtractor>();
  }
  std::vector<std::string> TableColumns() const override { return {"success_mean", "episodes"}; }
  std::vector<std::string> WriteTraceFiles(const std::string&, const std::string&,
                                           const nlohmann::json&) const override {
    return {};
  }
};

}  // namespace pursuit::testing
