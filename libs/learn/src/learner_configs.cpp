#include "pursuit/learn/learner_configs.hpp"

#include <algorithm>
#include <limits>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {

namespace {

void ApplyWfnn(const core::ConfigNode& n, learn::WfnnConfig& w) {
  n.RejectUnknownKeys({"wires", "hidden", "learning_rate", "gamma", "smoothing", "epsilon",
                       "update", "advantage_k_per_second", "exploration_std", "replay_capacity",
                       "publish_every", "target_sync_every", "seed", "state_scale",
                       "state_offset", "inputs", "reward"});
  w.wires = n.GetInt("wires", w.wires, 1, 256);
  w.hidden = n.GetInt("hidden", w.hidden, 1, 4096);
  w.learning_rate = n.GetDouble("learning_rate", w.learning_rate, 1e-9, 10.0);
  w.gamma = n.GetDouble("gamma", w.gamma, 0.0, 0.9999);
  w.smoothing = n.GetDouble("smoothing", w.smoothing, 0.0, 100.0);
  w.epsilon = n.GetDouble("epsilon", w.epsilon, 1e-12, 1.0);
  const std::string update = n.GetChoice("update", "q", {"q", "advantage"});
  w.update = update == "advantage" ? learn::WfnnUpdate::kAdvantage : learn::WfnnUpdate::kQ;
  w.advantage_k_per_second =
      n.GetDouble("advantage_k_per_second", w.advantage_k_per_second, 1e-6, 1e6);
  w.exploration_std = n.GetDouble("exploration_std", w.exploration_std, 0.0, 100.0);
  w.replay_capacity = n.GetInt("replay_capacity", w.replay_capacity, 1, 100000000);
  w.publish_every = n.GetInt("publish_every", w.publish_every, 1, 1000000);
  w.target_sync_every = n.GetInt("target_sync_every", w.target_sync_every, 0, 1000000);
  w.seed = static_cast<uint64_t>(n.GetInt("seed", static_cast<int>(w.seed), 0, 2147483647));
  w.state_scale = n.GetDoubleList("state_scale", w.state_scale);
  w.state_offset = n.GetDoubleList("state_offset", w.state_offset);
  // Their sizes are checked against the training scenario's observation in FitLearners.
  w.inputs = n.GetStringList("inputs", w.inputs);
  w.reward = n.GetString("reward", w.reward);
  if (!w.inputs.empty()) {
    if (n.Has("state_scale") || n.Has("state_offset")) {
      n.Problems().Add(n.Where("inputs") +
                       ": set either inputs or state_scale/state_offset, not both");
    }
    w.state_scale.clear();  // FitLearners derives them from the names
    w.state_offset.clear();
  }
}

void ApplyPpo(const core::ConfigNode& n, learn::PpoConfig& p, int& iterations) {
  n.RejectUnknownKeys({"iterations", "timesteps_per_batch", "clip_param", "entropy_coeff",
                       "optim_epochs", "optim_stepsize", "optim_batch_size", "gamma", "lambda",
                       "schedule", "hidden_sizes", "seed"});
  iterations = n.GetInt("iterations", iterations, 1, 1000000);
  p.timesteps_per_batch = n.GetInt("timesteps_per_batch", p.timesteps_per_batch, 1, 10000000);
  p.clip_param = n.GetDouble("clip_param", p.clip_param, 0.0, 10.0);
  p.entropy_coeff = n.GetDouble("entropy_coeff", p.entropy_coeff, 0.0, 10.0);
  p.optim_epochs = n.GetInt("optim_epochs", p.optim_epochs, 1, 1000);
  p.optim_stepsize = n.GetDouble("optim_stepsize", p.optim_stepsize, 1e-9, 1.0);
  p.optim_batch_size = n.GetInt("optim_batch_size", p.optim_batch_size, 1, 10000000);
  p.gamma = n.GetDouble("gamma", p.gamma, 0.0, 1.0);
  p.lambda = n.GetDouble("lambda", p.lambda, 0.0, 1.0);
  const std::string schedule = n.GetChoice("schedule", "linear", {"linear", "constant"});
  p.schedule = schedule == "constant" ? learn::PpoSchedule::kConstant : learn::PpoSchedule::kLinear;
  std::vector<double> hidden(p.hidden_sizes.begin(), p.hidden_sizes.end());
  hidden = n.GetDoubleList("hidden_sizes", hidden);
  p.hidden_sizes.clear();
  for (double h : hidden) {
    if (h < 1 || h > 4096 || h != static_cast<int>(h)) {
      n.Problems().Add(n.Where("hidden_sizes") + ": layer sizes are whole numbers in [1, 4096]");
      break;
    }
    p.hidden_sizes.push_back(static_cast<int>(h));
  }
  p.seed = static_cast<uint64_t>(n.GetInt("seed", static_cast<int>(p.seed), 0, 2147483647));
  if (p.optim_batch_size > p.timesteps_per_batch) {
    n.Problems().Add(n.Where("optim_batch_size") + ": must not exceed timesteps_per_batch");
  }
  p.total_timesteps = static_cast<int64_t>(iterations) * p.timesteps_per_batch;
}

}  // namespace

