#pragma once
// Implicit-model probes (seed 000 §VI, Figs. 11 and 12): a controller's one-step response to
// synthetic states, compared with what a pendulum and a static target would need.
//
//   joint-position probe: joint velocity, target position and velocity zero; the joint angle
//     beta varies. Joint acceleration = (commanded - initial velocity) / control period.
//     Pendulum model, eq. (1) with its restoring sign: a target at rest in the centre of view
//     at joint angle beta sits at the end of its swing and falls back towards the middle,
//       beta_ddot = -(g beta / l) sqrt(1 - (beta d / l)^2);
//     static model: beta_ddot = 0.
//   target-position probe: joint angle and velocities zero; the target's pixel error varies.
//     Pendulum model as above at the target's bearing; static model: the acceleration of
//     HyDrA's trapezoidal profile controller towards the target (the caller supplies it).

#include <string>
#include <vector>

namespace pursuit::eval {

inline constexpr double kGravity = 9.81;

double PendulumJointAcceleration(double beta_rad, double length_m, double distance_m);

// Pearson correlation; NaN when either series is constant.
double Correlation(const std::vector<double>& a, const std::vector<double>& b);
double Rmse(const std::vector<double>& a, const std::vector<double>& b);

struct ProbeFit {
  double r_pendulum = 0.0;
  double rmse_pendulum = 0.0;
  double r_static = 0.0;     // NaN for the joint-position probe: the static model is constant
  double rmse_static = 0.0;
};

ProbeFit FitProbe(const std::vector<double>& response, const std::vector<double>& pendulum,
                  const std::vector<double>& static_model);

}  // namespace pursuit::eval
