#include "pursuit/robots/mobile/mobile_robot.hpp"

#include <cmath>
#include <numbers>

#include <opencv2/imgcodecs.hpp>

#include "mobile_video.hpp"
#include "pursuit/core/base64.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/eval/plot.hpp"
#include "pursuit/robots/mobile/mobile_controllers.hpp"
#include "pursuit/robots/mobile/mobile_env.hpp"
#include "pursuit/robots/mobile/mobile_features.hpp"
#include "pursuit/robots/mobile/mobile_metrics.hpp"
#include "pursuit/robots/mobile/mobile_observation.hpp"
#include "pursuit/robots/mobile/mobile_reward_views.hpp"
#include "pursuit/robots/mobile/mobile_scenario.hpp"

namespace pursuit::robots::mobile {

namespace {

const std::vector<std::string> kBaselines{"hardwired", "hardwired-wander", "hardwired-servo"};

class MobileEvaluation final : public Evaluation {
 public:
  MobileEvaluation(int repeats, double dt) : per_repeat_(static_cast<size_t>(repeats)), dt_(dt) {}
  void AddEpisode(int repeat, const coord::CompletedEpisode& episode) override {
    per_repeat_.at(static_cast<size_t>(repeat))
        .push_back(eval::MobileResultOf(episode, dt_));
  }
  void AddFailed(int repeat) override {
    per_repeat_.at(static_cast<size_t>(repeat)).push_back(eval::MobileEpisodeResult{});
  }
  nlohmann::json Summary() const override { return eval::SummariseMobile(per_repeat_); }

 private:
  std::vector<std::vector<eval::MobileEpisodeResult>> per_repeat_;
  double dt_;
};

class MobileExtractor final : public FeatureExtractor {
 public:
  MobileExtractor() : extractor_(perception::MobileFeatureConfig{}) {}
  void Reset() override { extractor_.Reset(); }
  bool Process(const cv::Mat& image, std::span<const double> p, Features& out,
               std::string& error) override {
    if (image.type() != CV_8UC3) {
      error = "mobile frames are bgr8";
      return false;
    }
    if (p.size() != 4) {
      error = "expected 4 proprioception values (t, r, ts, rs), got " + std::to_string(p.size());
      return false;
    }
    perception::MobileFeatures f = extractor_.Process(image, p);
    out.values = std::move(f.values);
    out.visible = f.tracking;
    return true;
  }

 private:
  perception::MobileFeatureExtractor extractor_;
};

class MobileScenario final : public Scenario {
 public:
  explicit MobileScenario(sim::MobileScenarioConfig config)
      : config_(std::move(config)), outlines_(sim::MobileEnv(config_).Outlines()) {}
  const std::string& Name() const override { return config_.name; }
  std::unique_ptr<sim::Env> MakeEnv() const override {
    return std::make_unique<sim::MobileEnv>(config_);
  }
  ObservationSpec Observation() const override {
    return {learn::kMobileObservationSize, learn::MobileObservationNames()};
  }
  ActionSpec Action() const override {
    return {{-1.0, -1.0}, {1.0, 1.0}, {"translation_of_max", "rotation_of_max"}};
  }
  double ControlPeriodS() const override { return 1.0 / config_.control_hz; }
  learn::RewardViews RewardViews() const override { return MobileRewardViews(config_.reward); }
  std::unique_ptr<learn::Policy> MakeBaseline(const std::string& name) const override {
    learn::MobileControllerConfig c;
    c.max_translation_mps = config_.drive.max_translation_mps;
    c.max_rotation_radps = config_.drive.max_rotation_radps;
    c.control_period_s = ControlPeriodS();
    c.camera = config_.camera;
    c.goal_row_frac = config_.goal_row_frac;
    if (name == "hardwired") return learn::MakeHardwired(c);
    if (name == "hardwired-wander") return learn::MakeHardwiredWander(c);
    if (name == "hardwired-servo") return learn::MakeHardwiredServo(c);
    throw core::UsageError("policy " + name + " is not a mobile baseline (known: " +
                           core::JoinNames(kBaselines) + ")");
  }
  std::unique_ptr<Evaluation> MakeEvaluation(int repeats) const override {
    return std::make_unique<MobileEvaluation>(repeats, ControlPeriodS());
  }
  std::vector<std::string> EpisodeFigureNames() const override {
    return {"minutes", "distance_per_min", "vetoes_per_min", "collisions_per_min", "smoothness",
            "success"};
  }
  std::vector<double> EpisodeFigures(const coord::CompletedEpisode& episode) const override {
    const eval::MobileEpisodeResult r = eval::MobileResultOf(episode, ControlPeriodS());
    const double per_min = r.minutes > 0.0 ? 1.0 / r.minutes : 0.0;
    return {r.minutes,         r.distance_m * per_min, r.vetoes * per_min,
            r.collisions * per_min, r.smoothness,     r.success ? 1.0 : 0.0};
  }
  bool RecordsImages() const override { return true; }
  nlohmann::json Trace(const coord::CompletedEpisode& episode,
                       const std::map<uint32_t, cv::Mat>& images) const override {
    nlohmann::json x = nlohmann::json::array(), y = nlohmann::json::array();
    nlohmann::json vetoes = nlohmann::json::array(), collisions = nlohmann::json::array();
    for (size_t t = 0; t < episode.rewards.size(); ++t) {
      const auto& gt = episode.rewards[t].ground_truth;
      x.push_back(coord::Lookup(gt, "x_m", 0.0));
      y.push_back(coord::Lookup(gt, "y_m", 0.0));
      if (coord::Lookup(gt, "vetoed", 0.0) > 0.5) vetoes.push_back(t);
      if (coord::Lookup(gt, "collided", 0.0) > 0.5) collisions.push_back(t);
    }
    nlohmann::json outlines = nlohmann::json::array();
    for (const auto& o : outlines_) outlines.push_back({{"kind", o.kind}, {"values", o.values}});
    // The camera frames by step, from the first (after the reset), as PNG.
    nlohmann::json pngs = nlohmann::json::array();
    for (uint32_t t = 0; t <= episode.rewards.size(); ++t) {
      const auto image = images.find(t);
      if (image == images.end()) {
        pngs.push_back(nullptr);
        continue;
      }
      std::vector<uint8_t> png;
      cv::imencode(".png", image->second, png);
      pngs.push_back(core::Base64Encode(png));
    }
    return {{"x_m", x}, {"y_m", y}, {"vetoes", vetoes}, {"collisions", collisions},
            {"outlines", outlines}, {"camera_png_base64", pngs},
            {"control_hz", config_.control_hz}};
  }

