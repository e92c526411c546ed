#pragma once
// The active vision head of seed 000 as a robot package: scenarios head/swing (a pendulum) and
// head/static (a hand holding a target still at several bearings), observation
// [theta, theta_dot, x_px, dx_pxps, visible] (seed 000 Fig. 4) from a grey camera image tracked
// by template matching, one action (the joint velocity), baselines tpm and proportional, the
// seed's tracking metrics (lag, bias, settle time, overshoot) and the implicit-model probes.

#include <memory>
#include <string>

#include "pursuit/robots/head/head_config.hpp"
#include "pursuit/robots/robot.hpp"

namespace pursuit::robots::head {

std::unique_ptr<Robot> MakeHeadRobot();

// A hand-coded head controller ("tpm", "proportional") calibrated for `scenario`; throws
// core::UsageError listing the known ones for another name.
std::unique_ptr<learn::Policy> MakeHeadBaseline(const std::string& name,
                                                const sim::HeadScenarioConfig& scenario);

}  // namespace pursuit::robots::head
