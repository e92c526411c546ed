// The swinging target: period of the ODE pendulum and the seeded release.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "pursuit/robots/head/head_env.hpp"
#include "../sim_test_util.hpp"

namespace pursuit::sim {
namespace {

using testing::Step;
using testing::Truth;

HeadScenarioConfig QuietSwing() {
  HeadScenarioConfig c = DefaultHeadScenario("head/swing");
  c.camera.noise_std = 0.0;
  return c;
}

TEST(HeadPendulum, PeriodMatchesTheSimplePendulum) {
  HeadScenarioConfig c = QuietSwing();
  c.episode_s = 11.0;
  HeadEnv env(c);
  env.Reset(7);
  std::vector<double> crossings;  // times of bearing zero crossings, linearly interpolated
  std::vector<double> peaks;      // |bearing| maxima between crossings
  double previous = Truth(env, "target_bearing_rad");
  double peak = std::abs(previous);
  for (int k = 1; k <= env.MaxSteps(); ++k) {
    Step(env, 0.0);
    const double bearing = Truth(env, "target_bearing_rad");
    peak = std::max(peak, std::abs(bearing));
    if ((previous < 0.0) != (bearing < 0.0)) {
      const double frac = previous / (previous - bearing);
      crossings.push_back((k - 1 + frac) * env.ControlPeriod());
      peaks.push_back(peak);
      peak = 0.0;
    }
    previous = bearing;
  }
  ASSERT_GE(crossings.size(), 6U);
  const double period = 2.0 * (crossings.back() - crossings.front()) /
                        static_cast<double>(crossings.size() - 1);
  const double theory = 2.0 * M_PI * std::sqrt(c.pendulum.length_m / 9.81);
  std::printf("pendulum period %.4f s, 2*pi*sqrt(l/g) = %.4f s (%+.2f%%); |bearing| peak "
              "%.4f -> %.4f rad over %.1f s\n",
              period, theory, 100.0 * (period / theory - 1.0), peaks.front(), peaks.back(),
              crossings.back());
  EXPECT_NEAR(period / theory, 1.0, 0.03);
  // Swinging about the anchor below which the target hangs at rest: bearing 0 at rest.
  EXPECT_LT(peaks.back(), peaks.front() + 1e-3);  // damping never adds energy
}

TEST(HeadPendulum, ReleaseAmplitudeIsDrawnFromTheSeed) {
  HeadScenarioConfig c = QuietSwing();
  HeadEnv env(c);
  int positive = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.Reset(seed);
    const double bearing = Truth(env, "target_bearing_rad");
    // Bob x = l sin(phi) at z = d: recover the string angle phi.
    const double phi = std::asin(std::tan(bearing) * c.pendulum.distance_m / c.pendulum.length_m);
    EXPECT_GE(std::abs(phi), (c.pendulum.amplitude_min_deg - 1e-6) * M_PI / 180.0);
    EXPECT_LE(std::abs(phi), (c.pendulum.amplitude_max_deg + 1e-6) * M_PI / 180.0);
    if (phi > 0.0) ++positive;
    env.Reset(seed);
    EXPECT_DOUBLE_EQ(Truth(env, "target_bearing_rad"), bearing);
  }
  EXPECT_GT(positive, 2);
  EXPECT_LT(positive, 18);
}

}  // namespace
}  // namespace pursuit::sim