const std::vector<std::string>& LearnerTopLevelKeys() {
  static const std::vector<std::string> kKeys{"ppo"};
  return kKeys;
}

const std::vector<std::string>& LearnerSectionKeys() {
  static const std::vector<std::string> kKeys{"wfnn"};
  return kKeys;
}

void ApplyLearnerSections(const core::ConfigNode& root, LearnerConfigs& configs, uint64_t seed) {
  configs.wfnn.seed = seed;  // unless the wfnn section sets its own
  ApplyWfnn(root.Child("learner").Child("wfnn"), configs.wfnn);
  configs.ppo.seed = seed;  // unless the ppo section sets its own
  ApplyPpo(root.Child("ppo"), configs.ppo, configs.ppo_iterations);
}

std::string FitLearners(LearnerConfigs& configs, const LearnerSpec& spec,
                        const std::string& behaviour) {
  if (spec.observation_size < 1 || spec.action_low.empty() ||
      spec.action_low.size() != spec.action_high.size()) {
    return FindLearner(behaviour) == nullptr
               ? ""
               : behaviour + " needs at least one observation and one bounded action value";
  }
  const int actions = static_cast<int>(spec.action_low.size());
  const auto fits = [&](const std::vector<double>& v) {
    return v.empty() || v.size() == static_cast<size_t>(spec.observation_size);
  };
  std::string why_not;
  if (!configs.wfnn.inputs.empty()) {
    std::string unknown;
    std::vector<double> scale(static_cast<size_t>(spec.observation_size),
                              std::numeric_limits<double>::infinity());
    for (const auto& name : configs.wfnn.inputs) {
      const auto it = std::find(spec.observation_names.begin(), spec.observation_names.end(), name);
      if (it == spec.observation_names.end()) {
        unknown += (unknown.empty() ? "" : ", ") + name;
      } else {
        scale[static_cast<size_t>(it - spec.observation_names.begin())] = 1.0;
      }
    }
    if (unknown.empty()) {
      configs.wfnn.state_scale = scale;
      configs.wfnn.state_offset.assign(scale.size(), 0.0);
    } else if (behaviour == "wfnn") {
      const std::string known = core::JoinNames(spec.observation_names);
      return "learner.wfnn.inputs names " + unknown + ", which the scenario does not observe (" +
             (known.empty() ? "it names none of its values" : "it observes " + known) + ")";
    }
  }
  configs.wfnn_reward_view = nullptr;
  if (!configs.wfnn.reward.empty()) {
    const auto view = spec.reward_views.find(configs.wfnn.reward);
    if (view != spec.reward_views.end()) {
      configs.wfnn_reward_view = view->second;
    } else if (behaviour == "wfnn") {
      std::vector<std::string> offered;
      for (const auto& [name, unused] : spec.reward_views) offered.push_back(name);
      return "learner.wfnn.reward names " + configs.wfnn.reward +
             ", which the scenario does not offer (" +
             (offered.empty() ? "it offers only its own reward"
                              : "it offers " + core::JoinNames(offered)) +
             ")";
    }
  }
  // WFNN scales its state per value: only a scaling of the scenario's size fits it.
  if (fits(configs.wfnn.state_scale) && fits(configs.wfnn.state_offset)) {
    configs.wfnn.state_size = spec.observation_size;
    configs.wfnn.action_size = actions;
    configs.wfnn.action_low = spec.action_low;
    configs.wfnn.action_high = spec.action_high;
    if (spec.control_period_s > 0) configs.wfnn.control_period_s = spec.control_period_s;
  } else if (behaviour == "wfnn") {
    why_not = "learner.wfnn.state_scale and state_offset have " +
              std::to_string(configs.wfnn.state_scale.size()) + " and " +
              std::to_string(configs.wfnn.state_offset.size()) +
              " values, but the scenario observes " + std::to_string(spec.observation_size) +
              " values (one each, or none for no scaling; the defaults are the head's)";
  }
  configs.ppo.observation_size = spec.observation_size;
  configs.ppo.action_size = actions;
  configs.ppo.action_low = spec.action_low;
  configs.ppo.action_high = spec.action_high;
  return why_not;
}

}  // namespace pursuit::learn
