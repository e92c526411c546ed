#pragma once
// The mobile robot's observation: one vector with both behaviours' state (seed 001 Tables 1 and
// 2), so that each behaviour's learner can learn from every step whoever acted. Velocities are in
// units of their action bounds, pixel quantities in units of the image's half-width and
// half-height.
//
//   [0, 35)  C: the processed carpet grid, row-major from the top row (carpet_grid.hpp)
//   35, 36   t, r: measured translational and rotational velocity (encoders)
//   37, 38   ts, rs: smoothed traces of the previous executed actions
//   39, 40   x, y: tracked target's pixel error to the goal position (0 when not tracking)
//   41, 42   dx, dy: its pixel velocity, per frame x 10 (0 when not tracking or just acquired)
//   43       tracking: 1 while a target is tracked (target pursuit dominates wandering)

#include <string>
#include <vector>

namespace pursuit::learn {

inline constexpr int kMobileGrid = 0;
inline constexpr int kMobileT = 35;
inline constexpr int kMobileR = 36;
inline constexpr int kMobileTs = 37;
inline constexpr int kMobileRs = 38;
inline constexpr int kMobileX = 39;
inline constexpr int kMobileY = 40;
inline constexpr int kMobileDx = 41;
inline constexpr int kMobileDy = 42;
inline constexpr int kMobileTracking = 43;
inline constexpr int kMobileObservationSize = 44;
inline constexpr double kMobilePixelVelocityScale = 10.0;

// Names of the 44 values ("C0_0" .. "C4_6", "t", "r", "ts", "rs", "x", "y", "dx", "dy",
// "tracking").
std::vector<std::string> MobileObservationNames();

}  // namespace pursuit::learn
