#include "pursuit/robots/snake/snake_gait.hpp"

#include <cmath>
#include <stdexcept>

namespace pursuit::sim {

double GaitAmplitude(const SlitheringGaitConfig& config, int joint, int joints) {
  return config.amplitude_rad *
         (static_cast<double>(joint) * config.reduction_y / static_cast<double>(joints) +
          config.reduction_z);
}

double GaitBiasOffset(const SlitheringGaitConfig& config, double bias) {
  const double r_min = config.bias_min_radius_m;
  if (std::abs(bias) >= r_min) return config.module_length_m / bias;
  return config.module_length_m * bias / (r_min * r_min);
}

void GaitAngles(const SlitheringGaitConfig& config, double t, double phase,
                const GaitCommand& command, std::span<double> out) {
  const int joints = static_cast<int>(out.size());
  const double offset = GaitBiasOffset(config, command.bias);
  const double ramp = 1.0 - std::exp(config.smoothness_p * t);
  for (int i = 0; i < joints; ++i) {
    const double amplitude = command.amplitude_scale * GaitAmplitude(config, i, joints);
    const double phi = offset + amplitude * std::cos(phase - config.phase_shift_rad * i);
    out[i] = phi * ramp;
  }
  if (joints < 2) return;
  if (config.head_correction == SnakeHeadCorrection::kBodyMeanHeading) {
    // Link k's yaw is the head's minus theta_0 .. theta_{k-1}; the mean over the K + 1 links
    // equals the head's when sum_i (K - i) theta_i = 0.
    double sum = 0.0;
    for (int i = 1; i < joints; ++i) sum += (joints - i) * out[i];
    out[0] = -sum / joints;
  } else if (config.head_correction == SnakeHeadCorrection::kJointMean) {
    double sum = 0.0;
    for (int i = 1; i < joints; ++i) sum += out[i];
    out[0] = -sum / (joints - 1);
  }
}

SlitheringGait::SlitheringGait(SlitheringGaitConfig config, int joints)
    : config_(config), joints_(joints) {
  if (joints < 1) throw std::invalid_argument("SlitheringGait: joints must be >= 1");
}

void SlitheringGait::Reset() {
  time_s_ = 0.0;
  phase_ = 0.0;
}

void SlitheringGait::Advance(double dt, const GaitCommand& command, std::span<double> out) {
  if (static_cast<int>(out.size()) != joints_) {
    throw std::invalid_argument("SlitheringGait::Advance: output size != joints");
  }
  time_s_ += dt;
  phase_ += config_.omega_rad_s * command.frequency_scale * dt;
  GaitAngles(config_, time_s_, phase_, command, out);
}

}  // namespace pursuit::sim
