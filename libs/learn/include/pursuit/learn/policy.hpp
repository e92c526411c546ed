#pragma once
// One interface for every way of choosing actions: hand-coded controllers now, WFNN and PPO
// later. Actions are computed for a batch of environments at once (one row per env), because the
// learner service answers all envs whose observations arrived together.

#include <Eigen/Dense>

#include <string>

namespace pursuit::learn {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string Name() const = 0;
  virtual int ObservationSize() const = 0;
  virtual int ActionSize() const = 0;
  // `observations` is n x ObservationSize(); returns n x ActionSize(). Deterministic for
  // hand-coded controllers; learners explore unless exploration is switched off.
  virtual Matrix Act(const Matrix& observations) = 0;
  // Version of the parameters acting now (0 for fixed controllers).
  virtual unsigned Version() const { return 0; }
};

}  // namespace pursuit::learn
