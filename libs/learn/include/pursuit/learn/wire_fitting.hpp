#pragma once
// Wire-fitting (Baird & Klopf), the interpolator of seed 001 eq. (2): n "wires", each an action
// vector u_i with a value q_i, define a Q-function over all actions u:
//
//   d_i(u) = |u - u_i|^2 + c (max_j q_j - q_i) + eps        w_i = 1 / d_i
//   Q(u)   = sum_i w_i q_i / sum_i w_i
//
// Q is a weighted mean of the q_i, so Q(u) <= max_i q_i everywhere, and at u = u_best (the wire
// with the highest q) d_best = eps, so Q(u_best) = q_best up to O(eps) effects: the greedy action
// is always one of the wires and needs no search.
//
// Partial derivatives (write D = sum_i w_i and g_i = (q_i - Q) w_i^2 / D = -dQ/dd_i):
//
//   dQ/du_k = 2 g_k (u - u_k)                               (each component of u_k)
//   dQ/du   = -2 sum_k g_k (u - u_k)                         (the evaluated action)
//   dQ/dq_k = w_k / D + c g_k - c [k == best] sum_i g_i
//
// The last term is the max_j q_j that appears in every denominator. max is piecewise linear; we
// differentiate the active branch: the best wire's q_best enters every d_i through c*q_best, so
// dd_i/dq_best = c for i != best (and 0 for i == best, where the +c q_best and -c q_best cancel),
// and dd_i/dq_k = -c [i == k] for k != best. Collecting terms gives the formula above, which is
// the exact derivative wherever the maximum is unique (finite differences agree away from ties).
// At a tie the lowest index is taken as best, i.e. a one-sided derivative. Gaskett's thesis
// formula drops the [k == best] term (treats the max as a constant); keeping it makes the chain
// rule of the WFNN's TD loss exact.

#include <Eigen/Dense>

#include "pursuit/learn/policy.hpp"

namespace pursuit::learn {

struct WireFitParams {
  double smoothing = 0.01;  // c: how strongly low-valued wires are pushed away (value units^-1)
  double epsilon = 1e-6;    // keeps d_i > 0 when u lands exactly on a wire
};

struct WireFitEvaluation {
  double value = 0.0;        // Q(u)
  int best = 0;              // index of the highest q (lowest index on ties)
  Eigen::VectorXd d_values;  // dQ/dq_i, n
  Matrix d_wire_actions;     // dQ/du_i, n x m
  Eigen::VectorXd d_action;  // dQ/du, m
};

// Index of the highest value, the lowest index on ties. Throws std::invalid_argument when empty.
int BestWire(const Eigen::VectorXd& values);

// `wire_actions` is n x m (one wire per row), `wire_values` has n entries and `action` m.
// Throws std::invalid_argument on inconsistent sizes.
double WireFitValue(const Matrix& wire_actions, const Eigen::VectorXd& wire_values,
                    const Eigen::VectorXd& action, const WireFitParams& params);
WireFitEvaluation WireFitEvaluate(const Matrix& wire_actions, const Eigen::VectorXd& wire_values,
                                  const Eigen::VectorXd& action, const WireFitParams& params);

}  // namespace pursuit::learn
