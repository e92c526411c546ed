#include "pursuit/learn/wfnn_q_function.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pursuit::learn {

double TdTarget(WfnnUpdate update, double reward, double gamma, double k, double next_best,
                double current_best, bool terminated) {
  const double one_step = reward + (terminated ? 0.0 : gamma * next_best);
  if (update == WfnnUpdate::kQ) return one_step;
  return one_step / k + (1.0 - 1.0 / k) * current_best;
}

WfnnQFunction::WfnnQFunction(const WfnnConfig& config)
    : state_size_(config.state_size),
      action_size_(config.action_size),
      wires_(config.wires),
      hidden_(config.hidden),
      offset_(Eigen::RowVectorXd::Zero(config.state_size)),
      inv_scale_(Eigen::RowVectorXd::Ones(config.state_size)),
      mid_(config.action_size),
      half_range_(config.action_size),
      fit_{config.smoothing, config.epsilon},
      td_error_clip_(config.td_error_clip) {
  for (int i = 0; i < state_size_; ++i) {
    if (!config.state_offset.empty()) offset_[i] = config.state_offset[static_cast<size_t>(i)];
    if (!config.state_scale.empty())
      inv_scale_[i] = 1.0 / config.state_scale[static_cast<size_t>(i)];
  }
  for (int j = 0; j < action_size_; ++j) {
    const double lo = config.action_low[static_cast<size_t>(j)];
    const double hi = config.action_high[static_cast<size_t>(j)];
    mid_[j] = 0.5 * (lo + hi);
    half_range_[j] = 0.5 * (hi - lo);
  }
}

Mlp WfnnQFunction::MakeNetwork(std::mt19937_64& rng) const {
  Mlp net(state_size_, hidden_, OutputSize(), rng);
  constexpr double kSpread = 0.8;
  std::uniform_real_distribution<double> spread(-kSpread, kSpread);
  Eigen::VectorXd& b2 = net.MutableB2();
  for (int i = 0; i < wires_; ++i) {
    for (int j = 0; j < action_size_; ++j) {
      double u = 0.0;
      if (action_size_ == 1) {
        u = wires_ == 1 ? 0.0 : -kSpread + 2.0 * kSpread * i / (wires_ - 1);
      } else {
        u = spread(rng);
      }
      b2[i * (action_size_ + 1) + j] = std::atanh(u);
    }
    b2[i * (action_size_ + 1) + action_size_] = 0.0;  // values start near 0
  }
  return net;
}

Matrix WfnnQFunction::ScaleStates(const Matrix& observations) const {
  if (observations.cols() != state_size_) {
    throw std::invalid_argument("wfnn: observations have " + std::to_string(observations.cols()) +
                                " columns, expected state size " + std::to_string(state_size_));
  }
  Matrix scaled(observations.rows(), observations.cols());
  for (Eigen::Index r = 0; r < observations.rows(); ++r) {
    for (Eigen::Index c = 0; c < observations.cols(); ++c) {
      const double v = observations(r, c);
      scaled(r, c) = std::isfinite(v) ? (v - offset_[c]) * inv_scale_[c] : 0.0;
    }
  }
  return scaled;
}

WireSet WfnnQFunction::DecodeWires(const Matrix& outputs, Eigen::Index row) const {
  WireSet w;
  w.actions.resize(wires_, action_size_);
  w.values.resize(wires_);
  for (int i = 0; i < wires_; ++i) {
    const int base = i * (action_size_ + 1);
    for (int j = 0; j < action_size_; ++j) w.actions(i, j) = std::tanh(outputs(row, base + j));
    w.values[i] = outputs(row, base + action_size_);
  }
  return w;
}

Eigen::VectorXd WfnnQFunction::ClipToBounds(const Eigen::VectorXd& action) const {
  return action.cwiseMax(mid_ - half_range_).cwiseMin(mid_ + half_range_);
}

