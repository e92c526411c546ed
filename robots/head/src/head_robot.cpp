#include "pursuit/robots/head/head_robot.hpp"

#include <cmath>

#include "head_plots.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/robots/head/head_metrics.hpp"
#include "pursuit/robots/head/summary.hpp"
#include "pursuit/robots/head/head_controllers.hpp"
#include "pursuit/robots/head/head_features.hpp"
#include "pursuit/robots/head/head_probe.hpp"
#include "pursuit/robots/head/head_scenario.hpp"
#include "pursuit/robots/head/head_trace.hpp"
#include "pursuit/robots/head/head_env.hpp"

namespace pursuit::robots::head {

namespace {

const std::vector<std::string> kBaselines{"proportional", "tpm"};

class HeadEvaluation final : public Evaluation {
 public:
  HeadEvaluation(int repeats, double dt) : per_repeat_(static_cast<size_t>(repeats)), dt_(dt) {}
  void AddEpisode(int repeat, const coord::CompletedEpisode& episode) override {
    per_repeat_.at(static_cast<size_t>(repeat))
        .push_back(eval::ComputeHeadMetrics(MakeHeadTrace(episode, dt_)));
  }
  void AddFailed(int repeat) override {
    per_repeat_.at(static_cast<size_t>(repeat)).push_back(eval::HeadMetrics{});
  }
  nlohmann::json Summary() const override { return eval::ToJson(eval::SummariseHead(per_repeat_)); }

 private:
  std::vector<std::vector<eval::HeadMetrics>> per_repeat_;
  double dt_;
};

// One template tracker per env: x_px and dx_pxps come from following the target across frames.
class HeadExtractor final : public FeatureExtractor {
 public:
  explicit HeadExtractor(const perception::HeadFeatureConfig& config) : extractor_(config) {}
  void Reset() override { extractor_.Reset(); }
  bool Process(const cv::Mat& image, std::span<const double> p, Features& out,
               std::string& error) override {
    if (image.type() != CV_8UC1) {
      error = "head frames are mono8";
      return false;
    }
    if (p.size() != 2) {
      error = "expected 2 proprioception values (joint angle, velocity), got " +
              std::to_string(p.size());
      return false;
    }
    const perception::HeadFeatures f = extractor_.Process(image);
    out.visible = f.visible;
    out.values = {static_cast<float>(p[0]), static_cast<float>(p[1]),
                  static_cast<float>(f.x_px), static_cast<float>(f.dx_pxps),
                  f.visible ? 1.0F : 0.0F};
    return true;
  }

 private:
  perception::HeadFeatureExtractor extractor_;
};

class HeadScenario final : public Scenario {
 public:
  explicit HeadScenario(sim::HeadScenarioConfig config) : config_(std::move(config)) {}
  const std::string& Name() const override { return config_.name; }
  const sim::HeadScenarioConfig& Config() const { return config_; }
  std::unique_ptr<sim::Env> MakeEnv() const override {
    return std::make_unique<sim::HeadEnv>(config_);
  }
  ObservationSpec Observation() const override {
    return {learn::kHeadObservationSize, {"theta_rad", "theta_dot_radps", "x_px", "dx_pxps",
                                          "visible"}};
  }
  ActionSpec Action() const override {
    return {{-config_.joint.max_velocity}, {config_.joint.max_velocity}, {"joint_velocity_radps"}};
  }
  double ControlPeriodS() const override { return 1.0 / config_.control_hz; }
  std::unique_ptr<learn::Policy> MakeBaseline(const std::string& name) const override {
    return MakeHeadBaseline(name, config_);
  }
  std::unique_ptr<Evaluation> MakeEvaluation(int repeats) const override {
    return std::make_unique<HeadEvaluation>(repeats, ControlPeriodS());
  }
  nlohmann::json Trace(const coord::CompletedEpisode& episode,
                       const std::map<uint32_t, cv::Mat>& /*images*/) const override {
    return TraceToJson(MakeHeadTrace(episode, ControlPeriodS()));
  }
  // The first point that pursues the swinging target with lag within one control period (seed
  // 000's "pursues with no lag"; null if none did). Pursuing means every evaluation episode kept
  // the target tracked (success 1): a camera that hardly moves has no meaningful lag (the
  // estimate of a still camera is 0). A static target has no lag to report.
  void DescribeEvalCurve(nlohmann::json& curve) const override {
    if (config_.target != sim::HeadTargetKind::kSwing) return;
    const double period = ControlPeriodS();
    curve["control_period_s"] = period;
    curve["first_lag_within_one_period"] = nullptr;
    for (const auto& p : curve["points"]) {
      if (!p.contains("result")) continue;
      const auto lag = p["result"].value("lag_s", nlohmann::json());
      const auto success = p["result"].value("success_mean", nlohmann::json());
      if (lag.is_number() && lag.get<double>() <= period && success.is_number() &&
          success.get<double>() >= 1.0) {
        curve["first_lag_within_one_period"] = {
            {"episodes", p["episodes"]}, {"env_steps", p["env_steps"]}, {"train_s", p["train_s"]}};
        break;
      }
    }
  }

