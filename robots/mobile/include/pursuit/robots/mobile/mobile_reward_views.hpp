#pragma once
// Seed 001's reward tables read from the shared observation (mobile_observation.hpp), so that
// each behaviour's learner can learn from every step, whichever behaviour acted (§6):
//
//   "wander"  Table 1 on the step's processed carpet grid and encoder velocities: every step.
//   "servo"   Table 2 on the tracked target's pixel error: only steps that begin with a target
//             tracked. A step at whose end tracking is lost ends the servo episode (the seed's
//             "wandering resumes") and pays the lost penalty.
//
// Unlike the env's own servo reward, which is on the target's true image position, the servo
// view is on the tracked position: the learner's state and its reward then agree.

#include "pursuit/learn/reward_view.hpp"
#include "pursuit/robots/mobile/mobile_config.hpp"

namespace pursuit::robots::mobile {

learn::RewardViews MobileRewardViews(const sim::MobileRewardWeights& weights);

}  // namespace pursuit::robots::mobile
