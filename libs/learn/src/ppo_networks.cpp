#include "pursuit/learn/ppo_networks.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "pursuit/learn/checkpoint_codec.hpp"

namespace pursuit::learn {

namespace {

constexpr double kHiddenInitStd = 1.0;  // normc(1.0) for hidden layers
constexpr double kMeanInitStd = 0.01;   // normc(0.01) for the policy mean output
constexpr double kValueInitStd = 1.0;   // normc(1.0) for the value output

}  // namespace

template <typename Scalar>
PpoNetworksT<Scalar>::PpoNetworksT(PpoNetworkShape shape, uint64_t seed)
    : shape_(std::move(shape)) {
  if (shape_.observation_size <= 0 || shape_.action_size <= 0) {
    throw std::invalid_argument("PpoNetworks: observation and action sizes must be positive");
  }
  for (int h : shape_.hidden_sizes) {
    if (h <= 0) throw std::invalid_argument("PpoNetworks: hidden sizes must be positive");
  }
  Eigen::Index offset = 0;
  policy_layers_ = MakeLayers(offset, shape_.action_size);
  log_std_offset_ = offset;
  offset += shape_.action_size;
  value_offset_ = offset;
  value_layers_ = MakeLayers(offset, 1);
  params_ = Vector::Zero(offset);
  Initialise(seed);
  policy_ws_.single.resize(policy_layers_.size());
  value_ws_.single.resize(value_layers_.size());
  for (size_t l = 0; l < policy_layers_.size(); ++l) {
    policy_ws_.single[l].resize(policy_layers_[l].out);
  }
  for (size_t l = 0; l < value_layers_.size(); ++l) {
    value_ws_.single[l].resize(value_layers_[l].out);
  }
}

template <typename Scalar>
auto PpoNetworksT<Scalar>::MakeLayers(Eigen::Index& offset, int out_size) const
    -> std::vector<Layer> {
  std::vector<Layer> layers;
  Eigen::Index in = shape_.observation_size;
  auto add = [&](Eigen::Index out, bool tanh) {
    Layer layer;
    layer.in = in;
    layer.out = out;
    layer.tanh = tanh;
    layer.w_offset = offset;
    offset += in * out;
    layer.b_offset = offset;
    offset += out;
    layers.push_back(layer);
    in = out;
  };
  for (int h : shape_.hidden_sizes) add(h, true);
  add(out_size, false);
  return layers;
}

template <typename Scalar>
void PpoNetworksT<Scalar>::Initialise(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto init = [&](const std::vector<Layer>& layers, double out_std) {
    for (size_t l = 0; l < layers.size(); ++l) {
      const Layer& layer = layers[l];
      const double target = l + 1 == layers.size() ? out_std : kHiddenInitStd;
      Eigen::Map<MatrixC> w(params_.data() + layer.w_offset, layer.out, layer.in);
      for (Eigen::Index i = 0; i < layer.out; ++i) {
        Eigen::VectorXd row(layer.in);
        for (Eigen::Index j = 0; j < layer.in; ++j) row[j] = normal(rng);
        row *= target / row.norm();
        w.row(i) = row.transpose().cast<Scalar>();
      }
    }
  };
  init(policy_layers_, kMeanInitStd);
  init(value_layers_, kValueInitStd);
  params_.segment(log_std_offset_, shape_.action_size).setZero();
}

template <typename Scalar>
void PpoNetworksT<Scalar>::Forward(const std::vector<Layer>& layers,
                                   const Eigen::Ref<const MatrixC>& x, Workspace& ws) const {
  if (x.rows() != shape_.observation_size) {
    throw std::invalid_argument("PpoNetworks: observations have " + std::to_string(x.rows()) +
                                " rows, expected " + std::to_string(shape_.observation_size));
  }
  const Eigen::Index n = x.cols();
  ws.act.resize(layers.size());
  for (size_t l = 0; l < layers.size(); ++l) {
    const Layer& layer = layers[l];
    Eigen::Map<const MatrixC> w(params_.data() + layer.w_offset, layer.out, layer.in);
    Eigen::Map<const Vector> b(params_.data() + layer.b_offset, layer.out);
    MatrixC& h = ws.act[l];
    h.resize(layer.out, n);
    if (l == 0) {
      h.noalias() = w * x;
    } else {
      h.noalias() = w * ws.act[l - 1];
    }
    h.colwise() += b;
    if (layer.tanh) h.array() = h.array().tanh();  // in place, so Eigen vectorises it
  }
}

template <typename Scalar>
void PpoNetworksT<Scalar>::Backward(const std::vector<Layer>& layers,
                                    const Eigen::Ref<const MatrixC>& x, Workspace& ws,
                                    Vector& grad) const {
  // On entry ws.delta.back() holds dL/d(output).
  for (size_t li = layers.size(); li-- > 0;) {
    const Layer& layer = layers[li];
    const MatrixC& d = ws.delta[li];
    Eigen::Map<MatrixC> gw(grad.data() + layer.w_offset, layer.out, layer.in);
    Eigen::Map<Vector> gb(grad.data() + layer.b_offset, layer.out);
    if (li == 0) {
      gw.noalias() = d * x.transpose();
    } else {
      gw.noalias() = d * ws.act[li - 1].transpose();
    }
    gb.noalias() = d.rowwise().sum();
    if (li > 0) {
      Eigen::Map<const MatrixC> w(params_.data() + layer.w_offset, layer.out, layer.in);
      MatrixC& prev = ws.delta[li - 1];
      prev.resize(layer.in, d.cols());
      prev.noalias() = w.transpose() * d;
      prev.array() *= Scalar(1) - ws.act[li - 1].array().square();
    }
  }
}

template <typename Scalar>
auto PpoNetworksT<Scalar>::ForwardSingle(const std::vector<Layer>& layers,
                                         const Eigen::Ref<const Vector>& x, Workspace& ws) const
    -> const Vector& {
  if (x.size() != shape_.observation_size) {
    throw std::invalid_argument("PpoNetworks: observation has " + std::to_string(x.size()) +
                                " values, expected " + std::to_string(shape_.observation_size));
  }
  for (size_t l = 0; l < layers.size(); ++l) {
    const Layer& layer = layers[l];
    Eigen::Map<const MatrixC> w(params_.data() + layer.w_offset, layer.out, layer.in);
    Eigen::Map<const Vector> b(params_.data() + layer.b_offset, layer.out);
    Vector& h = ws.single[l];
    if (l == 0) {
      h.noalias() = w * x;
    } else {
      h.noalias() = w * ws.single[l - 1];
    }
    h += b;
    if (layer.tanh) h.array() = h.array().tanh();
  }
  return ws.single.back();
}

template <typename Scalar>
auto PpoNetworksT<Scalar>::PolicyMeans(const Eigen::Ref<const MatrixC>& x) -> const MatrixC& {
  Forward(policy_layers_, x, policy_ws_);
  return policy_ws_.act.back();
}

template <typename Scalar>
auto PpoNetworksT<Scalar>::Values(const Eigen::Ref<const MatrixC>& x) -> const MatrixC& {
  Forward(value_layers_, x, value_ws_);
  return value_ws_.act.back();
}

template <typename Scalar>
void PpoNetworksT<Scalar>::LogProbs(const Eigen::Ref<const MatrixC>& x,
                                    const Eigen::Ref<const MatrixC>& actions,
                                    Eigen::Ref<Vector> out) {
  const MatrixC& means = PolicyMeans(x);
  GaussianDiagLogProbs<Scalar>(means, Vector(LogStd()), actions, out);
}

template <typename Scalar>
auto PpoNetworksT<Scalar>::PolicyMeanSingle(const Eigen::Ref<const Vector>& x) -> const Vector& {
  return ForwardSingle(policy_layers_, x, policy_ws_);
}

template <typename Scalar>
Scalar PpoNetworksT<Scalar>::ValueSingle(const Eigen::Ref<const Vector>& x) {
  return ForwardSingle(value_layers_, x, value_ws_)[0];
}

template <typename Scalar>
PpoPolicyLossTerms PpoNetworksT<Scalar>::PolicyLoss(const Eigen::Ref<const MatrixC>& x,
                                                    const Eigen::Ref<const MatrixC>& actions,
                                                    const Eigen::Ref<const Vector>& old_log_probs,
                                                    const Eigen::Ref<const Vector>& advantages,
                                                    double clip_param, double entropy_coeff,
                                                    Vector* grad) {
  const Eigen::Index n = x.cols();
  const Eigen::Index k = shape_.action_size;
  if (actions.rows() != k || actions.cols() != n || old_log_probs.size() != n ||
      advantages.size() != n || n == 0) {
    throw std::invalid_argument("PpoNetworks::PolicyLoss: inconsistent batch shapes");
  }
  const MatrixC& mu = PolicyMeans(x);
  const Eigen::Map<const Vector> log_std = LogStd();
  // Small fixed-size temporaries: the action dimension is tiny.
  Vector inv_std = (-log_std.array()).exp().matrix();
  z_.resize(k, n);
  z_ = (actions - mu).array().colwise() * inv_std.array();
  const Scalar constant = Scalar(-0.5 * kLog2Pi * static_cast<double>(k)) - log_std.sum();
  log_probs_.resize(n);
  log_probs_ = (Scalar(-0.5) * z_.colwise().squaredNorm().array() + constant).transpose().matrix();

  const auto lo = static_cast<Scalar>(1.0 - clip_param);
  const auto hi = static_cast<Scalar>(1.0 + clip_param);
  const Scalar inv_n = Scalar(1) / static_cast<Scalar>(n);
  coeff_.resize(n);
  double surr_sum = 0.0;
  double approx_kl_sum = 0.0;
  Eigen::Index clipped = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Scalar ratio = std::exp(log_probs_[i] - old_log_probs[i]);
    const Scalar a = advantages[i];
    const Scalar surr1 = ratio * a;
    const Scalar surr2 = std::clamp(ratio, lo, hi) * a;
    // d(-min(surr1, surr2))/dlogp: through surr1 where it is the minimum (TF's minimum sends the
    // gradient to its first argument on ties); zero where the clipped term wins.
    if (surr1 <= surr2) {
      surr_sum += static_cast<double>(surr1);
      coeff_[i] = -ratio * a * inv_n;
    } else {
      surr_sum += static_cast<double>(surr2);
      coeff_[i] = Scalar(0);
    }
    approx_kl_sum += static_cast<double>(old_log_probs[i] - log_probs_[i]);
    if (std::abs(ratio - Scalar(1)) > static_cast<Scalar>(clip_param)) ++clipped;
  }
  PpoPolicyLossTerms terms;
  terms.surrogate = -surr_sum / static_cast<double>(n);
  terms.entropy = static_cast<double>(GaussianDiagEntropy<Scalar>(Vector(log_std)));
  terms.entropy_penalty = -entropy_coeff * terms.entropy;
  terms.clip_fraction = static_cast<double>(clipped) / static_cast<double>(n);
  terms.approx_kl = approx_kl_sum / static_cast<double>(n);

