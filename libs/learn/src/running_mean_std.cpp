#include "pursuit/learn/running_mean_std.hpp"

#include <stdexcept>
#include <string>

#include "pursuit/learn/checkpoint_codec.hpp"

namespace pursuit::learn {

RunningMeanStd::RunningMeanStd(Eigen::Index size, RunningMeanStdConfig config)
    : config_(config),
      count_(config.epsilon),
      sum_(Eigen::VectorXd::Zero(size)),
      sumsq_(Eigen::VectorXd::Constant(size, config.epsilon)) {
  Refresh();
}

void RunningMeanStd::Update(const Eigen::Ref<const Eigen::MatrixXd>& batch) {
  if (batch.rows() != Size()) {
    throw std::invalid_argument("RunningMeanStd::Update: samples have " +
                                std::to_string(batch.rows()) + " values, expected " +
                                std::to_string(Size()));
  }
  if (batch.cols() == 0) return;
  sum_ += batch.rowwise().sum();
  sumsq_ += batch.array().square().rowwise().sum().matrix();
  count_ += static_cast<double>(batch.cols());
  Refresh();
}

void RunningMeanStd::UpdateOne(const Eigen::Ref<const Eigen::VectorXd>& x) { Update(x); }

Eigen::VectorXd RunningMeanStd::Normalize(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd out(Size());
  NormalizeInto(x, out);
  return out;
}

void RunningMeanStd::Refresh() {
  mean_ = sum_ / count_;
  std_ = (sumsq_.array() / count_ - mean_.array().square())
             .cwiseMax(config_.min_variance)
             .sqrt()
             .matrix();
  inv_std_ = std_.cwiseInverse();
}

void RunningMeanStd::Serialize(std::ostream& out) const {
  codec::WriteTag(out, "RMSD");
  codec::WritePod<double>(out, count_);
  codec::WriteVector<double>(out, sum_);
  codec::WriteVector<double>(out, sumsq_);
}

void RunningMeanStd::Deserialize(std::istream& in) {
  codec::ExpectTag(in, "RMSD", "observation normaliser");
  const auto count = codec::ReadPod<double>(in, "normaliser count");
  if (!(count > 0.0)) throw CheckpointFormatError("PPO checkpoint: normaliser count is not positive");
  Eigen::VectorXd sum, sumsq;
  codec::ReadVector<double>(in, sum, Size(), "normaliser sum");
  codec::ReadVector<double>(in, sumsq, Size(), "normaliser sum of squares");
  count_ = count;
  sum_ = std::move(sum);
  sumsq_ = std::move(sumsq);
  Refresh();
}

}  // namespace pursuit::learn
