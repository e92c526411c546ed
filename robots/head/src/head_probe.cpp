#include "pursuit/robots/head/head_probe.hpp"

#include <cmath>

#include "pursuit/core/errors.hpp"
#include "pursuit/robots/head/probe.hpp"
#include "pursuit/robots/head/head_controllers.hpp"
#include "pursuit/robots/head/head_scenario.hpp"

namespace pursuit::robots::head {

const std::vector<std::string>& KnownProbes() {
  static const std::vector<std::string> kProbes{"joint-position", "target-position"};
  return kProbes;
}

nlohmann::json RunHeadProbe(learn::Policy& policy, const std::string& probe,
                            const sim::HeadScenarioConfig& scenario) {
  const bool joint = probe == "joint-position";
  if (!joint && probe != "target-position") {
    throw core::UsageError("unknown probe '" + probe +
                           "'; known probes: " + core::JoinNames(KnownProbes()));
  }
  learn::TpmConfig tpm_config;
  tpm_config.head = HeadCalibration(scenario);
  learn::TpmController tpm_controller(tpm_config);
  learn::Policy* tpm = &tpm_controller;
  const double dt = 1.0 / scenario.control_hz;
  const double f = tpm_config.head.focal_px;
  constexpr int kPoints = 41;
  std::vector<double> x;
  std::vector<double> response;
  std::vector<double> pendulum;
  std::vector<double> static_model;
  learn::Matrix obs = learn::Matrix::Zero(kPoints, learn::kHeadObservationSize);
  for (int i = 0; i < kPoints; ++i) {
    const double u = -1.0 + 2.0 * i / (kPoints - 1);
    obs(i, 4) = 1.0;  // the target is visible
    double bearing = 0.0;
    if (joint) {
      bearing = u * 0.5;  // joint angle, rad: the camera looks straight at the target
      obs(i, 0) = bearing;
      x.push_back(bearing);
    } else {
      const double px = u * 60.0;  // target pixel error, camera at rest at 0
      obs(i, 2) = px;
      bearing = std::atan(px / f);
      x.push_back(px);
    }
    pendulum.push_back(eval::PendulumJointAcceleration(bearing, scenario.pendulum.length_m,
                                                       scenario.pendulum.distance_m));
  }
  const learn::Matrix a = policy.Act(obs);
  const learn::Matrix a_tpm = tpm->Act(obs);
  for (int i = 0; i < kPoints; ++i) {
    response.push_back(a(i, 0) / dt);  // initial joint velocity is zero
    static_model.push_back(joint ? 0.0 : a_tpm(i, 0) / dt);
  }
  const eval::ProbeFit fit = eval::FitProbe(response, pendulum, static_model);
  const auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"probe", probe},
          {"x", x},
          {"x_label", joint ? "joint angle (rad)" : "target position (px)"},
          {"acceleration", response},
          {"pendulum", pendulum},
          {"static", static_model},
          {"r_pendulum", num(fit.r_pendulum)},
          {"rmse_pendulum", num(fit.rmse_pendulum)},
          {"r_static", num(fit.r_static)},
          {"rmse_static", num(fit.rmse_static)}};
}

}  // namespace pursuit::robots::head
