#include "pursuit/learn/wire_fitting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace pursuit::learn {
namespace {

struct Problem {
  Matrix actions;
  Eigen::VectorXd values;
  Eigen::VectorXd u;
};

// Random wires in [-1, 1]^m with values whose gaps are at least `min_gap` (no ties in the max).
Problem RandomProblem(int n, int m, std::mt19937_64& rng, double min_gap = 1e-3) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Problem p{Matrix(n, m), Eigen::VectorXd(n), Eigen::VectorXd(m)};
  for (Eigen::Index i = 0; i < p.actions.size(); ++i) p.actions.data()[i] = unit(rng);
  for (int j = 0; j < m; ++j) p.u[j] = unit(rng);
  bool ok = false;
  while (!ok) {
    for (int i = 0; i < n; ++i) p.values[i] = 2.0 * unit(rng);
    std::vector<double> sorted(p.values.data(), p.values.data() + n);
    std::sort(sorted.begin(), sorted.end());
    ok = true;
    for (int i = 1; i < n; ++i) ok = ok && sorted[i] - sorted[i - 1] > min_gap;
  }
  return p;
}

double RelErr(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(a) + std::abs(b), 1e-8);
}

class WireFitGradients : public ::testing::TestWithParam<double> {};

TEST_P(WireFitGradients, MatchCentralFiniteDifferences) {
  const WireFitParams params{GetParam(), 1e-6};
  std::mt19937_64 rng(1234);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    Problem p = RandomProblem(5, 2, rng);
    const WireFitEvaluation e = WireFitEvaluate(p.actions, p.values, p.u, params);
    ASSERT_NEAR(e.value, WireFitValue(p.actions, p.values, p.u, params), 1e-15);
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd up = p.values, down = p.values;
      up[k] += h;
      down[k] -= h;
      const double numeric =
          (WireFitValue(p.actions, up, p.u, params) - WireFitValue(p.actions, down, p.u, params)) /
          (2 * h);
      EXPECT_LT(RelErr(numeric, e.d_values[k]), 1e-5)
          << "dQ/dq_" << k << (k == e.best ? " (best wire)" : "") << " trial " << trial;
      for (int j = 0; j < 2; ++j) {
        Matrix a_up = p.actions, a_down = p.actions;
        a_up(k, j) += h;
        a_down(k, j) -= h;
        const double num_u = (WireFitValue(a_up, p.values, p.u, params) -
                              WireFitValue(a_down, p.values, p.u, params)) /
                             (2 * h);
        EXPECT_LT(RelErr(num_u, e.d_wire_actions(k, j)), 1e-5)
            << "dQ/du_" << k << "[" << j << "] trial " << trial;
      }
    }
    for (int j = 0; j < 2; ++j) {
      Eigen::VectorXd u_up = p.u, u_down = p.u;
      u_up[j] += h;
      u_down[j] -= h;
      const double numeric = (WireFitValue(p.actions, p.values, u_up, params) -
                              WireFitValue(p.actions, p.values, u_down, params)) /
                             (2 * h);
      EXPECT_LT(RelErr(numeric, e.d_action[j]), 1e-5) << "dQ/du[" << j << "]";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Smoothing, WireFitGradients, ::testing::Values(0.01, 0.5, 0.0));

// Without the max term's derivative the best wire's dQ/dq would be wrong: check the test above
// would catch it (i.e. the term is not negligible for c = 0.5).
TEST(WireFit, MaxTermContributesToTheBestWiresDerivative) {
  std::mt19937_64 rng(99);
  const WireFitParams params{0.5, 1e-6};
  Problem p = RandomProblem(4, 1, rng);
  const WireFitEvaluation e = WireFitEvaluate(p.actions, p.values, p.u, params);
  // Gaskett's formula, treating max_j q_j as a constant: w_k / D + c g_k.
  double den = 0.0;
  Eigen::VectorXd w(4);
  for (int i = 0; i < 4; ++i) {
    w[i] = 1.0 / ((p.actions.row(i).transpose() - p.u).squaredNorm() +
                  params.smoothing * (p.values[e.best] - p.values[i]) + params.epsilon);
    den += w[i];
  }
  const int b = e.best;
  const double g_b = (p.values[b] - e.value) * w[b] * w[b] / den;
  const double without_max = w[b] / den + params.smoothing * g_b;
  EXPECT_GT(std::abs(without_max - e.d_values[b]), 1e-4);
}

TEST(WireFit, MaximumIsTheBestWire) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double c : {0.01, 0.1, 1.0}) {
    const WireFitParams params{c, 1e-6};
    for (int trial = 0; trial < 50; ++trial) {
      const int n = 9;
      Problem p = RandomProblem(n, 1, rng);
      const int best = BestWire(p.values);
      const double q_best = p.values[best];
      // At the best wire's action: every other wire has d_i >= c (q_best - q_i), so
      // |Q(u_best) - q_best| <= (n - 1) eps / c.
      const double at_best =
          WireFitValue(p.actions, p.values, p.actions.row(best).transpose(), params);
      EXPECT_LE(at_best, q_best);
      EXPECT_NEAR(at_best, q_best, (n - 1) * params.epsilon / c);
      // Everywhere else Q is a weighted mean of the q_i: never above q_best.
      double grid_max = -1e9;
      for (int s = 0; s <= 400; ++s) {
        Eigen::VectorXd u(1);
        u[0] = -1.5 + 3.0 * s / 400.0;
        const double q = WireFitValue(p.actions, p.values, u, params);
        EXPECT_LE(q, q_best + 1e-12);
        grid_max = std::max(grid_max, q);
      }
      EXPECT_LE(grid_max, at_best + 1e-12);
    }
  }
}

TEST(WireFit, FarFromAllWiresIsTheMeanValue) {
  Matrix a(3, 1);
  a << -0.5, 0.0, 0.5;
  Eigen::VectorXd q(3);
  q << 1.0, 2.0, 4.0;
  Eigen::VectorXd far(1);
  far[0] = 1e6;
  EXPECT_NEAR(WireFitValue(a, q, far, {0.01, 1e-6}), 7.0 / 3.0, 1e-5);
}

TEST(WireFit, BestWireBreaksTiesByLowestIndexAndRejectsBadSizes) {
  Eigen::VectorXd q(3);
  q << 1.0, 3.0, 3.0;
  EXPECT_EQ(BestWire(q), 1);
  EXPECT_THROW(BestWire(Eigen::VectorXd()), std::invalid_argument);
  EXPECT_THROW(WireFitValue(Matrix::Zero(3, 2), q, Eigen::VectorXd::Zero(1), {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace pursuit::learn