Eigen::VectorXd WfnnQFunction::NormaliseAction(const Eigen::VectorXd& action) const {
  return ((action - mid_).array() / half_range_.array()).cwiseMax(-1.0).cwiseMin(1.0).matrix();
}

Eigen::VectorXd WfnnQFunction::PhysicalAction(const Eigen::VectorXd& normalised) const {
  return mid_ + half_range_.cwiseProduct(normalised);
}

WfnnForward WfnnQFunction::Forward(const Mlp& net, const Eigen::VectorXd& observation) const {
  WfnnForward f;
  const Matrix row = observation.transpose();
  f.outputs = net.Forward(ScaleStates(row), &f.cache);
  f.wires = DecodeWires(f.outputs, 0);
  return f;
}

Matrix WfnnQFunction::OutputsRowByRow(const Mlp& net, const Matrix& observations) const {
  const Matrix scaled = ScaleStates(observations);
  Matrix outputs(scaled.rows(), net.Outputs());
  for (Eigen::Index r = 0; r < scaled.rows(); ++r) {
    outputs.row(r) = net.Forward(Matrix(scaled.row(r)));
  }
  return outputs;
}

Matrix WfnnQFunction::GreedyActions(const Mlp& net, const Matrix& observations) const {
  const Matrix outputs = OutputsRowByRow(net, observations);
  Matrix actions(observations.rows(), action_size_);
  for (Eigen::Index r = 0; r < outputs.rows(); ++r) {
    const WireSet w = DecodeWires(outputs, r);
    actions.row(r) = PhysicalAction(w.actions.row(BestWire(w.values)).transpose()).transpose();
  }
  return actions;
}

Eigen::VectorXd WfnnQFunction::BestValues(const Mlp& net, const Matrix& observations) const {
  const Matrix outputs = OutputsRowByRow(net, observations);
  Eigen::VectorXd best(outputs.rows());
  for (Eigen::Index r = 0; r < outputs.rows(); ++r) {
    best[r] = DecodeWires(outputs, r).values.maxCoeff();
  }
  return best;
}

double WfnnQFunction::ValueOfChoice(const Mlp& chooser, const Mlp& evaluator,
                                     const Eigen::VectorXd& observation) const {
  const WireSet chosen = Forward(chooser, observation).wires;
  const WireSet valued = Forward(evaluator, observation).wires;
  return WireFitValue(valued.actions, valued.values,
                      chosen.actions.row(BestWire(chosen.values)).transpose(), fit_);
}

double WfnnQFunction::Value(const Mlp& net, const Eigen::VectorXd& observation,
                            const Eigen::VectorXd& action) const {
  const WfnnForward f = Forward(net, observation);
  return WireFitValue(f.wires.actions, f.wires.values, NormaliseAction(action), fit_);
}

double WfnnQFunction::TdLoss(const Mlp& net, const WfnnForward& forward,
                             const Eigen::VectorXd& action, double target,
                             MlpGradients* gradients) const {
  const WireFitEvaluation e =
      WireFitEvaluate(forward.wires.actions, forward.wires.values, NormaliseAction(action), fit_);
  const double raw_error = e.value - target;
  const bool clipped = td_error_clip_ > 0.0 && std::abs(raw_error) > td_error_clip_;
  const double error = clipped ? std::copysign(td_error_clip_, raw_error) : raw_error;  // dLoss/dQ
  if (gradients != nullptr) {
    Matrix output_grad(1, OutputSize());
    for (int i = 0; i < wires_; ++i) {
      const int base = i * (action_size_ + 1);
      for (int j = 0; j < action_size_; ++j) {
        const double u = forward.wires.actions(i, j);
        output_grad(0, base + j) = error * e.d_wire_actions(i, j) * (1.0 - u * u);
      }
      output_grad(0, base + action_size_) = error * e.d_values[i];
    }
    *gradients = net.Backward(forward.cache, output_grad);
  }
  if (clipped) return td_error_clip_ * (std::abs(raw_error) - 0.5 * td_error_clip_);
  return 0.5 * error * error;
}

}  // namespace pursuit::learn
