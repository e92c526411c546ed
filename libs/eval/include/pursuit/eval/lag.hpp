#pragma once
// Pursuit lag: how far a follower (a camera angle) trails a leader (a target's bearing).

#include <span>

namespace pursuit::eval {

// Delay (s, sub-step by parabolic interpolation) at which `follower` best matches `leader`
// shifted later in time, searched over [0, max_lag_s]. Both are mean-removed first. NaN when
// either signal is constant.
double EstimateLagSeconds(std::span<const double> leader, std::span<const double> follower,
                          double dt, double max_lag_s);

}  // namespace pursuit::eval
