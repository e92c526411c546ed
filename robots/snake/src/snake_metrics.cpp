#include "pursuit/robots/snake/snake_metrics.hpp"

#include <cmath>

#include "pursuit/eval/success.hpp"

namespace pursuit::eval {

SnakeSummary SummariseSnake(const std::vector<std::vector<SnakeEpisodeResult>>& per_repeat) {
  SnakeSummary s;
  s.repeats = static_cast<int>(per_repeat.size());
  s.episodes = per_repeat.empty() ? 0 : static_cast<int>(per_repeat.front().size());

  double length_sum = 0.0;
  double return_sum = 0.0;
  size_t all_episodes = 0;
  s.success_per_repeat.reserve(per_repeat.size());
  for (const auto& repeat : per_repeat) {
    int successes = 0;
    for (const SnakeEpisodeResult& e : repeat) {
      successes += e.success ? 1 : 0;
      length_sum += e.length;
      return_sum += e.total_reward;
    }
    all_episodes += repeat.size();
    s.success_per_repeat.push_back(SuccessRate(successes, repeat.size()));
  }
  const SuccessOverRepeats success = SummariseSuccess(s.success_per_repeat);
  s.success_mean = success.mean;
  s.success_std = success.std_dev;
  if (all_episodes > 0) {
    s.mean_episode_length = length_sum / static_cast<double>(all_episodes);
    s.mean_return = return_sum / static_cast<double>(all_episodes);
  }
  return s;
}

nlohmann::json ToJson(const SnakeSummary& summary) {
  nlohmann::json j = nlohmann::json::object();
  j["success_mean"] = NumberOrNull(summary.success_mean);
  j["success_std"] = NumberOrNull(summary.success_std);
  j["episodes"] = summary.episodes;
  j["repeats"] = summary.repeats;
  j["mean_episode_length"] = NumberOrNull(summary.mean_episode_length);
  j["mean_return"] = NumberOrNull(summary.mean_return);
  nlohmann::json rates = nlohmann::json::array();
  for (double r : summary.success_per_repeat) rates.push_back(NumberOrNull(r));
  j["success_per_repeat"] = std::move(rates);
  return j;
}

}  // namespace pursuit::eval