  if (grad != nullptr) {
    if (grad->size() != params_.size()) grad->resize(params_.size());
    // dlogp/dmu = z / sigma; dlogp/ds_j = z_j^2 - 1.
    policy_ws_.delta.resize(policy_layers_.size());
    MatrixC& top = policy_ws_.delta.back();
    top.resize(k, n);
    top = (z_.array().colwise() * inv_std.array()).rowwise() * coeff_.transpose().array();
    Backward(policy_layers_, x, policy_ws_, *grad);
    Eigen::Map<Vector> g_log_std(grad->data() + log_std_offset_, k);
    g_log_std.noalias() = (z_.array().square() - Scalar(1)).matrix() * coeff_;
    g_log_std.array() -= static_cast<Scalar>(entropy_coeff);
  }
  return terms;
}

template <typename Scalar>
double PpoNetworksT<Scalar>::ValueLoss(const Eigen::Ref<const MatrixC>& x,
                                       const Eigen::Ref<const Vector>& returns, Vector* grad) {
  const Eigen::Index n = x.cols();
  if (returns.size() != n || n == 0) {
    throw std::invalid_argument("PpoNetworks::ValueLoss: inconsistent batch shapes");
  }
  const MatrixC& v = Values(x);
  value_ws_.delta.resize(value_layers_.size());
  MatrixC& top = value_ws_.delta.back();
  top.resize(1, n);
  top = v - returns.transpose();
  const double loss = static_cast<double>(top.squaredNorm()) / static_cast<double>(n);
  if (grad != nullptr) {
    if (grad->size() != params_.size()) grad->resize(params_.size());
    top *= Scalar(2) / static_cast<Scalar>(n);
    Backward(value_layers_, x, value_ws_, *grad);
  }
  return loss;
}

