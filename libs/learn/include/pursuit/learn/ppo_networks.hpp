#pragma once
// The networks of Baselines PPO1's MlpPolicy, with hand-written backprop of the PPO loss.
//
//   policy:  x -> tanh(W1 x + b1) -> tanh(W2 h1 + b2) -> mu = W3 h2 + b3,  a ~ N(mu, diag(e^s)^2)
//   value:   x -> tanh(V1 x + c1) -> tanh(V2 g1 + c2) -> v  = V3 g2 + c3
// with s a state-independent learnable log-std vector (initialised to 0), hidden sizes 64, 64 by
// default, and x the already normalised observation (see running_mean_std.hpp).
//
// Initialisation (Baselines' normc_initializer): every output unit's incoming weight vector is
// drawn N(0, 1) and rescaled to Euclidean norm `std`: 1.0 for hidden layers and the value
// output, 0.01 for the policy mean output; all biases 0. The draws come from a
// std::mt19937_64 seeded with `seed` (policy layers first, then value layers, row by row).
//
// All parameters live in one flat vector (policy layers [W1 b1 W2 b2 W3 b3], log-std, value
// layers [V1 c1 V2 c2 V3 c3]; W stored column-major out x in), so Adam and checkpoints see one
// array. Batches are column-major, one sample per column, so a layer is one matrix product.
//
// Losses (Baselines pposgd_simple, per minibatch of n samples):
//   ratio_i  = exp(log pi(a_i|x_i) - old_logp_i)
//   L_pol    = -mean_i min(ratio_i A_i, clip(ratio_i, 1-eps, 1+eps) A_i) - ent_coef * H(pi)
//   L_value  = mean_i (v(x_i) - R_i)^2        (unclipped, as PPO1)
// PolicyLoss writes the gradient of L_pol into the policy and log-std part of `grad`, ValueLoss
// the gradient of L_value into the value part; each leaves the other part untouched.
//
// Instantiated for float (the learner, as Baselines' float32) and double (gradient checks).
// Not thread-safe: forward passes reuse internal buffers so steady-state calls do not allocate.

#include <Eigen/Dense>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "pursuit/learn/gaussian_diag.hpp"

namespace pursuit::learn {

struct PpoNetworkShape {
  int observation_size = 49;  // thesis: 32 vision pixels + 8 angles + 8 targets + speed
  int action_size = 8;        // direct agent: 8 joints; indirect: 1 or 3
  std::vector<int> hidden_sizes = {64, 64};  // MlpPolicy hid_size 64, num_hid_layers 2
};

struct PpoPolicyLossTerms {
  double surrogate = 0.0;        // -mean min(surr1, surr2)
  double entropy_penalty = 0.0;  // -ent_coef * entropy
  double entropy = 0.0;          // entropy of pi (state independent)
  double clip_fraction = 0.0;    // fraction of samples with |ratio - 1| > eps
  double approx_kl = 0.0;        // mean(old_logp - logp)
  double Total() const { return surrogate + entropy_penalty; }
};

template <typename Scalar>
class PpoNetworksT {
 public:
  using Vector = ColVector<Scalar>;
  using MatrixC = ColMatrix<Scalar>;

  explicit PpoNetworksT(PpoNetworkShape shape = {}, uint64_t seed = 0);

  const PpoNetworkShape& Shape() const { return shape_; }
  Eigen::Index ParameterCount() const { return params_.size(); }
  Vector& Parameters() { return params_; }
  const Vector& Parameters() const { return params_; }
  Eigen::Index LogStdOffset() const { return log_std_offset_; }
  Eigen::Index ValueOffset() const { return value_offset_; }
  Eigen::Map<const Vector> LogStd() const {
    return Eigen::Map<const Vector>(params_.data() + log_std_offset_, shape_.action_size);
  }

  // Batched forward passes; x is observation_size x n. The returned reference stays valid until
  // the next call of the same kind.
  const MatrixC& PolicyMeans(const Eigen::Ref<const MatrixC>& x);  // action_size x n
  const MatrixC& Values(const Eigen::Ref<const MatrixC>& x);       // 1 x n
  void LogProbs(const Eigen::Ref<const MatrixC>& x, const Eigen::Ref<const MatrixC>& actions,
                Eigen::Ref<Vector> out);

  // One observation, no heap allocation.
  const Vector& PolicyMeanSingle(const Eigen::Ref<const Vector>& x);
  Scalar ValueSingle(const Eigen::Ref<const Vector>& x);

  PpoPolicyLossTerms PolicyLoss(const Eigen::Ref<const MatrixC>& x,
                                const Eigen::Ref<const MatrixC>& actions,
                                const Eigen::Ref<const Vector>& old_log_probs,
                                const Eigen::Ref<const Vector>& advantages, double clip_param,
                                double entropy_coeff, Vector* grad);
  double ValueLoss(const Eigen::Ref<const MatrixC>& x, const Eigen::Ref<const Vector>& returns,
                   Vector* grad);

  // Shape and parameters; Deserialize throws core::UsageError when the shape differs.
  void Serialize(std::ostream& out) const;
  void Deserialize(std::istream& in);

 private:
  struct Layer {
    Eigen::Index w_offset = 0;
    Eigen::Index b_offset = 0;
    Eigen::Index in = 0;
    Eigen::Index out = 0;
    bool tanh = true;
  };
  struct Workspace {
    std::vector<MatrixC> act;    // per layer output (after tanh for hidden layers)
    std::vector<MatrixC> delta;  // per layer dL/d(pre-activation)
    std::vector<Vector> single;  // per layer output for one observation
  };

  std::vector<Layer> MakeLayers(Eigen::Index& offset, int out_size) const;
  void Initialise(uint64_t seed);
  void Forward(const std::vector<Layer>& layers, const Eigen::Ref<const MatrixC>& x,
               Workspace& ws) const;
  void Backward(const std::vector<Layer>& layers, const Eigen::Ref<const MatrixC>& x, Workspace& ws,
                Vector& grad) const;
  const Vector& ForwardSingle(const std::vector<Layer>& layers, const Eigen::Ref<const Vector>& x,
                              Workspace& ws) const;

  PpoNetworkShape shape_;
  std::vector<Layer> policy_layers_;
  std::vector<Layer> value_layers_;
  Eigen::Index log_std_offset_ = 0;
  Eigen::Index value_offset_ = 0;
  Vector params_;
  Workspace policy_ws_;
  Workspace value_ws_;
  MatrixC z_;  // standardised action residuals, action_size x n
  Vector log_probs_;
  Vector coeff_;  // dL/dlogp per sample
};

using PpoNetworks = PpoNetworksT<float>;
using PpoNetworksD = PpoNetworksT<double>;

}  // namespace pursuit::learn
