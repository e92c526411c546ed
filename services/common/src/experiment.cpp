#include "pursuit/services/experiment.hpp"

#include <cmath>
#include <numbers>

#include "pursuit/core/errors.hpp"
#include "pursuit/learn/head_controllers.hpp"
#include "pursuit/learn/snake_controllers.hpp"
#include "pursuit/services/snake_scenario.hpp"

namespace pursuit::services {

namespace {

void ApplyCamera(const core::ConfigNode& n, sim::HeadCameraConfig& c) {
  n.RejectUnknownKeys({"width", "height", "hfov_deg", "noise_std"});
  c.width = n.GetInt("width", c.width, 16, 1024);
  c.height = n.GetInt("height", c.height, 16, 1024);
  c.hfov_deg = n.GetDouble("hfov_deg", c.hfov_deg, 5.0, 150.0);
  c.noise_std = n.GetDouble("noise_std", c.noise_std, 0.0, 100.0);
}

void ApplyJoint(const core::ConfigNode& n, sim::HeadJointConfig& j) {
  n.RejectUnknownKeys({"max_velocity", "max_acceleration", "lower_limit", "upper_limit",
                       "slow_zone", "max_torque"});
  j.max_velocity = n.GetDouble("max_velocity", j.max_velocity, 0.01, 20.0);
  j.max_acceleration = n.GetDouble("max_acceleration", j.max_acceleration, 0.01, 1000.0);
  j.lower_limit = n.GetDouble("lower_limit", j.lower_limit, -3.0, 0.0);
  j.upper_limit = n.GetDouble("upper_limit", j.upper_limit, 0.0, 3.0);
  j.slow_zone = n.GetDouble("slow_zone", j.slow_zone, 0.0, 1.0);
  j.max_torque = n.GetDouble("max_torque", j.max_torque, 0.01, 1000.0);
}

void ApplyPendulum(const core::ConfigNode& n, sim::PendulumConfig& p) {
  n.RejectUnknownKeys({"length_m", "distance_m", "anchor_x_m", "anchor_y_m", "amplitude_min_deg",
                       "amplitude_max_deg", "linear_damping"});
  p.length_m = n.GetDouble("length_m", p.length_m, 0.05, 20.0);
  p.distance_m = n.GetDouble("distance_m", p.distance_m, 0.1, 20.0);
  p.anchor_x_m = n.GetDouble("anchor_x_m", p.anchor_x_m, -10.0, 10.0);
  p.anchor_y_m = n.GetDouble("anchor_y_m", p.anchor_y_m, -20.0, 20.0);
  p.amplitude_min_deg = n.GetDouble("amplitude_min_deg", p.amplitude_min_deg, 0.0, 80.0);
  p.amplitude_max_deg = n.GetDouble("amplitude_max_deg", p.amplitude_max_deg, 0.0, 80.0);
  p.linear_damping = n.GetDouble("linear_damping", p.linear_damping, 0.0, 1.0);
  if (p.amplitude_min_deg > p.amplitude_max_deg) {
    n.Problems().Add(n.Where("amplitude_min_deg") + ": must not exceed amplitude_max_deg");
  }
}

void ApplyHand(const core::ConfigNode& n, sim::HandTargetConfig& h) {
  n.RejectUnknownKeys({"distance_m", "bearings_deg", "shuffle", "hold_s", "height_m"});
  h.distance_m = n.GetDouble("distance_m", h.distance_m, 0.1, 20.0);
  h.bearings_deg = n.GetDoubleList("bearings_deg", h.bearings_deg);
  if (h.bearings_deg.empty()) n.Problems().Add(n.Where("bearings_deg") + ": needs a bearing");
  h.shuffle = n.GetBool("shuffle", h.shuffle);
  h.hold_s = n.GetDouble("hold_s", h.hold_s, 0.1, 600.0);
  h.height_m = n.GetDouble("height_m", h.height_m, -5.0, 5.0);
}

void ApplyBoard(const core::ConfigNode& n, sim::BoardConfig& b) {
  n.RejectUnknownKeys({"distance_m", "texture_contrast", "target_bearings_deg"});
  b.distance_m = n.GetDouble("distance_m", b.distance_m, 0.2, 50.0);
  b.texture_contrast = n.GetDouble("texture_contrast", b.texture_contrast, 0.0, 127.0);
  b.target_bearings_deg = n.GetDoubleList("target_bearings_deg", b.target_bearings_deg);
}

void ApplyReward(const core::ConfigNode& n, sim::HeadRewardWeights& r) {
  n.RejectUnknownKeys({"smooth_joint", "position", "target_velocity"});
  r.smooth_joint = n.GetDouble("smooth_joint", r.smooth_joint, 0.0, 1000.0);
  r.position = n.GetDouble("position", r.position, 0.0, 1000.0);
  r.target_velocity = n.GetDouble("target_velocity", r.target_velocity, 0.0, 1000.0);
}

void CheckScenarioName(const core::ConfigNode& node, const std::string& key,
                       const std::string& name) {
  for (const auto& known : KnownScenarios()) {
    if (known == name) return;
  }
  node.Problems().Add(node.Where(key) + ": unknown scenario '" + name +
                      "'; known scenarios: " + core::JoinNames(KnownScenarios()));
}

void CheckPolicyName(const core::ConfigNode& node, const std::string& key,
                     const std::string& name) {
  for (const auto& known : learn::BuiltInPolicies()) {
    if (known == name) return;
  }
  node.Problems().Add(node.Where(key) + ": unknown policy '" + name +
                      "'; known policies: " + core::JoinNames(learn::BuiltInPolicies()));
}

void ApplyWfnn(const core::ConfigNode& n, learn::WfnnConfig& w) {
  n.RejectUnknownKeys({"wires", "hidden", "learning_rate", "gamma", "smoothing", "epsilon",
                       "update", "advantage_k_per_second", "exploration_std", "replay_capacity",
                       "publish_every", "target_sync_every", "seed", "state_scale",
                       "state_offset"});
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
  if (w.state_scale.size() != 5 || w.state_offset.size() != 5) {
    n.Problems().Add(n.Where("state_scale") +
                     ": state_scale and state_offset need 5 values (theta, theta_dot, x, dx, "
                     "visible)");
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

bool IsLearningBehaviour(const std::string& behaviour) {
  return behaviour == "wfnn" || behaviour == "ppo";
}

bool IsOnPolicyBehaviour(const std::string& behaviour) { return behaviour == "ppo"; }

std::vector<std::string> KnownScenarios() {
  std::vector<std::string> names = sim::KnownHeadScenarios();
  for (const auto& s : sim::KnownSnakeScenarios()) names.push_back(s);
  return names;
}

ScenarioShape ShapeOfScenario(const std::string& scenario, const std::string& overrides_yaml,
                              const std::string& origin) {
  ScenarioShape shape;
  if (IsSnakeScenario(scenario)) {
    const auto config = BuildSnakeScenario(scenario, overrides_yaml, origin);
    shape.options.snake.image_width = config.camera.width;
    shape.options.snake.hfov_deg = config.camera.hfov_deg;
    shape.options.snake.module_length_m = config.gait.module_length_m;
    shape.options.snake.bias_min_radius_m = config.gait.bias_min_radius_m;
    shape.options.snake.max_bias = config.gait.max_bias;
    shape.observation_size = learn::kSnakeObservationSize;
    shape.action_size = sim::SnakeActionSize(config.mode, config.robot);
    const ActionBounds bounds = SnakeActionBounds(config);
    shape.action_low = bounds.low;
    shape.action_high = bounds.high;
  } else {
    const auto config = BuildHeadScenario(scenario, overrides_yaml, origin);
    shape.options = HeadPolicyOptions(config);
    shape.observation_size = learn::kHeadObservationSize;
    shape.action_size = 1;
    shape.action_low = {-config.joint.max_velocity};
    shape.action_high = {config.joint.max_velocity};
  }
  shape.options.ppo.observation_size = shape.observation_size;
  shape.options.ppo.action_size = shape.action_size;
  shape.options.ppo.action_low = shape.action_low;
  shape.options.ppo.action_high = shape.action_high;
  return shape;
}

void ApplyHeadScenario(const core::ConfigNode& n, sim::HeadScenarioConfig& c) {
  n.RejectUnknownKeys({"control_hz", "physics_substeps", "episode_s", "action_delay_steps",
                       "target_radius_m", "camera", "joint", "pendulum", "hand", "board",
                       "reward"});
  c.action_delay_steps = n.GetInt("action_delay_steps", c.action_delay_steps, 0, 100);
  c.control_hz = n.GetDouble("control_hz", c.control_hz, 1.0, 1000.0);
  c.physics_substeps = n.GetInt("physics_substeps", c.physics_substeps, 1, 100);
  c.episode_s = n.GetDouble("episode_s", c.episode_s, 0.1, 3600.0);
  c.target_radius_m = n.GetDouble("target_radius_m", c.target_radius_m, 0.001, 1.0);
  ApplyCamera(n.Child("camera"), c.camera);
  ApplyJoint(n.Child("joint"), c.joint);
  ApplyPendulum(n.Child("pendulum"), c.pendulum);
  ApplyHand(n.Child("hand"), c.hand);
  ApplyBoard(n.Child("board"), c.board);
  ApplyReward(n.Child("reward"), c.reward);
}

sim::HeadScenarioConfig BuildHeadScenario(const std::string& name,
                                          const std::string& overrides_yaml,
                                          const std::string& origin) {
  sim::HeadScenarioConfig config = sim::DefaultHeadScenario(name);
  const auto node = core::ConfigNode::LoadString(overrides_yaml, origin);
  ApplyHeadScenario(node, config);
  node.Problems().ThrowIfAny();
  return config;
}

learn::PolicyOptions HeadPolicyOptions(const sim::HeadScenarioConfig& scenario) {
  learn::PolicyOptions options;
  const double half_fov = scenario.camera.hfov_deg * std::numbers::pi / 360.0;
  options.head.focal_px = (scenario.camera.width / 2.0) / std::tan(half_fov);
  options.head.control_period_s = 1.0 / scenario.control_hz;
  options.head.max_velocity = scenario.joint.max_velocity;
  return options;
}

std::string ScenarioOverrides(const Experiment& experiment, const std::string& scenario) {
  auto it = experiment.scenario_yaml.find(scenario);
  return it == experiment.scenario_yaml.end() ? std::string() : it->second;
}

Experiment LoadExperiment(const std::string& file, const std::vector<std::string>& overrides) {
  core::ConfigNode root = core::ConfigNode::LoadFile(file);
  for (const auto& o : overrides) root.ApplyOverride(o);
  root.RejectUnknownKeys(
      {"name", "seed", "train", "eval", "services", "learner", "ppo", "scenarios"});

  Experiment e;
  e.source_file = file;
  e.name = root.GetString("name", "");
  if (e.name.empty()) root.Problems().Add(file + ": name: required (the experiment's name)");
  e.seed = static_cast<uint64_t>(root.GetInt("seed", 1, 0, 2147483647));

  const auto train = root.Child("train");
  train.RejectUnknownKeys(
      {"scenario", "behaviour", "episodes", "episodes_per_batch", "checkpoint_every",
       "sync_replay"});
  e.train.scenario = train.GetString("scenario", e.train.scenario);
  CheckScenarioName(train, "scenario", e.train.scenario);
  e.train.behaviour = train.GetString("behaviour", e.train.behaviour);
  CheckPolicyName(train, "behaviour", e.train.behaviour);
  e.train.episodes = train.GetInt("episodes", e.train.episodes, 0, 10000000);
  e.train.episodes_per_batch =
      train.GetInt("episodes_per_batch", e.train.episodes_per_batch, 1, 100000);
  e.train.checkpoint_every =
      train.GetInt("checkpoint_every", e.train.checkpoint_every, 0, 10000000);
  e.train.sync_replay = train.GetBool("sync_replay", e.train.sync_replay);
  if (e.train.sync_replay && e.train.behaviour != "wfnn") {
    train.Problems().Add(train.Where("sync_replay") +
                         ": replaying between batches needs a replaying learner; train.behaviour "
                         "is " + e.train.behaviour + " (accepted with sync_replay: wfnn)");
  }

  const auto eval = root.Child("eval");
  eval.RejectUnknownKeys({"scenarios", "policies", "episodes", "repeats", "every"});
  e.eval.scenarios = eval.GetStringList("scenarios", e.eval.scenarios);
  for (const auto& s : e.eval.scenarios) CheckScenarioName(eval, "scenarios", s);
  e.eval.policies = eval.GetStringList("policies", {e.train.behaviour});
  for (const auto& p : e.eval.policies) CheckPolicyName(eval, "policies", p);
  e.eval.episodes = eval.GetInt("episodes", e.eval.episodes, 1, 1000000);
  e.eval.repeats = eval.GetInt("repeats", e.eval.repeats, 1, 1000);
  e.eval.every = eval.GetInt("every", e.eval.every, 0, 1000000);
  if (e.eval.every > 0 && e.train.behaviour != "wfnn") {
    eval.Problems().Add(eval.Where("every") + ": evaluating during training needs checkpoints " +
                        "mid-run, which wfnn runs write; this run trains " + e.train.behaviour +
                        " (use 0)");
  }

  const auto services = root.Child("services");
  services.RejectUnknownKeys({"simulators", "slots", "lease_s", "wait_for_services_s"});
  e.services.simulators = services.GetInt("simulators", e.services.simulators, 1, 64);
  e.services.slots = services.GetInt("slots", e.services.slots, 1, 256);
  e.services.lease_s = services.GetDouble("lease_s", e.services.lease_s, 0.5, 3600.0);
  e.services.wait_for_services_s =
      services.GetDouble("wait_for_services_s", e.services.wait_for_services_s, 1.0, 3600.0);

  const auto learner = root.Child("learner");
  learner.RejectUnknownKeys({"replay_ratio", "min_replay", "wfnn"});
  e.learner.replay_ratio = learner.GetDouble("replay_ratio", e.learner.replay_ratio, 0.0, 1000.0);
  e.learner.min_replay = learner.GetInt("min_replay", e.learner.min_replay, 1, 100000000);
  e.learner.wfnn.seed = e.seed;  // unless the wfnn section sets its own
  ApplyWfnn(learner.Child("wfnn"), e.learner.wfnn);
  e.learner.ppo.seed = e.seed;  // unless the ppo section sets its own
  ApplyPpo(root.Child("ppo"), e.learner.ppo, e.learner.ppo_iterations);

  const auto scenarios = root.Child("scenarios");
  for (const auto& name : scenarios.Keys()) {
    CheckScenarioName(scenarios, name, name);
    const auto node = scenarios.Child(name);
    // Validates the overrides with file and line.
    if (IsSnakeScenario(name)) {
      sim::SnakeScenarioConfig probe;
      ApplySnakeScenario(node, probe);
    } else {
      sim::HeadScenarioConfig probe;
      ApplyHeadScenario(node, probe);
    }
    e.scenario_yaml[name] = node.Dump();
  }
  root.Problems().ThrowIfAny();
  if (IsSnakeScenario(e.train.scenario)) {
    // PPO acts with the training scenario's observation and its control mode's actions.
    const ScenarioShape shape = ShapeOfScenario(
        e.train.scenario, ScenarioOverrides(e, e.train.scenario), file + ": scenarios");
    e.learner.ppo.observation_size = shape.observation_size;
    e.learner.ppo.action_size = shape.action_size;
    e.learner.ppo.action_low = shape.action_low;
    e.learner.ppo.action_high = shape.action_high;
    if (e.train.behaviour == "wfnn") {
      throw core::ConfigError({file + ": train.behaviour: wfnn learns the head scenarios only; "
                              "snake scenarios accept ppo and gait-steer"});
    }
  } else {
    // The learner acts at the training scenario's rate, within its joint's velocity ceiling.
    const auto train_scenario = BuildHeadScenario(
        e.train.scenario, ScenarioOverrides(e, e.train.scenario), file + ": scenarios");
    e.learner.wfnn.control_period_s = 1.0 / train_scenario.control_hz;
    e.learner.wfnn.action_low = {-train_scenario.joint.max_velocity};
    e.learner.wfnn.action_high = {train_scenario.joint.max_velocity};
    if (e.train.behaviour == "ppo" || e.train.behaviour == "gait-steer") {
      throw core::ConfigError({file + ": train.behaviour: " + e.train.behaviour +
                              " acts in the snake scenarios only; head scenarios accept wfnn, "
                              "tpm and proportional"});
    }
  }
  e.effective_yaml = root.Dump() + "\n";
  return e;
}

}  // namespace pursuit::services
