#pragma once
// Running observation normalisation as in Baselines PPO1 (baselines/common/mpi_running_mean_std):
// running sums in double precision,
//   sum = 0, sumsq = epsilon, count = epsilon        (a weak prior: mean 0, variance 1)
//   Update(batch):  sum += sum_i x_i,  sumsq += sum_i x_i^2,  count += n
//   mean = sum / count,  std = sqrt(max(sumsq / count - mean^2, min_variance))
// and the policy sees clip((x - mean) / std, -clip, clip) (MlpPolicy's obz, clip 5).
// Mean and 1/std are cached after every Update so normalising costs one fused multiply-add.

#include <Eigen/Dense>
#include <iosfwd>

namespace pursuit::learn {

struct RunningMeanStdConfig {
  double epsilon = 1e-2;       // prior count and prior sum of squares (Baselines: 1e-2)
  double min_variance = 1e-2;  // variance floor (Baselines: 1e-2, i.e. std >= 0.1)
  double clip = 5.0;           // normalised values are clipped to +-clip (MlpPolicy: 5)
};

class RunningMeanStd {
 public:
  explicit RunningMeanStd(Eigen::Index size = 0, RunningMeanStdConfig config = {});

  // Adds the columns of `batch` (size x n), one sample per column.
  void Update(const Eigen::Ref<const Eigen::MatrixXd>& batch);
  // Adds one sample.
  void UpdateOne(const Eigen::Ref<const Eigen::VectorXd>& x);

  Eigen::Index Size() const { return sum_.size(); }
  double Count() const { return count_; }
  const Eigen::VectorXd& Mean() const { return mean_; }
  const Eigen::VectorXd& Std() const { return std_; }
  const Eigen::VectorXd& InverseStd() const { return inv_std_; }
  const RunningMeanStdConfig& Config() const { return config_; }

  // clip((x - mean) / std, -clip, clip) per column of `x` (size x n), written into `out` (any
  // scalar type, same shape).
  template <typename Derived, typename OutDerived>
  void NormalizeInto(const Eigen::MatrixBase<Derived>& x,
                     const Eigen::MatrixBase<OutDerived>& out) const {
    const auto c = config_.clip;
    auto& o = const_cast<Eigen::MatrixBase<OutDerived>&>(out);
    o = ((x.template cast<double>().array().colwise() - mean_.array()).colwise() * inv_std_.array())
            .cwiseMax(-c)
            .cwiseMin(c)
            .matrix()
            .template cast<typename OutDerived::Scalar>();
  }
  Eigen::VectorXd Normalize(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  // Binary state (count, sum, sumsq); Deserialize checks the size and throws core::UsageError.
  void Serialize(std::ostream& out) const;
  void Deserialize(std::istream& in);

 private:
  void Refresh();

  RunningMeanStdConfig config_;
  double count_ = 0.0;
  Eigen::VectorXd sum_;
  Eigen::VectorXd sumsq_;
  Eigen::VectorXd mean_;
  Eigen::VectorXd std_;
  Eigen::VectorXd inv_std_;
};

}  // namespace pursuit::learn