 private:
  sim::HeadScenarioConfig config_;
};

class HeadRobot final : public Robot {
 public:
  std::string Name() const override { return "head"; }
  std::vector<std::string> Scenarios() const override { return sim::KnownHeadScenarios(); }
  std::vector<std::string> Baselines() const override { return kBaselines; }
  void CheckOverrides(const std::string& scenario, const core::ConfigNode& node) const override {
    sim::HeadScenarioConfig config = sim::DefaultHeadScenario(scenario);
    ApplyHeadScenario(node, config);
  }
  std::unique_ptr<Scenario> Build(const std::string& scenario, const std::string& overrides_yaml,
                                  const std::string& origin) const override {
    return std::make_unique<HeadScenario>(BuildHeadScenario(scenario, overrides_yaml, origin));
  }
  std::unique_ptr<FeatureExtractor> MakeFeatureExtractor(
      const PerceptionOptions& options) const override {
    perception::HeadFeatureConfig config;
    config.tracker = options.tracker;
    return std::make_unique<HeadExtractor>(config);
  }
  std::vector<std::string> TableColumns() const override {
    return {"success_mean",       "success_std",       "position_bias_px", "position_std_px",
            "velocity_bias_pxps", "velocity_std_pxps", "lag_s",            "settle_s",
            "overshoot_px"};
  }
  std::vector<std::string> WriteTraceFiles(const std::string& prefix, const std::string& title,
                                           const nlohmann::json& trace) const override {
    return WriteHeadTracePlots(prefix, title, TraceFromJson(trace));
  }
  std::vector<std::string> Probes() const override { return KnownProbes(); }
  std::string ProbeScenario() const override { return "head/swing"; }
  nlohmann::json RunProbe(learn::Policy& policy, const std::string& probe,
                          const Scenario& scenario) const override {
    const auto* head = dynamic_cast<const HeadScenario*>(&scenario);
    if (head == nullptr) {
      throw core::UsageError("probe " + probe + " runs on head scenarios, not " + scenario.Name());
    }
    return RunHeadProbe(policy, probe, head->Config());
  }
};

}  // namespace

std::unique_ptr<Robot> MakeHeadRobot() { return std::make_unique<HeadRobot>(); }

std::unique_ptr<learn::Policy> MakeHeadBaseline(const std::string& name,
                                                const sim::HeadScenarioConfig& scenario) {
  if (name == "tpm") {
    learn::TpmConfig config;
    config.head = HeadCalibration(scenario);
    return std::make_unique<learn::TpmController>(config);
  }
  if (name == "proportional") {
    learn::ProportionalConfig config;
    config.head = HeadCalibration(scenario);
    return std::make_unique<learn::ProportionalController>(config);
  }
  throw core::UsageError("policy " + name + " is not a head baseline (known: " +
                         core::JoinNames(kBaselines) + ")");
}

}  // namespace pursuit::robots::head
