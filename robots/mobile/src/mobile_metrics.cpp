#include "pursuit/robots/mobile/mobile_metrics.hpp"

#include <cmath>
#include <limits>

#include "pursuit/eval/success.hpp"

namespace pursuit::eval {

MobileEpisodeResult MobileResultOf(const coord::CompletedEpisode& episode, double dt) {
  MobileEpisodeResult r;
  r.success = episode.success && !episode.failed;
  r.total_reward = episode.total_reward;
  r.minutes = episode.rewards.size() * dt / 60.0;
  for (size_t i = 0; i < episode.rewards.size(); ++i) {
    const auto& gt = episode.rewards[i].ground_truth;
    r.distance_m += coord::Lookup(gt, "distance_m", 0.0);
    r.collisions += coord::Lookup(gt, "collided", 0.0) > 0.5 ? 1 : 0;
    r.vetoes += coord::Lookup(gt, "vetoed", 0.0) > 0.5 ? 1 : 0;
    r.reached = static_cast<int>(coord::Lookup(gt, "reached", r.reached));
    if (r.time_to_goal_s < 0 && coord::Lookup(gt, "at_goal", 0.0) > 0.5) {
      r.time_to_goal_s = (i + 1) * dt;
    }
  }
  double change = 0.0;
  int steps = 0;
  for (size_t i = 1; i < episode.transitions.size(); ++i) {
    const auto& a = episode.transitions[i].action;
    const auto& b = episode.transitions[i - 1].action;
    if (a.size() < 2 || b.size() < 2) continue;
    change += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]);
    ++steps;
  }
  r.smoothness = steps > 0 ? change / steps : 0.0;
  return r;
}

nlohmann::json SummariseMobile(const std::vector<std::vector<MobileEpisodeResult>>& per_repeat) {
  std::vector<double> rates;
  double minutes = 0, distance = 0, collisions = 0, vetoes = 0, smooth = 0, ret = 0, reached = 0;
  double goal_time = 0;
  int goals = 0, episodes = 0;
  for (const auto& repeat : per_repeat) {
    int successes = 0;
    for (const auto& e : repeat) {
      successes += e.success ? 1 : 0;
      minutes += e.minutes;
      distance += e.distance_m;
      collisions += e.collisions;
      vetoes += e.vetoes;
      smooth += e.smoothness;
      ret += e.total_reward;
      reached += e.reached;
      if (e.success && e.time_to_goal_s >= 0) {
        goal_time += e.time_to_goal_s;
        ++goals;
      }
      ++episodes;
    }
    rates.push_back(SuccessRate(successes, repeat.size()));
  }
  const SuccessOverRepeats s = SummariseSuccess(rates);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto per_min = [&](double v) { return NumberOrNull(minutes > 0 ? v / minutes : nan); };
  return {{"success_mean", s.mean},
          {"success_std", s.std_dev},
          {"episodes", per_repeat.empty() ? 0 : static_cast<int>(per_repeat.front().size())},
          {"repeats", static_cast<int>(per_repeat.size())},
          {"mean_return", NumberOrNull(episodes > 0 ? ret / episodes : nan)},
          {"distance_per_min", per_min(distance)},
          {"collisions_per_min", per_min(collisions)},
          {"vetoes_per_min", per_min(vetoes)},
          {"smoothness", NumberOrNull(episodes > 0 ? smooth / episodes : nan)},
          {"time_to_goal_s", NumberOrNull(goals > 0 ? goal_time / goals : nan)},
          {"reached_per_min", per_min(reached)}};
}

}  // namespace pursuit::eval
