#include "pursuit/learn/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pursuit::learn {
namespace {

Matrix RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
  return m;
}

// L = sum(R .* Y) + 0.5 sum(Y^2), so dL/dY = R + Y.
double Loss(const Mlp& net, const Matrix& x, const Matrix& r) {
  const Matrix y = net.Forward(x);
  return (r.array() * y.array()).sum() + 0.5 * y.squaredNorm();
}

TEST(Mlp, ShapesAndInitBounds) {
  std::mt19937_64 rng(7);
  const Mlp net(5, 30, 18, rng);
  EXPECT_EQ(net.Inputs(), 5);
  EXPECT_EQ(net.Hidden(), 30);
  EXPECT_EQ(net.Outputs(), 18);
  EXPECT_EQ(net.ParameterCount(), 5 * 30 + 30 + 30 * 18 + 18);
  EXPECT_LE(net.W1().cwiseAbs().maxCoeff(), 1.0 / std::sqrt(5.0));
  EXPECT_LE(net.W2().cwiseAbs().maxCoeff(), 1.0 / std::sqrt(30.0));
  EXPECT_GT(net.W1().cwiseAbs().maxCoeff(), 0.5 / std::sqrt(5.0));  // not all zero / tiny
  std::mt19937_64 same(7);
  EXPECT_EQ(Mlp(5, 30, 18, same).Parameters(), net.Parameters());
  EXPECT_THROW(net.Forward(Matrix::Zero(2, 4)), std::invalid_argument);
}

TEST(Mlp, BatchRowsAreIndependent) {
  std::mt19937_64 rng(3);
  const Mlp net(3, 8, 2, rng);
  const Matrix x = RandomMatrix(4, 3, rng);
  const Matrix y = net.Forward(x);
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const Matrix one = net.Forward(x.row(r));
    EXPECT_NEAR((one - y.row(r)).norm(), 0.0, 1e-14);
  }
}

TEST(Mlp, BackpropMatchesCentralFiniteDifferences) {
  std::mt19937_64 rng(11);
  Mlp net(5, 7, 4, rng);
  const Matrix x = RandomMatrix(3, 5, rng);
  const Matrix r = RandomMatrix(3, 4, rng);
  MlpCache cache;
  const Matrix y = net.Forward(x, &cache);
  const Eigen::VectorXd analytic = net.Backward(cache, r + y).Flatten();

  const Eigen::VectorXd p0 = net.Parameters();
  ASSERT_EQ(analytic.size(), p0.size());
  const double h = 1e-5;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < p0.size(); ++i) {
    Eigen::VectorXd p = p0;
    p[i] += h;
    net.SetParameters(p);
    const double up = Loss(net, x, r);
    p[i] -= 2 * h;
    net.SetParameters(p);
    const double down = Loss(net, x, r);
    const double numeric = (up - down) / (2 * h);
    const double rel =
        std::abs(numeric - analytic[i]) / std::max(std::abs(numeric) + std::abs(analytic[i]), 1e-6);
    worst = std::max(worst, rel);
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(Mlp, SgdStepMovesAgainstTheGradient) {
  std::mt19937_64 rng(5);
  Mlp net(2, 4, 1, rng);
  const Matrix x = RandomMatrix(1, 2, rng);
  MlpCache cache;
  const double y0 = net.Forward(x, &cache)(0, 0);
  // Loss 0.5 (y - 3)^2: one small step must reduce it.
  const MlpGradients g = net.Backward(cache, Matrix::Constant(1, 1, y0 - 3.0));
  const Eigen::VectorXd before = net.Parameters();
  net.SgdStep(g, 0.01);
  EXPECT_NEAR((net.Parameters() - (before - 0.01 * g.Flatten())).norm(), 0.0, 1e-15);
  EXPECT_LT(std::abs(net.Forward(x)(0, 0) - 3.0), std::abs(y0 - 3.0));
}

}  // namespace
}  // namespace pursuit::learn
