#pragma once
// The mobile robot of seed 001 as a robot package: scenarios mobile/wander, mobile/servo and
// mobile/forage in generated offices (mobile_scenario.hpp), the observation with both behaviours'
// state (mobile_observation.hpp, 44 values), the action (T, R), the hard-wired baselines
// (mobile_controllers.hpp), the seed's wandering and servoing measures (mobile_metrics.hpp) and a
// path plot of a traced episode with the office's obstacles (like the seed's Fig. 5).

#include <memory>

#include "pursuit/robots/robot.hpp"

namespace pursuit::robots::mobile {

std::unique_ptr<Robot> MakeMobileRobot();

}  // namespace pursuit::robots::mobile
