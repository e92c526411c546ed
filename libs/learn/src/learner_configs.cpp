#include "pursuit/learn/learner_configs.hpp"

#include <algorithm>
#include <limits>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {

namespace {

// `also`: keys the caller reads from the same mapping (a team member's acts_while).
void ApplyWfnn(const core::ConfigNode& n, learn::WfnnConfig& w,
               const std::vector<std::string>& also = {}) {
  std::vector<std::string> keys{"wires", "hidden", "learning_rate", "gamma", "smoothing",
                                "epsilon", "update", "advantage_k_per_second", "exploration_std",
                                "replay_capacity", "publish_every", "target_sync_every", "seed",
                                "state_scale", "state_offset", "inputs", "reward", "optimizer",
                                "td_error_clip", "double_q"};
  keys.insert(keys.end(), also.begin(), also.end());
  n.RejectUnknownKeys(keys);
  w.wires = n.GetInt("wires", w.wires, 1, 256);
  w.hidden = n.GetInt("hidden", w.hidden, 1, 4096);
  w.learning_rate = n.GetDouble("learning_rate", w.learning_rate, 1e-9, 10.0);
  w.gamma = n.GetDouble("gamma", w.gamma, 0.0, 0.9999);
  w.smoothing = n.GetDouble("smoothing", w.smoothing, 0.0, 100.0);
  w.epsilon = n.GetDouble("epsilon", w.epsilon, 1e-12, 1.0);
  w.update =
      learn::ParseWfnnUpdate(n.GetChoice("update", WfnnUpdateName(w.update), {"q", "advantage"}));
  w.advantage_k_per_second =
      n.GetDouble("advantage_k_per_second", w.advantage_k_per_second, 1e-6, 1e6);
  w.exploration_std = n.GetDouble("exploration_std", w.exploration_std, 0.0, 100.0);
  w.replay_capacity = n.GetInt("replay_capacity", w.replay_capacity, 1, 100000000);
  w.publish_every = n.GetInt("publish_every", w.publish_every, 1, 1000000);
  w.target_sync_every = n.GetInt("target_sync_every", w.target_sync_every, 0, 1000000);
  w.optimizer = learn::ParseWfnnOptimizer(
      n.GetChoice("optimizer", WfnnOptimizerName(w.optimizer), {"sgd", "adam"}));
  w.td_error_clip = n.GetDouble("td_error_clip", w.td_error_clip, 0.0, 1e6);
  w.double_q = n.GetBool("double_q", w.double_q);
  if (w.double_q && w.target_sync_every == 0) {
    n.Problems().Add(n.Where("double_q") +
                     ": double_q needs a target network (target_sync_every > 0), and "
                     "target_sync_every is 0");
  }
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

// learner.team: each member is learner.wfnn with its own keys on top, seeded apart unless it
// sets its own seed.
void ApplyTeam(const core::ConfigNode& n, const learn::WfnnConfig& base, WfnnTeamConfig& team) {
  n.RejectUnknownKeys({"members", "share_experience", "training_actor"});
  team.share_experience = n.GetBool("share_experience", team.share_experience);
  team.training_actor = n.GetString("training_actor", team.training_actor);
  const auto members = n.Child("members");
  team.members.clear();
  for (const auto& name : members.Keys()) {
    const auto m = members.Child(name);
    WfnnTeamMember member;
    member.name = name;
    member.wfnn = base;
    member.wfnn.seed = base.seed + team.members.size();
    ApplyWfnn(m, member.wfnn, {"acts_while", "replay_ratio"});
    member.acts_while = m.GetString("acts_while", "");
    member.replay_ratio = m.GetDouble("replay_ratio", member.replay_ratio, 0.0, 1000.0);
    team.members.push_back(std::move(member));
  }
  if (n.Has("members") && team.members.empty()) {
    n.Problems().Add(n.Where("members") + ": name at least one member (for example wander: {...})");
  }
  if (team.members.size() > 16) {
    n.Problems().Add(n.Where("members") + ": at most 16 members");
  }
  if (!team.training_actor.empty()) {
    bool known = false;
    std::vector<std::string> names;
    for (const auto& m : team.members) {
      known = known || m.name == team.training_actor;
      names.push_back(m.name);
    }
    if (!known) {
      n.Problems().Add(n.Where("training_actor") + ": '" + team.training_actor +
                       "' is not a member; members: " + core::JoinNames(names));
    }
  }
  bool unconditional = false;
  for (const auto& m : team.members) unconditional = unconditional || m.acts_while.empty();
  if (!team.members.empty() && !unconditional) {
    n.Problems().Add(n.Where("members") +
                     ": one member needs no acts_while (it acts when no condition holds)");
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
  static const std::vector<std::string> kKeys{"wfnn", "team"};
  return kKeys;
}

void ApplyLearnerSections(const core::ConfigNode& root, LearnerConfigs& configs, uint64_t seed) {
  configs.wfnn.seed = seed;  // unless the wfnn section sets its own
  ApplyWfnn(root.Child("learner").Child("wfnn"), configs.wfnn);
  ApplyTeam(root.Child("learner").Child("team"), configs.wfnn, configs.wfnn_team);
  configs.ppo.seed = seed;  // unless the ppo section sets its own
  ApplyPpo(root.Child("ppo"), configs.ppo, configs.ppo_iterations);
}

namespace {

std::string ViewNames(const RewardViews& views) {
  std::vector<std::string> offered;
  for (const auto& [name, unused] : views) offered.push_back(name);
  return offered.empty() ? "it offers only its own reward" : "it offers " + core::JoinNames(offered);
}

// Fits one WFNN configuration (learner.wfnn or a team member's, at `where`) to `spec`: its
// inputs to scales, its reward to the scenario's view, its sizes, bounds and rate. Returns why it
// cannot act there ("" when it can); the config keeps what could not be fitted.
std::string FitWfnn(WfnnConfig& wfnn, RewardView& view, const LearnerSpec& spec,
                    const std::string& where) {
  const auto fits = [&](const std::vector<double>& v) {
    return v.empty() || v.size() == static_cast<size_t>(spec.observation_size);
  };
  std::string why_not;
  if (!wfnn.inputs.empty()) {
    std::string unknown;
    std::vector<double> scale(static_cast<size_t>(spec.observation_size),
                              std::numeric_limits<double>::infinity());
    for (const auto& name : wfnn.inputs) {
      const auto it = std::find(spec.observation_names.begin(), spec.observation_names.end(), name);
      if (it == spec.observation_names.end()) {
        unknown += (unknown.empty() ? "" : ", ") + name;
      } else {
        scale[static_cast<size_t>(it - spec.observation_names.begin())] = 1.0;
      }
    }
    if (unknown.empty()) {
      wfnn.state_scale = scale;
      wfnn.state_offset.assign(scale.size(), 0.0);
    } else {
      const std::string known = core::JoinNames(spec.observation_names);
      return where + ".inputs names " + unknown + ", which the scenario does not observe (" +
             (known.empty() ? "it names none of its values" : "it observes " + known) + ")";
    }
  }
  view = nullptr;
  if (!wfnn.reward.empty()) {
    const auto found = spec.reward_views.find(wfnn.reward);
    if (found == spec.reward_views.end()) {
      return where + ".reward names " + wfnn.reward + ", which the scenario does not offer (" +
             ViewNames(spec.reward_views) + ")";
    }
    view = found->second;
  }
  // WFNN scales its state per value: only a scaling of the scenario's size fits it.
  if (fits(wfnn.state_scale) && fits(wfnn.state_offset)) {
    wfnn.state_size = spec.observation_size;
    wfnn.action_size = static_cast<int>(spec.action_low.size());
    wfnn.action_low = spec.action_low;
    wfnn.action_high = spec.action_high;
    if (spec.control_period_s > 0) wfnn.control_period_s = spec.control_period_s;
  } else {
    why_not = where + ".state_scale and state_offset have " +
              std::to_string(wfnn.state_scale.size()) + " and " +
              std::to_string(wfnn.state_offset.size()) + " values, but the scenario observes " +
              std::to_string(spec.observation_size) +
              " values (one each, or none for no scaling; the defaults are the head's)";
  }
  return why_not;
}

// Fits every member, and each acts_while to the observation value it names.
std::string FitTeam(WfnnTeamConfig& team, const LearnerSpec& spec) {
  if (team.members.empty()) {
    return "learner.team names no members (give learner.team.members, each a WFNN behaviour: "
           "for example wander: {reward: wander}, servo: {reward: servo, acts_while: tracking})";
  }
  for (auto& m : team.members) {
    const std::string where = "learner.team.members." + m.name;
    const std::string why = FitWfnn(m.wfnn, m.reward_view, spec, where);
    if (!why.empty()) return why;
    m.acts_while_index = -1;
    if (m.acts_while.empty()) continue;
    const auto it =
        std::find(spec.observation_names.begin(), spec.observation_names.end(), m.acts_while);
    if (it == spec.observation_names.end()) {
      const std::string known = core::JoinNames(spec.observation_names);
      return where + ".acts_while names " + m.acts_while +
             ", which the scenario does not observe (" +
             (known.empty() ? "it names none of its values" : "it observes " + known) + ")";
    }
    m.acts_while_index = static_cast<int>(it - spec.observation_names.begin());
  }
  return "";
}

}  // namespace

std::string FitLearners(LearnerConfigs& configs, const LearnerSpec& spec,
                        const std::string& behaviour) {
  if (spec.observation_size < 1 || spec.action_low.empty() ||
      spec.action_low.size() != spec.action_high.size()) {
    return FindLearner(behaviour) == nullptr
               ? ""
               : behaviour + " needs at least one observation and one bounded action value";
  }
  const int actions = static_cast<int>(spec.action_low.size());
  // Only the trained behaviour's problems are reported: a learner service hosts every learner,
  // and the others keep what could not be fitted.
  const std::string wfnn = FitWfnn(configs.wfnn, configs.wfnn_reward_view, spec, "learner.wfnn");
  const std::string team = FitTeam(configs.wfnn_team, spec);
  configs.ppo.observation_size = spec.observation_size;
  configs.ppo.action_size = actions;
  configs.ppo.action_low = spec.action_low;
  configs.ppo.action_high = spec.action_high;
  if (behaviour == kWfnnAlgorithm) return wfnn;
  if (behaviour == kWfnnTeamAlgorithm) return team;
  return "";
}

}  // namespace pursuit::learn