 private:
  sim::MobileScenarioConfig config_;
  std::vector<sim::MobileEnv::Outline> outlines_;
};

// The path (like the seed's Fig. 5) over the office's walls, pillars, pot and objects.
std::vector<std::string> WritePathPlot(const std::string& prefix, const std::string& title,
                                       const nlohmann::json& trace) {
  std::vector<eval::Series> series;
  const cv::Scalar grey(120, 120, 120), dark(40, 40, 40), pot(40, 90, 160), object(30, 140, 240);
  for (const auto& o : trace.value("outlines", nlohmann::json::array())) {
    const std::string kind = o.value("kind", "");
    const std::vector<double> v = o.value("values", std::vector<double>{});
    eval::Series s;
    if (kind == "wall" && v.size() == 4) {
      s.x = {v[0], v[2], v[2], v[0], v[0]};
      s.y = {v[1], v[1], v[3], v[3], v[1]};
      s.color = grey;
    } else if (v.size() == 3) {
      for (int k = 0; k <= 24; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 24;
        s.x.push_back(v[0] + v[2] * std::cos(a));
        s.y.push_back(v[1] + v[2] * std::sin(a));
      }
      s.color = kind == "pot" ? pot : kind == "object" ? object : dark;
    } else {
      continue;
    }
    series.push_back(std::move(s));
  }
  eval::Series path;
  path.name = "path";
  path.x = trace.value("x_m", std::vector<double>{});
  path.y = trace.value("y_m", std::vector<double>{});
  path.color = cv::Scalar(200, 60, 20);
  series.push_back(path);
  eval::Series vetoes;
  vetoes.name = "vetoes";
  vetoes.color = cv::Scalar(0, 0, 220);
  for (const auto& t : trace.value("vetoes", nlohmann::json::array())) {
    const size_t i = t.get<size_t>();
    if (i < path.x.size()) {
      // A short cross at each veto.
      for (const auto& [dx, dy] : {std::pair{-0.08, 0.0}, {0.08, 0.0}, {0.0, 0.0}, {0.0, -0.08},
                                   {0.0, 0.08}, {0.0, 0.0}}) {
        vetoes.x.push_back(path.x[i] + dx);
        vetoes.y.push_back(path.y[i] + dy);
      }
    }
  }
  if (!vetoes.x.empty()) series.push_back(vetoes);
  eval::PlotSpec spec;
  spec.title = title + ": path";
  spec.x_label = "x (m)";
  spec.y_label = "y (m)";
  spec.width = 900;
  spec.height = 720;
  const std::string path_png = prefix + "path.png";
  eval::WritePlotPng(path_png, spec, series);
  std::vector<std::string> written{path_png};
  std::vector<cv::Mat> frames;
  for (const auto& png : trace.value("camera_png_base64", nlohmann::json::array())) {
    frames.push_back(png.is_string() ? cv::imdecode(core::Base64Decode(png.get<std::string>()),
                                                    cv::IMREAD_COLOR)
                                     : cv::Mat());
  }
  const std::string video = prefix + "camera.avi";
  if (WriteCameraVideo(video, frames, trace.value("control_hz", 10.0)) > 0) {
    written.push_back(video);
  }
  return written;
}

class MobileRobot final : public Robot {
 public:
  std::string Name() const override { return "mobile"; }
  std::vector<std::string> Scenarios() const override { return KnownMobileScenarios(); }
  std::vector<std::string> Baselines() const override { return kBaselines; }
  void CheckOverrides(const std::string& scenario, const core::ConfigNode& node) const override {
    sim::MobileScenarioConfig config = DefaultMobileScenario(scenario);
    ApplyMobileScenario(node, config);
  }
  std::unique_ptr<Scenario> Build(const std::string& scenario, const std::string& overrides_yaml,
                                  const std::string& origin) const override {
    return std::make_unique<MobileScenario>(
        BuildMobileScenario(scenario, overrides_yaml, origin));
  }
  std::unique_ptr<FeatureExtractor> MakeFeatureExtractor(
      const PerceptionOptions& /*options*/) const override {
    return std::make_unique<MobileExtractor>();
  }
  std::vector<std::string> TableColumns() const override {
    return {"success_mean",       "success_std",    "distance_per_min", "collisions_per_min",
            "vetoes_per_min",     "smoothness",     "time_to_goal_s",   "reached_per_min"};
  }
  std::vector<std::string> WriteTraceFiles(const std::string& prefix, const std::string& title,
                                           const nlohmann::json& trace) const override {
    return WritePathPlot(prefix, title, trace);
  }
};

}  // namespace

std::unique_ptr<Robot> MakeMobileRobot() { return std::make_unique<MobileRobot>(); }

}  // namespace pursuit::robots::mobile
