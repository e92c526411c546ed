#pragma once
// Learners by name (wfnn, ppo): what kind of learner each is, the hosted learner a learner
// service runs for it, an untrained one for a scenario's spec, and a saved one loaded from its
// checkpoint. Hand-coded baselines belong to the robots. A learner of another package (or of a
// test) is registered with RegisterLearner before services start.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/reward_view.hpp"

namespace pursuit::learn {

class HostedLearner;
struct LearnerConfigs;

// What a learner needs to know of the scenario it acts in.
struct LearnerSpec {
  int observation_size = 0;
  std::vector<double> action_low;   // one per action value
  std::vector<double> action_high;
  double control_period_s = 0.0;
  std::vector<std::string> observation_names;  // one per value, where the scenario names them
  RewardViews reward_views;  // the scenario's readings of its reward, for learner.wfnn.reward
};

struct LearnerTraits {
  std::string name;
  // Learns on-policy: its experience is streamed step by step and each batch is exactly the
  // steps one policy version acted (PPO).
  bool on_policy = false;
  // Replays pooled experience off-policy, so experience may wait for a batch's end and a
  // checkpoint may be evaluated mid-run: train.sync_replay, eval.every (WFNN). Every learner
  // checkpoints and resumes (--resume, and runs that continue after the learner is lost).
  bool replays = false;
  // The learner a learner service hosts, trained with `configs` (already fitted to the
  // experiment's training scenario when the service was started with one).
  std::function<std::unique_ptr<HostedLearner>(const LearnerConfigs& configs)> host;
  // An untrained one with `configs`, for evaluation.
  std::function<std::unique_ptr<Policy>(const LearnerConfigs& configs)> make;
  // How its checkpoint bytes begin, and the learner they hold, frozen (not exploring). `load`
  // throws CheckpointFormatError for bytes it cannot read.
  std::string magic;
  std::function<std::unique_ptr<Policy>(const std::string& bytes)> load;
};

const std::vector<LearnerTraits>& Learners();
const LearnerTraits* FindLearner(const std::string& name);  // null for a non-learner
std::vector<std::string> LearnerNames();
// Adds a learner (or replaces the one of that name). Not thread-safe: call it before any service
// or lookup runs.
void RegisterLearner(LearnerTraits traits);

// Why learner `name`, with its default configuration, cannot act in `spec` ("" when it can).
std::string LearnerCannotAct(const std::string& name, const LearnerSpec& spec);

// An untrained learner with its default configuration fitted to `spec` (FitLearners). Throws
// core::UsageError when it cannot act there (LearnerCannotAct's reason).
std::unique_ptr<Policy> MakeLearner(const std::string& name, const LearnerSpec& spec);

// A checkpoint file of a learner (the one whose magic its bytes begin with), loaded frozen.
// Throws CheckpointFormatError naming the file: not a Pursuit checkpoint, unreadable, or of
// another observation/action size than the scenario's.
std::unique_ptr<Policy> LoadLearnerCheckpoint(const std::string& path, int observation_size,
                                              int action_size);

}  // namespace pursuit::learn
