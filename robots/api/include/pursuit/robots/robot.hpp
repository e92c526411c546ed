#pragma once
// What a robot package gives the rest of Pursuit. Services, the coordinator and the CLI reach a
// robot only through these interfaces and the registry (registry.hpp), never by its name:
//
//   Robot             one per package ("head", "snake"): its scenario names, the YAML schema of
//                     their overrides, its hand-coded baselines, probes and table columns;
//   Scenario          one scenario with its overrides applied: the Env factory, observation and
//                     action spec, the baselines that can act in it, the evaluation of its
//                     episodes and the plots of a traced episode;
//   FeatureExtractor  perception for one env: camera image + proprioception -> observation;
//   Evaluation        per-episode results of an evaluation request -> the summary of the seeds.
//
// A robot depends on libs/* only (no DDS): everything here is testable in-process.

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pursuit/coord/transition_assembler.hpp"
#include "pursuit/core/config_node.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/reward_view.hpp"
#include "pursuit/perception/template_tracker.hpp"
#include "pursuit/sim/env.hpp"

namespace pursuit::robots {

// Sizes, bounds and names of what a policy sees and does in a scenario.
struct ObservationSpec {
  int size = 0;
  std::vector<std::string> names;  // one per value (may be empty for long one-hot rows)
};
struct ActionSpec {
  std::vector<double> low;   // the env clips to [low, high]
  std::vector<double> high;
  std::vector<std::string> names;
  int Size() const { return static_cast<int>(low.size()); }
};

// Results of one evaluation request, episode by episode, per repeat.
class Evaluation {
 public:
  virtual ~Evaluation() = default;
  virtual void AddEpisode(int repeat, const coord::CompletedEpisode& episode) = 0;
  // An episode that ended with an error status: counts as unsuccessful.
  virtual void AddFailed(int repeat) = 0;
  // The seed's metrics over every episode and repeat (the fields of report.json's eval entries).
  virtual nlohmann::json Summary() const = 0;
};

// Perception for one env. Stateful extractors (trackers) are reset at every new episode attempt.
struct Features {
  std::vector<float> values;
  bool visible = false;  // the target was seen in this frame
};
struct PerceptionOptions {
  perception::TrackerConfig tracker;  // for robots that track a template
};
class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  virtual void Reset() = 0;
  // false, with `error` saying what was expected, for a frame this robot cannot use.
  virtual bool Process(const cv::Mat& image, std::span<const double> proprioception,
                       Features& out, std::string& error) = 0;
};

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual const std::string& Name() const = 0;
  virtual std::unique_ptr<sim::Env> MakeEnv() const = 0;
  virtual ObservationSpec Observation() const = 0;
  virtual ActionSpec Action() const = 0;
  virtual double ControlPeriodS() const = 0;
  // Readings of this scenario's reward from its observation alone, by name, for learners that
  // learn from steps another behaviour acted (learner.wfnn.reward; none by default).
  virtual learn::RewardViews RewardViews() const { return {}; }
  // A hand-coded baseline of this robot calibrated for this scenario. Throws core::UsageError
  // naming the policy and the scenario when the baseline cannot act here (e.g. gait-steer in a
  // direct-mode snake scenario).
  virtual std::unique_ptr<learn::Policy> MakeBaseline(const std::string& name) const = 0;
  virtual std::unique_ptr<Evaluation> MakeEvaluation(int repeats) const = 0;
  // The trace of one evaluated episode, as JSON for the answer; `images` holds the sensor images
  // by step (only for robots whose RecordsImages() is true).
  virtual nlohmann::json Trace(const coord::CompletedEpisode& episode,
                               const std::map<uint32_t, cv::Mat>& images) const = 0;
  virtual bool RecordsImages() const { return false; }
  // Adds robot-specific fields to report.json's eval_curve (the points of eval.every).
  virtual void DescribeEvalCurve(nlohmann::json& curve) const { (void)curve; }
  // Figures of one training episode, exploration included, for episodes.csv and report.json's
  // training_figures (the mobile robot's vetoes per minute "as learning continues"): the names,
  // fixed per scenario, and one value per name for an episode. None by default.
  virtual std::vector<std::string> EpisodeFigureNames() const { return {}; }
  virtual std::vector<double> EpisodeFigures(const coord::CompletedEpisode& episode) const {
    (void)episode;
    return {};
  }
};

class Robot {
 public:
  virtual ~Robot() = default;
  virtual std::string Name() const = 0;                      // "head"
  virtual std::vector<std::string> Scenarios() const = 0;    // "head/static", "head/swing"
  virtual std::vector<std::string> Baselines() const = 0;    // "proportional", "tpm"
  // Validates a mapping of overrides for `scenario`, recording every problem in the node's list.
  virtual void CheckOverrides(const std::string& scenario, const core::ConfigNode& node) const = 0;
  // The scenario with `overrides_yaml` applied; throws core::ConfigError naming `origin`.
  virtual std::unique_ptr<Scenario> Build(const std::string& scenario,
                                          const std::string& overrides_yaml,
                                          const std::string& origin) const = 0;
  virtual std::unique_ptr<FeatureExtractor> MakeFeatureExtractor(
      const PerceptionOptions& options) const = 0;
  // Metric names of this robot's results table, in column order.
  virtual std::vector<std::string> TableColumns() const = 0;
  // Writes the plots (and videos) of a traced episode as `prefix` + name; returns the paths.
  virtual std::vector<std::string> WriteTraceFiles(const std::string& prefix,
                                                   const std::string& title,
                                                   const nlohmann::json& trace) const = 0;
  // Implicit-model probes (seed 000): names, the scenario they are run against, and the run.
  virtual std::vector<std::string> Probes() const { return {}; }
  virtual std::string ProbeScenario() const { return {}; }
  virtual nlohmann::json RunProbe(learn::Policy& policy, const std::string& probe,
                                  const Scenario& scenario) const;
};

}  // namespace pursuit::robots
