// Gradients of the PPO losses against central finite differences (double precision), at a point
// where the clip is inactive for every sample and at one where it is active for some, plus the
// initialisation and forward-pass contracts of PpoNetworks.

#include "pursuit/learn/ppo_networks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pursuit/learn/gaussian_diag.hpp"

namespace pursuit::learn {
namespace {

using Nets = PpoNetworksD;
using Vec = Nets::Vector;
using Mat = Nets::MatrixC;

constexpr double kFdStep = 1e-6;
constexpr double kRelTol = 1e-5;
// Gradient entries smaller than this are compared absolutely (relative error is meaningless
// at zero); 1e-5 relative of a unit-scale loss.
constexpr double kAbsFloor = 1e-3;

PpoNetworkShape SmallShape() {
  PpoNetworkShape s;
  s.observation_size = 5;
  s.action_size = 3;
  s.hidden_sizes = {7, 6};
  return s;
}

struct Batch {
  Mat x, a;
  Vec old_logp, adv, ret;
};

// Random, non-trivial parameters (not the tiny normc(0.01) output) and a batch whose old
// log-probs are the current ones shifted by U(-spread, spread).
Batch MakeBatch(Nets& nets, int n, double spread, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uni(-spread, spread);
  for (Eigen::Index i = 0; i < nets.ParameterCount(); ++i) nets.Parameters()[i] = 0.5 * normal(rng);
  const int k = nets.Shape().action_size;
  Batch b;
  b.x.resize(nets.Shape().observation_size, n);
  b.a.resize(k, n);
  b.adv.resize(n);
  b.ret.resize(n);
  for (Eigen::Index i = 0; i < b.x.size(); ++i) b.x.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < b.a.size(); ++i) b.a.data()[i] = normal(rng);
  for (int i = 0; i < n; ++i) {
    b.adv[i] = normal(rng);
    b.ret[i] = 2.0 * normal(rng);
  }
  b.old_logp.resize(n);
  nets.LogProbs(b.x, b.a, b.old_logp);
  for (int i = 0; i < n; ++i) b.old_logp[i] += uni(rng);
  return b;
}

template <typename LossFn>
double MaxRelError(Nets& nets, const Vec& grad, LossFn loss, Eigen::Index begin, Eigen::Index end,
                   double* max_abs_grad) {
  double worst = 0.0;
  *max_abs_grad = 0.0;
  for (Eigen::Index i = begin; i < end; ++i) {
    const double saved = nets.Parameters()[i];
    nets.Parameters()[i] = saved + kFdStep;
    const double up = loss();
    nets.Parameters()[i] = saved - kFdStep;
    const double down = loss();
    nets.Parameters()[i] = saved;
    const double fd = (up - down) / (2.0 * kFdStep);
    const double err =
        std::abs(fd - grad[i]) / std::max({std::abs(fd), std::abs(grad[i]), kAbsFloor});
    worst = std::max(worst, err);
    *max_abs_grad = std::max(*max_abs_grad, std::abs(grad[i]));
  }
  return worst;
}

// Checks that no sample sits within `margin` of a clip kink, so that finite differences of
// size kFdStep never cross one.
void ExpectAwayFromKinks(Nets& nets, const Batch& b, double clip, double margin) {
  Vec logp(b.x.cols());
  nets.LogProbs(b.x, b.a, logp);
  for (Eigen::Index i = 0; i < logp.size(); ++i) {
    const double r = std::exp(logp[i] - b.old_logp[i]);
    ASSERT_GT(std::abs(r - (1.0 - clip)), margin) << "sample " << i;
    ASSERT_GT(std::abs(r - (1.0 + clip)), margin) << "sample " << i;
  }
}

void CheckPolicyGradient(double spread, double entropy_coeff, bool expect_clipping) {
  Nets nets(SmallShape(), 11);
  const double clip = 0.2;
  Batch b = MakeBatch(nets, 12, spread, 5);
  ExpectAwayFromKinks(nets, b, clip, 1e-3);
  Vec grad = Vec::Zero(nets.ParameterCount());
  const PpoPolicyLossTerms terms =
      nets.PolicyLoss(b.x, b.a, b.old_logp, b.adv, clip, entropy_coeff, &grad);
  if (expect_clipping) {
    EXPECT_GT(terms.clip_fraction, 0.0);
    EXPECT_LT(terms.clip_fraction, 1.0);
  } else {
    EXPECT_EQ(terms.clip_fraction, 0.0);
  }
  auto loss = [&] {
    return nets.PolicyLoss(b.x, b.a, b.old_logp, b.adv, clip, entropy_coeff, nullptr).Total();
  };
  double max_grad = 0.0;
  const double err = MaxRelError(nets, grad, loss, 0, nets.ValueOffset(), &max_grad);
  EXPECT_LT(err, kRelTol);
  EXPECT_GT(max_grad, 1e-2);  // the check is not vacuous
  // The value part is untouched by the policy loss and its finite differences are zero.
  for (Eigen::Index i = nets.ValueOffset(); i < nets.ParameterCount(); ++i) {
    ASSERT_EQ(grad[i], 0.0);
  }
  double unused = 0.0;
  EXPECT_LT(MaxRelError(nets, grad, loss, nets.ValueOffset(), nets.ParameterCount(), &unused),
            kRelTol);
}

TEST(PpoNetworksTest, PolicyGradientMatchesFiniteDifferencesClipInactive) {
  CheckPolicyGradient(/*spread=*/0.1, /*entropy_coeff=*/0.0, /*expect_clipping=*/false);
}

TEST(PpoNetworksTest, PolicyGradientMatchesFiniteDifferencesClipActive) {
  CheckPolicyGradient(/*spread=*/0.6, /*entropy_coeff=*/0.0, /*expect_clipping=*/true);
}

TEST(PpoNetworksTest, PolicyGradientWithEntropyBonusMatchesFiniteDifferences) {
  CheckPolicyGradient(/*spread=*/0.6, /*entropy_coeff=*/0.05, /*expect_clipping=*/true);
}

TEST(PpoNetworksTest, ValueGradientMatchesFiniteDifferences) {
  Nets nets(SmallShape(), 12);
  Batch b = MakeBatch(nets, 12, 0.1, 6);
  Vec grad = Vec::Zero(nets.ParameterCount());
  nets.ValueLoss(b.x, b.ret, &grad);
  auto loss = [&] { return nets.ValueLoss(b.x, b.ret, nullptr); };
  double max_grad = 0.0;
  EXPECT_LT(MaxRelError(nets, grad, loss, nets.ValueOffset(), nets.ParameterCount(), &max_grad),
            kRelTol);
  EXPECT_GT(max_grad, 1e-2);
  for (Eigen::Index i = 0; i < nets.ValueOffset(); ++i) ASSERT_EQ(grad[i], 0.0);
  double unused = 0.0;
  EXPECT_LT(MaxRelError(nets, grad, loss, 0, nets.ValueOffset(), &unused), kRelTol);
}

TEST(PpoNetworksTest, FullLossGradientIsSumOfParts) {
  // What the learner does: both losses write their own part of one gradient vector.
  Nets nets(SmallShape(), 13);
  Batch b = MakeBatch(nets, 9, 0.6, 7);
  ExpectAwayFromKinks(nets, b, 0.2, 1e-3);
  Vec grad = Vec::Constant(nets.ParameterCount(), 123.0);  // stale values must be overwritten
  nets.PolicyLoss(b.x, b.a, b.old_logp, b.adv, 0.2, 0.01, &grad);
  nets.ValueLoss(b.x, b.ret, &grad);
  auto loss = [&] {
    return nets.PolicyLoss(b.x, b.a, b.old_logp, b.adv, 0.2, 0.01, nullptr).Total() +
           nets.ValueLoss(b.x, b.ret, nullptr);
  };
  double max_grad = 0.0;
  EXPECT_LT(MaxRelError(nets, grad, loss, 0, nets.ParameterCount(), &max_grad), kRelTol);
}

TEST(PpoNetworksTest, SurrogateAtOldPolicyIsMinusMeanAdvantage) {
  Nets nets(SmallShape(), 14);
  Batch b = MakeBatch(nets, 8, 0.0, 8);
  const auto terms = nets.PolicyLoss(b.x, b.a, b.old_logp, b.adv, 0.2, 0.0, nullptr);
  EXPECT_NEAR(terms.surrogate, -b.adv.mean(), 1e-12);
  EXPECT_NEAR(terms.approx_kl, 0.0, 1e-12);
  EXPECT_EQ(terms.clip_fraction, 0.0);
}

TEST(PpoNetworksTest, InitialisationIsNormcWithZeroLogStdAndBiases) {
  PpoNetworkShape shape;  // 49 -> 64 -> 64 -> 8 and value 49 -> 64 -> 64 -> 1
  Nets nets(shape, 3);
  EXPECT_EQ(nets.ParameterCount(), (49 * 64 + 64) + (64 * 64 + 64) + (64 * 8 + 8) + 8 +
                                       (49 * 64 + 64) + (64 * 64 + 64) + (64 + 1));
  EXPECT_TRUE(nets.LogStd().isZero());
  const Vec& p = nets.Parameters();
  // Policy layer 1: W1 is 64 x 49 column-major at offset 0; every row has norm 1.
  Eigen::Map<const Mat> w1(p.data(), 64, 49);
  for (int i = 0; i < 64; ++i) EXPECT_NEAR(w1.row(i).norm(), 1.0, 1e-12);
  EXPECT_TRUE(p.segment(64 * 49, 64).isZero());
  // Policy mean layer: rows of norm 0.01.
  const Eigen::Index w3 = (49 * 64 + 64) + (64 * 64 + 64);
  Eigen::Map<const Mat> w3m(p.data() + w3, 8, 64);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(w3m.row(i).norm(), 0.01, 1e-12);
  // Value output layer: norm 1.
  Eigen::Map<const Mat> v3(p.data() + p.size() - 65, 1, 64);
  EXPECT_NEAR(v3.norm(), 1.0, 1e-12);
  // Same seed, same weights; different seed, different weights.
  EXPECT_EQ(Nets(shape, 3).Parameters(), nets.Parameters());
  EXPECT_NE(Nets(shape, 4).Parameters(), nets.Parameters());
}

TEST(PpoNetworksTest, SingleForwardMatchesBatchAndLogProbsMatchClosedForm) {
  PpoNetworksT<float> nets(SmallShape(), 21);
  std::mt19937_64 rng(1);
  std::normal_distribution<float> normal(0.0F, 1.0F);
  Eigen::MatrixXf x(5, 4), a(3, 4);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
  nets.Parameters().segment(nets.LogStdOffset(), 3) << 0.3F, -0.2F, 0.1F;
  const Eigen::MatrixXf means = nets.PolicyMeans(x);
  const Eigen::MatrixXf values = nets.Values(x);
  Eigen::VectorXf logp(4);
  nets.LogProbs(x, a, logp);
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXf xi = x.col(i);
    EXPECT_TRUE(nets.PolicyMeanSingle(xi).isApprox(means.col(i), 1e-5F));
    EXPECT_NEAR(nets.ValueSingle(xi), values(0, i), 1e-5F);
    const Eigen::VectorXf mi = means.col(i), ai = a.col(i);
    const Eigen::VectorXf ls = nets.LogStd();
    EXPECT_NEAR(logp[i], GaussianDiagLogProb<float>(mi, ls, ai), 1e-5F);
  }
}

TEST(PpoNetworksTest, WrongObservationSizeThrows) {
  Nets nets(SmallShape(), 1);
  EXPECT_THROW(nets.PolicyMeans(Mat::Zero(4, 2)), std::invalid_argument);
  EXPECT_THROW(nets.PolicyMeanSingle(Vec::Zero(6)), std::invalid_argument);
}

}  // namespace
}  // namespace pursuit::learn
