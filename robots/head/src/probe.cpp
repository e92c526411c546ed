#include "pursuit/robots/head/probe.hpp"

#include <cmath>
#include <limits>

namespace pursuit::eval {

double PendulumJointAcceleration(double beta_rad, double length_m, double distance_m) {
  const double s = beta_rad * distance_m / length_m;
  return -(kGravity * beta_rad / length_m) * std::sqrt(std::max(0.0, 1.0 - s * s));
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = std::min(a.size(), b.size());
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double ma = 0.0;
  double mb = 0.0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= static_cast<double>(n);
  mb /= static_cast<double>(n);
  double sab = 0.0;
  double saa = 0.0;
  double sbb = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa <= 1e-18 || sbb <= 1e-18) return std::numeric_limits<double>::quiet_NaN();
  return sab / std::sqrt(saa * sbb);
}

double Rmse(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = std::min(a.size(), b.size());
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(n));
}

ProbeFit FitProbe(const std::vector<double>& response, const std::vector<double>& pendulum,
                  const std::vector<double>& static_model) {
  return {Correlation(response, pendulum), Rmse(response, pendulum),
          Correlation(response, static_model), Rmse(response, static_model)};
}

}  // namespace pursuit::eval
