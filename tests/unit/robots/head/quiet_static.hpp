#pragma once
// head/static without camera noise or hand shuffling: the head tests' repeatable scene.

#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim::testing {

inline HeadScenarioConfig QuietStatic() {
  HeadScenarioConfig c = DefaultHeadScenario("head/static");
  c.camera.noise_std = 0.0;
  c.hand.shuffle = false;
  return c;
}

}  // namespace pursuit::sim::testing