template <typename Scalar>
void PpoNetworksT<Scalar>::Serialize(std::ostream& out) const {
  codec::WriteTag(out, "PNET");
  codec::WritePod<int32_t>(out, shape_.observation_size);
  codec::WritePod<int32_t>(out, shape_.action_size);
  codec::WritePod<int32_t>(out, static_cast<int32_t>(shape_.hidden_sizes.size()));
  for (int h : shape_.hidden_sizes) codec::WritePod<int32_t>(out, h);
  codec::WriteVector<Scalar>(out, params_);
}

template <typename Scalar>
void PpoNetworksT<Scalar>::Deserialize(std::istream& in) {
  codec::ExpectTag(in, "PNET", "network weights");
  const auto obs = codec::ReadPod<int32_t>(in, "observation size");
  const auto act = codec::ReadPod<int32_t>(in, "action size");
  const auto layers = codec::ReadPod<int32_t>(in, "hidden layer count");
  if (layers < 0 || layers > 64) {
    throw CheckpointFormatError("PPO checkpoint: implausible hidden layer count " +
                           std::to_string(layers));
  }
  std::vector<int> hidden;
  for (int32_t i = 0; i < layers; ++i)
    hidden.push_back(codec::ReadPod<int32_t>(in, "hidden size"));
  if (obs != shape_.observation_size || act != shape_.action_size ||
      hidden != shape_.hidden_sizes) {
    auto describe = [](int o, int a, const std::vector<int>& h) {
      std::string s = std::to_string(o) + " inputs, " + std::to_string(a) + " actions, hidden [";
      for (size_t i = 0; i < h.size(); ++i) s += (i ? "," : "") + std::to_string(h[i]);
      return s + "]";
    };
    throw CheckpointFormatError("PPO checkpoint: networks have " + describe(obs, act, hidden) + " but this learner has " +
        describe(shape_.observation_size, shape_.action_size, shape_.hidden_sizes));
  }
  Vector params;
  codec::ReadVector<Scalar>(in, params, params_.size(), "network parameters");
  params_ = std::move(params);
}

template class PpoNetworksT<float>;
template class PpoNetworksT<double>;

}  // namespace pursuit::learn
