#include "pursuit/learn/adam.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "pursuit/learn/checkpoint_codec.hpp"

namespace pursuit::learn {

template <typename Scalar>
AdamT<Scalar>::AdamT(Eigen::Index size, AdamConfig config)
    : config_(config), m_(Vector::Zero(size)), v_(Vector::Zero(size)) {}

template <typename Scalar>
void AdamT<Scalar>::Reset() {
  t_ = 0;
  m_.setZero();
  v_.setZero();
}

template <typename Scalar>
void AdamT<Scalar>::Restore(int64_t steps, const Vector& m, const Vector& v) {
  if (steps < 0) throw std::invalid_argument("negative step count " + std::to_string(steps));
  if (m.size() != m_.size() || v.size() != v_.size()) {
    throw std::invalid_argument("moments of " + std::to_string(m.size()) + "/" +
                                std::to_string(v.size()) + " values, the optimiser has " +
                                std::to_string(m_.size()));
  }
  t_ = steps;
  m_ = m;
  v_ = v;
}

template <typename Scalar>
void AdamT<Scalar>::Step(Eigen::Ref<Vector> params, const Eigen::Ref<const Vector>& grad,
                         double stepsize) {
  if (params.size() != m_.size() || grad.size() != m_.size()) {
    throw std::invalid_argument("Adam::Step: parameter/gradient size " +
                                std::to_string(params.size()) + "/" + std::to_string(grad.size()) +
                                " but the optimiser has " + std::to_string(m_.size()));
  }
  ++t_;
  const double t = static_cast<double>(t_);
  const auto a = static_cast<Scalar>(stepsize * std::sqrt(1.0 - std::pow(config_.beta2, t)) /
                                     (1.0 - std::pow(config_.beta1, t)));
  const auto b1 = static_cast<Scalar>(config_.beta1);
  const auto b2 = static_cast<Scalar>(config_.beta2);
  const auto eps = static_cast<Scalar>(config_.epsilon);
  m_.array() = b1 * m_.array() + (Scalar(1) - b1) * grad.array();
  v_.array() = b2 * v_.array() + (Scalar(1) - b2) * grad.array().square();
  params.array() -= a * m_.array() / (v_.array().sqrt() + eps);
}

template <typename Scalar>
void AdamT<Scalar>::Serialize(std::ostream& out) const {
  codec::WriteTag(out, "ADAM");
  codec::WritePod<int64_t>(out, t_);
  codec::WriteVector<Scalar>(out, m_);
  codec::WriteVector<Scalar>(out, v_);
}

template <typename Scalar>
void AdamT<Scalar>::Deserialize(std::istream& in) {
  codec::ExpectTag(in, "ADAM", "Adam optimiser state");
  const auto t = codec::ReadPod<int64_t>(in, "Adam step count");
  if (t < 0) throw CheckpointFormatError("PPO checkpoint: negative Adam step count");
  Vector m, v;
  codec::ReadVector<Scalar>(in, m, m_.size(), "Adam first moment");
  codec::ReadVector<Scalar>(in, v, v_.size(), "Adam second moment");
  t_ = t;
  m_ = std::move(m);
  v_ = std::move(v);
}

template class AdamT<float>;
template class AdamT<double>;

}  // namespace pursuit::learn
