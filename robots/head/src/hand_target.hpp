#pragma once
// A hand-held target: held still at a bearing for hold_s, then moved (instantly) to the next
// bearing of the episode's order; the order cycles if the episode outlasts it.

#include <random>
#include <vector>

#include "head_world.hpp"
#include "pursuit/robots/head/head_config.hpp"

namespace pursuit::sim {

class HandTarget {
 public:
  // Draws the visiting order from `rng` when config.shuffle (bearings must be non-empty).
  HandTarget(const HandTargetConfig& config, std::mt19937_64& rng);

  int IndexAt(double time_s) const;  // position in the visiting order
  double BearingAt(double time_s) const;  // rad
  Vec3 PositionAt(double time_s) const;   // (distance*tan(bearing), height, distance)

 private:
  HandTargetConfig config_;
  std::vector<double> order_rad_;
};

}  // namespace pursuit::sim
