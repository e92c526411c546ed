#include "pursuit/learn/wire_fitting.hpp"

#include <stdexcept>
#include <string>

namespace pursuit::learn {

namespace {

void CheckSizes(const Matrix& wire_actions, const Eigen::VectorXd& wire_values,
                const Eigen::VectorXd& action) {
  if (wire_values.size() < 1 || wire_actions.rows() != wire_values.size() ||
      wire_actions.cols() != action.size()) {
    throw std::invalid_argument(
        "wire fitting: " + std::to_string(wire_actions.rows()) + " x " +
        std::to_string(wire_actions.cols()) + " wire actions, " +
        std::to_string(wire_values.size()) + " wire values and an action of size " +
        std::to_string(action.size()) + " do not match (need n x m, n >= 1, and m)");
  }
}

// Inverse distances w_i of eq. (2).
Eigen::VectorXd Weights(const Matrix& wire_actions, const Eigen::VectorXd& wire_values,
                        const Eigen::VectorXd& action, int best, const WireFitParams& params) {
  const double q_max = wire_values[best];
  Eigen::VectorXd w(wire_values.size());
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const double dist2 = (wire_actions.row(i).transpose() - action).squaredNorm();
    w[i] = 1.0 / (dist2 + params.smoothing * (q_max - wire_values[i]) + params.epsilon);
  }
  return w;
}

}  // namespace

int BestWire(const Eigen::VectorXd& values) {
  if (values.size() < 1) throw std::invalid_argument("BestWire: no wires");
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < values.size(); ++i) {
    if (values[i] > values[best]) best = i;
  }
  return static_cast<int>(best);
}

double WireFitValue(const Matrix& wire_actions, const Eigen::VectorXd& wire_values,
                    const Eigen::VectorXd& action, const WireFitParams& params) {
  CheckSizes(wire_actions, wire_values, action);
  const Eigen::VectorXd w =
      Weights(wire_actions, wire_values, action, BestWire(wire_values), params);
  return w.dot(wire_values) / w.sum();
}

WireFitEvaluation WireFitEvaluate(const Matrix& wire_actions, const Eigen::VectorXd& wire_values,
                                  const Eigen::VectorXd& action, const WireFitParams& params) {
  CheckSizes(wire_actions, wire_values, action);
  WireFitEvaluation e;
  e.best = BestWire(wire_values);
  const Eigen::VectorXd w = Weights(wire_actions, wire_values, action, e.best, params);
  const double den = w.sum();
  e.value = w.dot(wire_values) / den;
  // g_i = (q_i - Q) w_i^2 / D = -dQ/dd_i.
  const Eigen::VectorXd g = ((wire_values.array() - e.value) * w.array().square() / den).matrix();
  const double c = params.smoothing;
  e.d_values = (w.array() / den + c * g.array()).matrix();
  e.d_values[e.best] -= c * g.sum();
  const Eigen::Index n = wire_actions.rows();
  const Eigen::Index m = wire_actions.cols();
  e.d_wire_actions.resize(n, m);
  e.d_action = Eigen::VectorXd::Zero(m);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd diff = action - wire_actions.row(i).transpose();  // u - u_i
    e.d_wire_actions.row(i) = (2.0 * g[i] * diff).transpose();
    e.d_action -= 2.0 * g[i] * diff;
  }
  return e;
}

}  // namespace pursuit::learn
