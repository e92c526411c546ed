#include "pursuit/robots/mobile/mobile_rewards.hpp"

namespace pursuit::sim {

RewardTerms WanderRewardTerms(const perception::CarpetGrid& carpet, double t, double r, double T,
                              double R, const MobileRewardWeights& w) {
  double weighted = 0.0, total = 0.0;
  for (int row = 0; row < perception::kCarpetRows; ++row) {
    for (int col = 0; col < perception::kCarpetCols; ++col) {
      weighted += perception::At(carpet, row, col) * (row + 1);
      total += row + 1;
    }
  }
  return {{"carpet", -w.carpet * weighted / total},
          {"forward", w.forward * t},
          {"smooth", -w.smooth * ((T - t) * (T - t) + (R - r) * (R - r))}};
}

RewardTerms ServoRewardTerms(double x, double y, double t, double r, double T, double R,
                             const MobileRewardWeights& w) {
  return {{"position", -w.position * (x * x + y * y)},
          {"energy", -w.energy * (T * T + R * R)},
          {"servo_smooth", -w.servo_smooth * ((T - t) * (T - t) + (R - r) * (R - r))}};
}

double Sum(const RewardTerms& terms) {
  double s = 0.0;
  for (const auto& t : terms) s += t.second;
  return s;
}

}  // namespace pursuit::sim
