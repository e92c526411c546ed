#pragma once
// The planar snake of seed 002 as a robot package: scenarios snake/train and snake/eval (their
// tracks and control mode in YAML, snake_scenario.hpp), the observation of §4.1.3 (one-hot red
// pixels of the row above the ground + proprioception, 49 values), the actions of the control
// mode (direct: 8 joint targets; indirect: the gait bias; indirect-plus: bias, frequency and
// amplitude), the gait-steer baseline (indirect modes;
// in indirect-plus at the nominal frequency and amplitude), success rates over repeats, and a
// trajectory plot and video of a traced episode.

#include <memory>

#include "pursuit/robots/robot.hpp"

namespace pursuit::robots::snake {

std::unique_ptr<Robot> MakeSnakeRobot();

}  // namespace pursuit::robots::snake
