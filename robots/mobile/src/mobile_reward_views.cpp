#include "pursuit/robots/mobile/mobile_reward_views.hpp"

#include "pursuit/robots/mobile/mobile_observation.hpp"
#include "pursuit/robots/mobile/mobile_rewards.hpp"

namespace pursuit::robots::mobile {

namespace {

bool Tracking(const Eigen::VectorXd& o) { return o[learn::kMobileTracking] > 0.5; }

}  // namespace

learn::RewardViews MobileRewardViews(const sim::MobileRewardWeights& w) {
  learn::RewardViews views;
  views["wander"] = [w](const Eigen::VectorXd& /*o*/, const Eigen::VectorXd& a,
                        const Eigen::VectorXd& next,
                        bool terminated) -> std::optional<learn::ViewedStep> {
    perception::CarpetGrid grid{};
    for (int i = 0; i < perception::kCarpetCells; ++i) grid[i] = next[learn::kMobileGrid + i];
    const double reward = sim::Sum(sim::WanderRewardTerms(grid, next[learn::kMobileT],
                                                          next[learn::kMobileR], a[0], a[1], w));
    return learn::ViewedStep{reward, terminated};
  };
  views["servo"] = [w](const Eigen::VectorXd& o, const Eigen::VectorXd& a,
                       const Eigen::VectorXd& next,
                       bool terminated) -> std::optional<learn::ViewedStep> {
    if (!Tracking(o)) return std::nullopt;  // no target: not a servo step
    if (!Tracking(next)) return learn::ViewedStep{-w.lost, true};
    const double reward = sim::Sum(sim::ServoRewardTerms(
        next[learn::kMobileX], next[learn::kMobileY], next[learn::kMobileT],
        next[learn::kMobileR], a[0], a[1], w));
    return learn::ViewedStep{reward, terminated};
  };
  return views;
}

}  // namespace pursuit::robots::mobile
