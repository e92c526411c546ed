#pragma once
// Diagonal Gaussian action distribution with a state-independent log-std vector, as Baselines'
// DiagGaussianPd. Batches are column-major, one sample per column (k x n for k action dims).
//   log p(a) = -1/2 sum_j ((a_j - mu_j) / sigma_j)^2 - k/2 log(2 pi) - sum_j log sigma_j
//   H        = sum_j log sigma_j + k/2 log(2 pi e)
//   KL(p||q) = sum_j log(sigma_q/sigma_p) + (sigma_p^2 + (mu_p - mu_q)^2) / (2 sigma_q^2) - 1/2

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace pursuit::learn {

template <typename Scalar>
using ColMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using ColVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

inline constexpr double kLog2Pi = 1.8378770664093453;  // log(2 pi)

// Log-densities of the columns of `actions` under N(means column, diag(exp(log_std))^2).
template <typename Scalar>
void GaussianDiagLogProbs(const Eigen::Ref<const ColMatrix<Scalar>>& means,
                          const Eigen::Ref<const ColVector<Scalar>>& log_std,
                          const Eigen::Ref<const ColMatrix<Scalar>>& actions,
                          Eigen::Ref<ColVector<Scalar>> out) {
  const Eigen::Index k = means.rows();
  const ColVector<Scalar> inv_std = (-log_std.array()).exp().matrix();
  const Scalar constant = Scalar(-0.5 * kLog2Pi * static_cast<double>(k)) - log_std.sum();
  out = (Scalar(-0.5) *
         ((actions - means).array().colwise() * inv_std.array()).square().colwise().sum())
            .transpose()
            .matrix();
  out.array() += constant;
}

template <typename Scalar>
Scalar GaussianDiagLogProb(const Eigen::Ref<const ColVector<Scalar>>& mean,
                           const Eigen::Ref<const ColVector<Scalar>>& log_std,
                           const Eigen::Ref<const ColVector<Scalar>>& action) {
  const auto z = ((action - mean).array() * (-log_std.array()).exp());
  return Scalar(-0.5) * z.square().sum() -
         Scalar(0.5 * kLog2Pi * static_cast<double>(mean.size())) - log_std.sum();
}

template <typename Scalar>
Scalar GaussianDiagEntropy(const Eigen::Ref<const ColVector<Scalar>>& log_std) {
  return log_std.sum() + Scalar(0.5 * (kLog2Pi + 1.0) * static_cast<double>(log_std.size()));
}

// KL(p || q) of one pair of distributions.
template <typename Scalar>
Scalar GaussianDiagKl(const Eigen::Ref<const ColVector<Scalar>>& mean_p,
                      const Eigen::Ref<const ColVector<Scalar>>& log_std_p,
                      const Eigen::Ref<const ColVector<Scalar>>& mean_q,
                      const Eigen::Ref<const ColVector<Scalar>>& log_std_q) {
  const auto var_p = (Scalar(2) * log_std_p.array()).exp();
  const auto var_q = (Scalar(2) * log_std_q.array()).exp();
  return (log_std_q.array() - log_std_p.array() +
          (var_p + (mean_p - mean_q).array().square()) / (Scalar(2) * var_q) - Scalar(0.5))
      .sum();
}

// mean + exp(log_std) * N(0, 1) per dimension, drawn from `rng`.
template <typename Scalar, typename Rng>
void GaussianDiagSample(const Eigen::Ref<const ColVector<Scalar>>& mean,
                        const Eigen::Ref<const ColVector<Scalar>>& log_std, Rng& rng,
                        Eigen::Ref<ColVector<Scalar>> out) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index j = 0; j < mean.size(); ++j) {
    out[j] = mean[j] + std::exp(log_std[j]) * static_cast<Scalar>(normal(rng));
  }
}

}  // namespace pursuit::learn
