#pragma once
// Adam over one flat parameter vector, exactly as OpenAI Baselines' MpiAdam (single process):
//   t += 1
//   a  = stepsize * sqrt(1 - beta2^t) / (1 - beta1^t)
//   m  = beta1 * m + (1 - beta1) * g
//   v  = beta2 * v + (1 - beta2) * g^2
//   x -= a * m / (sqrt(v) + epsilon)
// The step size is an argument of every Step() so a schedule can scale it per iteration.
// Instantiated for float (what the PPO learner trains in, like Baselines' float32) and double
// (tests).

#include <Eigen/Dense>
#include <cstdint>
#include <iosfwd>

namespace pursuit::learn {

struct AdamConfig {
  double beta1 = 0.9;     // first-moment decay (Baselines MpiAdam)
  double beta2 = 0.999;   // second-moment decay
  double epsilon = 1e-8;  // added to sqrt(v)
};

template <typename Scalar>
class AdamT {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  explicit AdamT(Eigen::Index size = 0, AdamConfig config = {});

  // One update of `params` with gradient `grad` (both Size() long) and this step size.
  void Step(Eigen::Ref<Vector> params, const Eigen::Ref<const Vector>& grad, double stepsize);

  Eigen::Index Size() const { return m_.size(); }
  int64_t StepCount() const { return t_; }
  const Vector& FirstMoment() const { return m_; }
  const Vector& SecondMoment() const { return v_; }
  const AdamConfig& Config() const { return config_; }
  void Reset();
  // Sets a state kept elsewhere (the WFNN checkpoint's f64s); throws std::invalid_argument for a
  // negative step count or moments of another size than Size().
  void Restore(int64_t steps, const Vector& m, const Vector& v);

  // Binary state (t, m, v); Deserialize checks the size matches and throws core::UsageError.
  void Serialize(std::ostream& out) const;
  void Deserialize(std::istream& in);

 private:
  AdamConfig config_;
  int64_t t_ = 0;
  Vector m_;
  Vector v_;
};

using Adam = AdamT<double>;
using AdamF = AdamT<float>;

}  // namespace pursuit::learn
