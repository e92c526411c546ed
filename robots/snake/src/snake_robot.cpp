#include "pursuit/robots/snake/snake_robot.hpp"

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/snake/snake_metrics.hpp"
#include "pursuit/robots/snake/snake_controllers.hpp"
#include "pursuit/robots/snake/snake_features.hpp"
#include "pursuit/robots/snake/snake_scenario.hpp"
#include "pursuit/robots/snake/snake_trace.hpp"
#include "pursuit/robots/snake/snake_env.hpp"

namespace pursuit::robots::snake {

namespace {

constexpr double kVideoFps = 20.0;  // one frame per 50 ms control step

class SnakeEvaluation final : public Evaluation {
 public:
  explicit SnakeEvaluation(int repeats) : per_repeat_(static_cast<size_t>(repeats)) {}
  void AddEpisode(int repeat, const coord::CompletedEpisode& episode) override {
    per_repeat_.at(static_cast<size_t>(repeat)).push_back(SnakeResultOf(episode));
  }
  void AddFailed(int repeat) override {
    per_repeat_.at(static_cast<size_t>(repeat)).push_back(eval::SnakeEpisodeResult{});
  }
  nlohmann::json Summary() const override {
    return eval::ToJson(eval::SummariseSnake(per_repeat_));
  }

 private:
  std::vector<std::vector<eval::SnakeEpisodeResult>> per_repeat_;
};

// gait-steer in indirect-plus mode: its bias, with the nominal gait's frequency and amplitude
// (offsets 0), so that the baseline acts in both indirect modes.
class NominalGaitPadding final : public learn::Policy {
 public:
  NominalGaitPadding(std::unique_ptr<learn::Policy> steer, int action_size)
      : steer_(std::move(steer)), action_size_(action_size) {}
  std::string Name() const override { return steer_->Name(); }
  int ObservationSize() const override { return steer_->ObservationSize(); }
  int ActionSize() const override { return action_size_; }
  learn::Matrix Act(const learn::Matrix& observations) override {
    const learn::Matrix bias = steer_->Act(observations);
    learn::Matrix out = learn::Matrix::Zero(bias.rows(), action_size_);
    out.leftCols(bias.cols()) = bias;
    return out;
  }

 private:
  std::unique_ptr<learn::Policy> steer_;
  int action_size_;
};

// Stateless: each frame's observation depends on that frame only.
class SnakeExtractor final : public FeatureExtractor {
 public:
  void Reset() override {}
  bool Process(const cv::Mat& image, std::span<const double> p, Features& out,
               std::string& error) override {
    if (image.type() != CV_8UC3) {
      error = "snake frames are bgr8";
      return false;
    }
    if (p.size() != 17) {
      error = "expected 17 proprioception values (8 joint angles, 8 joint targets, head speed), "
              "got " + std::to_string(p.size());
      return false;
    }
    out.values = perception::SnakeObservation(image, p, config_);
    out.visible = false;
    for (int i = 0; i < image.cols; ++i) {
      out.visible = out.visible || out.values[static_cast<size_t>(i)] > 0;
    }
    return true;
  }

 private:
  perception::SnakeFeatureConfig config_;
};

class SnakeScenario final : public Scenario {
 public:
  explicit SnakeScenario(sim::SnakeScenarioConfig config) : config_(std::move(config)) {}
  const std::string& Name() const override { return config_.name; }
  std::unique_ptr<sim::Env> MakeEnv() const override {
    return std::make_unique<sim::SnakeEnv>(config_);
  }
  ObservationSpec Observation() const override { return {learn::kSnakeObservationSize, {}}; }
  ActionSpec Action() const override {
    const ActionBounds bounds = SnakeActionBounds(config_);
    ActionSpec spec{bounds.low, bounds.high, {}};
    if (config_.mode == sim::SnakeControlMode::kDirect) {
      for (int i = 0; i < spec.Size(); ++i) spec.names.push_back("joint_" + std::to_string(i));
    } else {
      spec.names = {"bias"};
      if (config_.mode == sim::SnakeControlMode::kIndirectPlus) {
        spec.names.push_back("frequency_scale");
        spec.names.push_back("amplitude_scale");
      }
    }
    return spec;
  }
  double ControlPeriodS() const override {
    return config_.robot.physics_dt_s * config_.robot.physics_substeps;
  }
  std::unique_ptr<learn::Policy> MakeBaseline(const std::string& name) const override {
    if (name != "gait-steer") {
      throw core::UsageError("policy " + name + " is not a snake baseline (known: gait-steer)");
    }
    if (config_.mode == sim::SnakeControlMode::kDirect) {
      throw core::UsageError("policy gait-steer steers the gait's bias and cannot act in "
                             "scenario " + config_.name + ", whose mode is direct (it acts in "
                             "modes indirect and indirect-plus: set scenarios." + config_.name +
                             ".mode)");
    }
    learn::SnakeControllerConfig c;
    c.image_width = config_.camera.width;
    c.hfov_deg = config_.camera.hfov_deg;
    c.module_length_m = config_.gait.module_length_m;
    c.bias_min_radius_m = config_.gait.bias_min_radius_m;
    c.max_bias = config_.gait.max_bias;
    auto steer = std::make_unique<learn::GaitSteerController>(c);
    if (config_.mode == sim::SnakeControlMode::kIndirect) return steer;
    return std::make_unique<NominalGaitPadding>(std::move(steer), Action().Size());
  }
  std::unique_ptr<Evaluation> MakeEvaluation(int repeats) const override {
    return std::make_unique<SnakeEvaluation>(repeats);
  }
  nlohmann::json Trace(const coord::CompletedEpisode& episode,
                       const std::map<uint32_t, cv::Mat>& images) const override {
    return SnakeTraceToJson(episode, images);
  }
  bool RecordsImages() const override { return true; }

 private:
  sim::SnakeScenarioConfig config_;
};

class SnakeRobot final : public Robot {
 public:
  std::string Name() const override { return "snake"; }
  std::vector<std::string> Scenarios() const override { return sim::KnownSnakeScenarios(); }
  std::vector<std::string> Baselines() const override { return {"gait-steer"}; }
  void CheckOverrides(const std::string& /*scenario*/,
                      const core::ConfigNode& node) const override {
    sim::SnakeScenarioConfig config;
    ApplySnakeScenario(node, config);
  }
  std::unique_ptr<Scenario> Build(const std::string& scenario, const std::string& overrides_yaml,
                                  const std::string& origin) const override {
    return std::make_unique<SnakeScenario>(BuildSnakeScenario(scenario, overrides_yaml, origin));
  }
  std::unique_ptr<FeatureExtractor> MakeFeatureExtractor(
      const PerceptionOptions& /*options*/) const override {
    return std::make_unique<SnakeExtractor>();
  }
  std::vector<std::string> TableColumns() const override {
    return {"success_mean", "success_std", "episodes", "repeats", "mean_episode_length",
            "mean_return"};
  }
  std::vector<std::string> WriteTraceFiles(const std::string& prefix, const std::string& title,
                                           const nlohmann::json& trace) const override {
    return WriteSnakeTraceFiles(prefix, title, SnakeTraceFromJson(trace), kVideoFps);
  }
};

}  // namespace

std::unique_ptr<Robot> MakeSnakeRobot() { return std::make_unique<SnakeRobot>(); }

}  // namespace pursuit::robots::snake
