#pragma once
// The WFNN's Q-function (seed 000 Fig. 2, seed 001 §3.1): a one-hidden-layer network maps the
// scaled state to n wires, each an action vector and its value; wire-fitting (eq. 2) interpolates
// Q(x, u) between them. All learned parameters live in the network.
//
//   observation --(x - offset)/scale--> Mlp --> per wire i: [a_i (m values), q_i]
//   u_i = tanh(a_i) in [-1, 1]^m (normalised action), physical = mid + half_range * u_i
//   Q(x, u) = WireFit(u_i, q_i; normalise(u))          greedy action = u_best, value q_best
//
// Training follows seed 001 Fig. 4: a target Q value (TdTarget) is computed for a replayed
// transition, and the gradient of 0.5 (target - Q(x, u))^2 is taken through the wire-fitter into
// the network's outputs (dQ/dq_i, and dQ/du_i times tanh') and back-propagated, with the target
// held fixed (semi-gradient TD).
//
// Stateless: every function takes the network it evaluates, so that learner, acting and target
// copies share one implementation.

#include <Eigen/Dense>
#include <random>

#include "pursuit/learn/mlp.hpp"
#include "pursuit/learn/policy.hpp"
#include "pursuit/learn/wfnn_config.hpp"
#include "pursuit/learn/wire_fitting.hpp"

namespace pursuit::learn {

// The wires of one state, in normalised action units.
struct WireSet {
  Matrix actions;          // n x m, each in [-1, 1]
  Eigen::VectorXd values;  // n
};

// One state's forward pass, kept for the gradient.
struct WfnnForward {
  MlpCache cache;
  Matrix outputs;  // 1 x n (m + 1)
  WireSet wires;
};

// The one-step target Q(x, u) is moved towards. `next_best` = max_u' Q(x', u') (the best wire's
// q at x'), `current_best` = max_u Q(x, u) (only used by advantage learning), `k` of eq. (3).
//   kQ:         r + gamma next_best                                   (eq. 1)
//   kAdvantage: (r + gamma next_best) / k + (1 - 1/k) current_best    (eq. 3)
// A terminated transition does not bootstrap: next_best counts as 0.
double TdTarget(WfnnUpdate update, double reward, double gamma, double k, double next_best,
                double current_best, bool terminated);

class WfnnQFunction {
 public:
  // `config` must be valid (ValidateWfnnConfig empty).
  explicit WfnnQFunction(const WfnnConfig& config);

  int StateSize() const { return state_size_; }
  int ActionSize() const { return action_size_; }
  int Wires() const { return wires_; }
  int OutputSize() const { return wires_ * (action_size_ + 1); }

  // A freshly initialised network: weights uniform +-1/sqrt(fan_in); the wires' action output
  // biases are set to atanh(v) so that the initial normalised wire actions are spread at v evenly
  // over [-0.8, 0.8] (one action dimension) or uniform in [-0.8, 0.8]^m, i.e. the wires start at
  // distinct actions across the range; value biases start at 0.
  Mlp MakeNetwork(std::mt19937_64& rng) const;

  // (observation - offset) / scale, row-wise; non-finite observation values are read as the
  // offset (scaled 0). Throws std::invalid_argument on a column count other than StateSize().
  Matrix ScaleStates(const Matrix& observations) const;
  // Wires of row `row` of a network output batch.
  WireSet DecodeWires(const Matrix& outputs, Eigen::Index row) const;
  // Physical action -> [-1, 1]^m (clipped to the bounds first).
  Eigen::VectorXd NormaliseAction(const Eigen::VectorXd& action) const;
  Eigen::VectorXd PhysicalAction(const Eigen::VectorXd& normalised) const;
  Eigen::VectorXd ClipToBounds(const Eigen::VectorXd& action) const;

  WfnnForward Forward(const Mlp& net, const Eigen::VectorXd& observation) const;
  // Best wire's action (physical units), one row per observation row; each row's as if alone.
  Matrix GreedyActions(const Mlp& net, const Matrix& observations) const;
  // max_u Q(x, u) = best wire's q, one entry per observation row.
  Eigen::VectorXd BestValues(const Mlp& net, const Matrix& observations) const;
  // Double Q-learning's bootstrap value: `evaluator`'s Q(x, u*) by wire-fitting at u*, the best
  // wire of `chooser` at x. Never above `evaluator`'s best wire (wire-fitting averages the wires'
  // values); with chooser = evaluator it is that best wire's value (to the fitter's epsilon).
  double ValueOfChoice(const Mlp& chooser, const Mlp& evaluator,
                       const Eigen::VectorXd& observation) const;
  // Q(x, u) by wire-fitting, `action` in physical units.
  double Value(const Mlp& net, const Eigen::VectorXd& observation,
               const Eigen::VectorXd& action) const;

  // 0.5 (target - Q(x, u))^2 for the forward pass `forward` of `net` and a physical `action`
  // (the Huber loss with td_error_clip c > 0: beyond |error| = c it grows as c |error|);
  // when `gradients` is not null it receives the loss's gradient with respect to the parameters
  // of `net` (target held fixed).
  double TdLoss(const Mlp& net, const WfnnForward& forward, const Eigen::VectorXd& action,
                double target, MlpGradients* gradients) const;
  double TdLoss(const Mlp& net, const Eigen::VectorXd& observation, const Eigen::VectorXd& action,
                double target, MlpGradients* gradients) const {
    return TdLoss(net, Forward(net, observation), action, target, gradients);
  }

  const WireFitParams& FitParams() const { return fit_; }

 private:
  // The network's outputs row by row. Eigen computes a product of many rows along another path
  // than a product of one, and the two differ in the last bits. A row's action must not depend on
  // which rows came with it (how many slots of a simulator stepped together depends on timing),
  // or a run would not repeat; one row at a time is also how the updates (Forward) compute it.
  Matrix OutputsRowByRow(const Mlp& net, const Matrix& observations) const;

  int state_size_;
  int action_size_;
  int wires_;
  int hidden_;
  Eigen::RowVectorXd offset_;
  Eigen::RowVectorXd inv_scale_;
  Eigen::VectorXd mid_;
  Eigen::VectorXd half_range_;
  WireFitParams fit_;
  double td_error_clip_;  // 0: none
};

}  // namespace pursuit::learn
