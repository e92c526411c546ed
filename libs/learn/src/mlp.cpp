#include "pursuit/learn/mlp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pursuit::learn {

namespace {

void FillUniform(Matrix& m, double bound, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-bound, bound);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
}

void FillUniform(Eigen::VectorXd& v, double bound, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-bound, bound);
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = u(rng);
}

// Copies `n` values between a flat vector and a parameter block, advancing `offset`.
template <typename Block>
void Pack(const Block& block, Eigen::VectorXd& flat, Eigen::Index& offset) {
  for (Eigen::Index i = 0; i < block.size(); ++i) flat[offset++] = block.data()[i];
}

template <typename Block>
void Unpack(const Eigen::VectorXd& flat, Block& block, Eigen::Index& offset) {
  for (Eigen::Index i = 0; i < block.size(); ++i) block.data()[i] = flat[offset++];
}

}  // namespace

Eigen::VectorXd MlpGradients::Flatten() const {
  Eigen::VectorXd flat(w1.size() + b1.size() + w2.size() + b2.size());
  Eigen::Index offset = 0;
  Pack(w1, flat, offset);
  Pack(b1, flat, offset);
  Pack(w2, flat, offset);
  Pack(b2, flat, offset);
  return flat;
}

Mlp::Mlp(int inputs, int hidden, int outputs) {
  if (inputs < 1 || hidden < 1 || outputs < 1) {
    throw std::invalid_argument("Mlp sizes must be positive, got inputs " + std::to_string(inputs) +
                                ", hidden " + std::to_string(hidden) + ", outputs " +
                                std::to_string(outputs));
  }
  w1_ = Matrix::Zero(hidden, inputs);
  b1_ = Eigen::VectorXd::Zero(hidden);
  w2_ = Matrix::Zero(outputs, hidden);
  b2_ = Eigen::VectorXd::Zero(outputs);
}

Mlp::Mlp(int inputs, int hidden, int outputs, std::mt19937_64& rng) : Mlp(inputs, hidden, outputs) {
  const double bound1 = 1.0 / std::sqrt(static_cast<double>(inputs));
  const double bound2 = 1.0 / std::sqrt(static_cast<double>(hidden));
  FillUniform(w1_, bound1, rng);
  FillUniform(b1_, bound1, rng);
  FillUniform(w2_, bound2, rng);
  FillUniform(b2_, bound2, rng);
}

Matrix Mlp::Forward(const Matrix& inputs) const {
  MlpCache cache;
  return Forward(inputs, &cache);
}

Matrix Mlp::Forward(const Matrix& inputs, MlpCache* cache) const {
  if (inputs.cols() != Inputs()) {
    throw std::invalid_argument("Mlp::Forward: expected " + std::to_string(Inputs()) +
                                " input columns, got " + std::to_string(inputs.cols()));
  }
  cache->inputs = inputs;
  cache->hidden = ((inputs * w1_.transpose()).rowwise() + b1_.transpose()).array().tanh().matrix();
  Matrix out = (cache->hidden * w2_.transpose()).rowwise() + b2_.transpose();
  return out;
}

MlpGradients Mlp::Backward(const MlpCache& cache, const Matrix& output_grad) const {
  if (output_grad.cols() != Outputs() || output_grad.rows() != cache.hidden.rows()) {
    throw std::invalid_argument(
        "Mlp::Backward: output gradient is " + std::to_string(output_grad.rows()) + " x " +
        std::to_string(output_grad.cols()) + ", expected " + std::to_string(cache.hidden.rows()) +
        " x " + std::to_string(Outputs()));
  }
  MlpGradients g;
  g.w2 = output_grad.transpose() * cache.hidden;
  g.b2 = output_grad.colwise().sum().transpose();
  // Through the tanh: d tanh(z)/dz = 1 - tanh(z)^2.
  const Matrix dz = ((output_grad * w2_).array() * (1.0 - cache.hidden.array().square())).matrix();
  g.w1 = dz.transpose() * cache.inputs;
  g.b1 = dz.colwise().sum().transpose();
  return g;
}

void Mlp::SgdStep(const MlpGradients& gradients, double learning_rate) {
  w1_ -= learning_rate * gradients.w1;
  b1_ -= learning_rate * gradients.b1;
  w2_ -= learning_rate * gradients.w2;
  b2_ -= learning_rate * gradients.b2;
}

Eigen::Index Mlp::ParameterCount() const {
  return w1_.size() + b1_.size() + w2_.size() + b2_.size();
}

Eigen::VectorXd Mlp::Parameters() const {
  Eigen::VectorXd flat(ParameterCount());
  Eigen::Index offset = 0;
  Pack(w1_, flat, offset);
  Pack(b1_, flat, offset);
  Pack(w2_, flat, offset);
  Pack(b2_, flat, offset);
  return flat;
}

void Mlp::SetParameters(const Eigen::VectorXd& parameters) {
  if (parameters.size() != ParameterCount()) {
    throw std::invalid_argument("Mlp::SetParameters: expected " + std::to_string(ParameterCount()) +
                                " values, got " + std::to_string(parameters.size()));
  }
  Eigen::Index offset = 0;
  Unpack(parameters, w1_, offset);
  Unpack(parameters, b1_, offset);
  Unpack(parameters, w2_, offset);
  Unpack(parameters, b2_, offset);
}

}  // namespace pursuit::learn
