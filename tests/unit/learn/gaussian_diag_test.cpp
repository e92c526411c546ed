// The diagonal Gaussian's log-density, entropy and KL against their closed forms.

#include "pursuit/learn/gaussian_diag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace pursuit::learn {
namespace {

using Vec = ColVector<double>;
using Mat = ColMatrix<double>;

double NormalPdf(double x, double mu, double sigma) {
  const double z = (x - mu) / sigma;
  return std::exp(-0.5 * z * z) / (sigma * std::sqrt(2.0 * std::numbers::pi));
}

TEST(GaussianDiagTest, LogProbIsLogOfProductOfUnivariateDensities) {
  Vec mean(3), log_std(3), action(3);
  mean << 0.5, -1.0, 2.0;
  log_std << -0.3, 0.2, 0.0;
  action << 0.1, -0.4, 2.5;
  double pdf = 1.0;
  for (int j = 0; j < 3; ++j) pdf *= NormalPdf(action[j], mean[j], std::exp(log_std[j]));
  EXPECT_NEAR(GaussianDiagLogProb<double>(mean, log_std, action), std::log(pdf), 1e-12);

  // Batched version, column per sample.
  Mat means(3, 2), actions(3, 2);
  means << mean, mean * 2.0;
  actions << action, -action;
  Vec out(2);
  GaussianDiagLogProbs<double>(means, log_std, actions, out);
  EXPECT_NEAR(out[0], std::log(pdf), 1e-12);
  const Vec m1 = means.col(1), a1 = actions.col(1);
  EXPECT_NEAR(out[1], GaussianDiagLogProb<double>(m1, log_std, a1), 1e-12);
}

TEST(GaussianDiagTest, EntropyIsHalfLogDetOfTwoPiESigma) {
  Vec log_std(4);
  log_std << 0.0, -1.0, 0.5, 0.25;
  double det = 1.0;
  for (int j = 0; j < 4; ++j) det *= std::exp(2.0 * log_std[j]);
  const double closed = 0.5 * std::log(std::pow(2.0 * std::numbers::pi * std::numbers::e, 4) * det);
  EXPECT_NEAR(GaussianDiagEntropy<double>(log_std), closed, 1e-12);
  // Unit Gaussian in one dimension: 0.5 log(2 pi e) = 1.4189385...
  EXPECT_NEAR(GaussianDiagEntropy<double>(Vec::Zero(1)), 1.4189385332046727, 1e-12);
}

TEST(GaussianDiagTest, KlMatchesUnivariateClosedFormAndIsZeroForEqual) {
  Vec mp(1), sp(1), mq(1), sq(1);
  mp << 0.3;
  sp << std::log(0.5);
  mq << -0.2;
  sq << std::log(1.5);
  const double closed =
      std::log(1.5 / 0.5) + (0.25 + 0.25) / (2.0 * 2.25) - 0.5;  // (0.3+0.2)^2 = 0.25
  EXPECT_NEAR(GaussianDiagKl<double>(mp, sp, mq, sq), closed, 1e-12);
  EXPECT_NEAR(GaussianDiagKl<double>(mp, sp, mp, sp), 0.0, 1e-15);
}

TEST(GaussianDiagTest, SamplesHaveTheDistributionsMoments) {
  std::mt19937_64 rng(7);
  Vec mean(2), log_std(2), out(2);
  mean << 1.0, -2.0;
  log_std << std::log(0.5), std::log(2.0);
  const int n = 20000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sumsq = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    GaussianDiagSample<double>(mean, log_std, rng, out);
    sum += out;
    sumsq += out.cwiseAbs2();
  }
  const Eigen::Vector2d m = sum / n;
  const Eigen::Vector2d sd = (sumsq / n - m.cwiseAbs2()).cwiseSqrt();
  EXPECT_NEAR(m[0], 1.0, 0.02);
  EXPECT_NEAR(m[1], -2.0, 0.06);
  EXPECT_NEAR(sd[0], 0.5, 0.02);
  EXPECT_NEAR(sd[1], 2.0, 0.06);
}

}  // namespace
}  // namespace pursuit::learn
