#pragma once
// Seed 001's reward tables as functions of the state after a step and the action. Velocities are
// in units of their action bounds (so T, t in [-1, 1]); pixel errors in image half-sizes.
//
// Table 1, wandering: -sum(C * row) + t - [(T - t)^2 + (R - r)^2]. C is a dissimilarity (0 is
// carpet), so "-sum(C * row)" is largest with the most carpet in view: the sign of the table as
// printed, read with C as the SAD distance the card measures. "row" weighs nearer rows more: row
// i (0 = top) weighs (i + 1), and the sum is divided by the weights' total, so the term is in
// [-weight, 0].
// Table 2, servoing: -x^2 - y^2, -T^2 - R^2, -[(T - t)^2 + (R - r)^2]; no target-velocity term.

#include <utility>
#include <string>
#include <vector>

#include "pursuit/robots/mobile/carpet_grid.hpp"
#include "pursuit/robots/mobile/mobile_config.hpp"

namespace pursuit::sim {

using RewardTerms = std::vector<std::pair<std::string, double>>;

// Terms "carpet", "forward", "smooth" (weighted).
RewardTerms WanderRewardTerms(const perception::CarpetGrid& carpet, double t, double r, double T,
                              double R, const MobileRewardWeights& w);
// Terms "position", "energy", "servo_smooth" (weighted; named apart from Table 1's "smooth",
// since mobile/forage reports both tables' terms).
RewardTerms ServoRewardTerms(double x, double y, double t, double r, double T, double R,
                             const MobileRewardWeights& w);
double Sum(const RewardTerms& terms);

}  // namespace pursuit::sim
