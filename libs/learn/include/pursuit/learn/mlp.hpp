#pragma once
// A feedforward network with one hidden layer: y = W2 tanh(W1 x + b1) + b2 (tanh hidden units,
// linear outputs), the network of the WFNN learner (seed 001 §3.1: "single hidden layer,
// feedforward neural network ... trained through incremental backpropagation ... learning rate
// kept constant").
//
// Batches are row-major: one sample per row. Forward() can keep a cache of the hidden activations
// so that Backward() turns a gradient with respect to the outputs into gradients with respect to
// every parameter (summed over the batch rows). SgdStep() applies plain stochastic gradient
// descent with a constant step. The class is a value type: copying it copies the weights, which
// is how the WFNN learner publishes an acting copy.

#include <Eigen/Dense>
#include <cstdint>
#include <random>

#include "pursuit/learn/policy.hpp"

namespace pursuit::learn {

// Parameter gradients, same shapes as the parameters.
struct MlpGradients {
  Matrix w1;           // hidden x inputs
  Eigen::VectorXd b1;  // hidden
  Matrix w2;           // outputs x hidden
  Eigen::VectorXd b2;  // outputs
  // w1 (row-major), b1, w2 (row-major), b2: the order of Mlp::Parameters().
  Eigen::VectorXd Flatten() const;
};

// What Backward() needs from the forward pass.
struct MlpCache {
  Matrix inputs;  // batch x inputs
  Matrix hidden;  // batch x hidden, after tanh
};

class Mlp {
 public:
  Mlp() = default;
  // Weights and biases of each layer uniform in +-1/sqrt(fan_in), drawn from `rng`.
  Mlp(int inputs, int hidden, int outputs, std::mt19937_64& rng);
  // All parameters zero (to be filled by SetParameters(), e.g. from a checkpoint).
  Mlp(int inputs, int hidden, int outputs);

  int Inputs() const { return static_cast<int>(w1_.cols()); }
  int Hidden() const { return static_cast<int>(w1_.rows()); }
  int Outputs() const { return static_cast<int>(w2_.rows()); }

  // `inputs` is batch x Inputs(); returns batch x Outputs(). Throws std::invalid_argument on a
  // column count mismatch.
  Matrix Forward(const Matrix& inputs) const;
  // As above, filling `cache` for Backward().
  Matrix Forward(const Matrix& inputs, MlpCache* cache) const;
  // `output_grad` is batch x Outputs(): dLoss/dOutputs for the cached forward pass. Returns
  // dLoss/dParameters summed over the batch.
  MlpGradients Backward(const MlpCache& cache, const Matrix& output_grad) const;
  // parameters -= learning_rate * gradients.
  void SgdStep(const MlpGradients& gradients, double learning_rate);

  // Flat view for checkpoints and finite-difference checks (order as MlpGradients::Flatten()).
  Eigen::Index ParameterCount() const;
  Eigen::VectorXd Parameters() const;
  // Throws std::invalid_argument when the size is not ParameterCount().
  void SetParameters(const Eigen::VectorXd& parameters);

  const Matrix& W1() const { return w1_; }
  const Eigen::VectorXd& B1() const { return b1_; }
  const Matrix& W2() const { return w2_; }
  const Eigen::VectorXd& B2() const { return b2_; }
  // Output biases are writable so that a user can place initial outputs (the WFNN spreads its
  // wires' initial actions over the action range this way).
  Eigen::VectorXd& MutableB2() { return b2_; }

 private:
  Matrix w1_;
  Eigen::VectorXd b1_;
  Matrix w2_;
  Eigen::VectorXd b2_;
};

}  // namespace pursuit::learn
