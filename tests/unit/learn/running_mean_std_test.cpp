// Running observation statistics against batch statistics, clipping and serialisation.

#include "pursuit/learn/running_mean_std.hpp"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "pursuit/core/errors.hpp"

namespace pursuit::learn {
namespace {

Eigen::MatrixXd RandomBatch(int d, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd x(d, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < d; ++i) x(i, j) = 3.0 * i - 2.0 + (0.5 + i) * normal(rng);
  }
  return x;
}

TEST(RunningMeanStdTest, MatchesBatchMeanAndVarianceWithNegligiblePrior) {
  RunningMeanStdConfig config;
  config.epsilon = 1e-12;
  config.min_variance = 1e-12;
  RunningMeanStd rms(3, config);
  const Eigen::MatrixXd x = RandomBatch(3, 1000, 1);
  // In three uneven chunks.
  rms.Update(x.leftCols(100));
  rms.Update(x.middleCols(100, 650));
  rms.Update(x.rightCols(250));
  const Eigen::VectorXd mean = x.rowwise().mean();
  const Eigen::VectorXd var = (x.colwise() - mean).array().square().rowwise().mean();
  EXPECT_NEAR(rms.Count(), 1000.0, 1e-9);
  EXPECT_TRUE(rms.Mean().isApprox(mean, 1e-9));
  EXPECT_TRUE(rms.Std().isApprox(var.cwiseSqrt(), 1e-8));
}

TEST(RunningMeanStdTest, BaselinesPriorAndVarianceFloor) {
  RunningMeanStd rms(2);  // epsilon 1e-2: mean 0, std 1 before any data
  EXPECT_TRUE(rms.Mean().isZero());
  EXPECT_TRUE(rms.Std().isApprox(Eigen::VectorXd::Ones(2)));
  Eigen::MatrixXd x(2, 4);
  x << 1, 1, 1, 1,  //
      2, 4, 2, 4;
  rms.Update(x);
  const double count = 4.01;
  EXPECT_NEAR(rms.Mean()[0], 4.0 / count, 1e-15);
  EXPECT_NEAR(rms.Mean()[1], 12.0 / count, 1e-15);
  const double var1 = (0.01 + 40.0) / count - std::pow(12.0 / count, 2);
  EXPECT_NEAR(rms.Std()[1], std::sqrt(var1), 1e-12);
  // Row 0 is (almost) constant: the variance floor 1e-2 holds std at 0.1.
  EXPECT_NEAR(rms.Std()[0], 0.1, 1e-12);
}

TEST(RunningMeanStdTest, NormalizeClipsAtFive) {
  RunningMeanStd rms(1);
  Eigen::MatrixXd x(1, 3);
  x << -1, 0, 1;
  rms.Update(x);
  Eigen::VectorXd v(1);
  v << 0.5;
  EXPECT_NEAR(rms.Normalize(v)[0], (0.5 - rms.Mean()[0]) / rms.Std()[0], 1e-12);
  v << 1e6;
  EXPECT_EQ(rms.Normalize(v)[0], 5.0);
  v << -1e6;
  EXPECT_EQ(rms.Normalize(v)[0], -5.0);
  // Into a float matrix, column per sample.
  Eigen::MatrixXd batch(1, 2);
  batch << 0.5, 1e6;
  Eigen::MatrixXf out(1, 2);
  rms.NormalizeInto(batch, out);
  EXPECT_NEAR(out(0, 0), rms.Normalize(Eigen::VectorXd::Constant(1, 0.5))[0], 1e-6);
  EXPECT_EQ(out(0, 1), 5.0F);
}

TEST(RunningMeanStdTest, SerializeRoundTripAndSizeCheck) {
  RunningMeanStd rms(3);
  rms.Update(RandomBatch(3, 50, 2));
  std::stringstream ss;
  rms.Serialize(ss);
  RunningMeanStd copy(3);
  copy.Deserialize(ss);
  EXPECT_EQ(copy.Count(), rms.Count());
  EXPECT_EQ(copy.Mean(), rms.Mean());
  EXPECT_EQ(copy.Std(), rms.Std());
  std::stringstream again;
  rms.Serialize(again);
  RunningMeanStd wrong(4);
  EXPECT_THROW(wrong.Deserialize(again), core::UsageError);
  EXPECT_THROW(rms.Update(Eigen::MatrixXd::Zero(2, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace pursuit::learn
