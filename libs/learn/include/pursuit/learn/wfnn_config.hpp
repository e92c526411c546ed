#pragma once
// Configuration of the wire-fitted neural network Q-learner (WFNN, seeds 000 §II and 001 §3).
// Defaults are for the active vision head of seed 000 (state: theta, theta_dot, x_px, dx_pxps,
// visible; action: desired joint velocity; 15 Hz), checked on the simplified head model of
// tests/unit/learn/wfnn_head_learning_test.cpp. What each field's alternatives gave there, and the
// head experiments' own settings and studies: docs/results/head-wfnn.md.

#include <cstdint>
#include <string>
#include <vector>

namespace pursuit::learn {

// Which target the TD update moves Q(x, u) towards.
enum class WfnnUpdate {
  kQ,          // seed 001 eq. (1): r + gamma max_u' Q(x', u')
  kAdvantage,  // seed 001 eq. (3): (r + gamma max A(x'))/k + (1 - 1/k) max_u A(x, u)
};

// How the TD gradient moves the weights.
enum class WfnnOptimizer {
  kSgd,   // the seeds' constant-step incremental backpropagation
  kAdam,  // Adam (adam.hpp), its step size = learning_rate; per-weight scales damp the updates
          // of weights whose gradients swing (docs/results/mobile.md, the servo study)
};

// "sgd" | "adam" (the names a YAML `optimizer:` key takes).
std::string WfnnOptimizerName(WfnnOptimizer optimizer);
// Throws core::UsageError naming the accepted values for an unknown name.
WfnnOptimizer ParseWfnnOptimizer(const std::string& name);

// "q" | "advantage" (the names a YAML `update:` key takes).
std::string WfnnUpdateName(WfnnUpdate update);
// Throws core::UsageError naming the accepted values for an unknown name.
WfnnUpdate ParseWfnnUpdate(const std::string& name);

struct WfnnConfig {
  // Sizes. The head: 5 observation values (theta, theta_dot, x_px, dx_pxps, visible), 1 action.
  int state_size = 5;
  int action_size = 1;

  // Action bounds per dimension (physical units; rad/s for the head, the TPM/P ceiling). The
  // network's action outputs are squashed with tanh into [-1, 1] and mapped linearly onto
  // [low, high]: always inside the bounds, and the gradient never vanishes abruptly as it would
  // with clipping (a clipped wire outside the bounds could never come back). The wire-fitter works
  // in these normalised [-1, 1] units, so `smoothing` does not depend on the action's units.
  std::vector<double> action_low = {-2.0};
  std::vector<double> action_high = {2.0};

  // Network input = (observation - state_offset) / state_scale, per dimension; brings each head
  // value to about [-1, 1]: theta/0.7 rad, theta_dot/2 rad/s, x/80 px (half the 160 px image),
  // dx/300 px/s, visible flag as is. Empty vectors mean offset 0 / scale 1 for every dimension.
  std::vector<double> state_offset = {0.0, 0.0, 0.0, 0.0, 0.0};
  std::vector<double> state_scale = {0.7, 2.0, 80.0, 300.0, 1.0};
  // The observation values this learner's state is made of, by name (empty: all of them). A
  // behaviour that sees only part of a shared observation (seed 001: servoing uses x, y, dx, dy,
  // t, r of the mobile robot's 44 values) lists them; the others are scaled by infinity, so they
  // reach the network as 0 and never move its weights. Set with learner.wfnn.inputs, which then
  // takes the place of state_scale/state_offset (the inputs are used as observed).
  std::vector<std::string> inputs;
  // The training scenario's reading of its reward to learn from (learner.wfnn.reward: "servo",
  // "wander" on the mobile robot), in place of the env's: empty, the env's own. A transition the
  // view does not take (a servo step with no target tracked) is not learned from.
  std::string reward;

  // n wires (action, value) output by the network, 0.4 rad/s apart at start over +-1.6 rad/s.
  int wires = 9;
  int hidden = 30;  // tanh hidden units of the one hidden layer

  // Constant SGD step, one update per replayed transition (the head experiments set 0.003 with
  // 300 updates per transition: docs/decisions.md).
  double learning_rate = 0.01;
  // Discount per control step. 0.9 at 15 Hz is a 10-step (0.67 s) horizon: longer than a
  // fixation saccade (~0.3-0.5 s for a 0.5 rad error), short enough to learn in a few thousand
  // steps.
  double gamma = 0.9;
  // Wire-fitting c (eq. 2), in normalised action units^2 per value unit.
  double smoothing = 0.01;
  double epsilon = 1e-6;  // wire-fitting eps (eq. 2)

  WfnnUpdate update = WfnnUpdate::kQ;
  // Advantage learning's k = advantage_k_per_second * control_period_s (k proportional to dt,
  // seed 001 §3.2); must give 0 < k <= 1 (k = 1 is Q-learning). 7.5/s gives k = 0.5 at 15 Hz.
  double advantage_k_per_second = 7.5;
  double control_period_s = 1.0 / 15.0;

  // Exploration: Gaussian noise of this standard deviation (action units, rad/s) added to the
  // greedy action and clipped to the bounds. SetExploration(false) turns it off.
  double exploration_std = 0.3;

  int replay_capacity = 20000;  // transitions; ~22 minutes of experience at 15 Hz
  // The acting copy of the weights is replaced by the learner copy every `publish_every` SGD
  // updates (each publish increments Version()).
  int publish_every = 50;
  // 0: bootstrap max_u' Q(x', u') from the learner's own current weights (as in the seeds).
  // N > 0: from a target copy refreshed every N updates.
  int target_sync_every = 0;

  uint64_t seed = 1;  // weights init, replay sampling and exploration noise

  WfnnOptimizer optimizer = WfnnOptimizer::kSgd;
  // 0: the squared TD error (the seeds). c > 0: the Huber loss, whose gradient is the TD error
  // clipped to [-c, c], so that one large error (a lost-target penalty) cannot throw the weights
  // far in one step.
  double td_error_clip = 0.0;
  // false: bootstrap with max_u' Q(x', u') of the bootstrap network (the seeds). true (needs
  // target_sync_every > 0): double Q-learning, the learner network picks u' (its best wire) and
  // the target network values it by wire-fitting, Q_target(x', u'); a max over one noisy
  // network's wires overestimates, and the overestimate is carried back by every update.
  bool double_q = false;

  // k of eq. (3).
  double AdvantageK() const { return advantage_k_per_second * control_period_s; }
};

// Every problem with `config` (empty when valid), each naming the field and what is accepted.
std::vector<std::string> ValidateWfnnConfig(const WfnnConfig& config);

}  // namespace pursuit::learn
