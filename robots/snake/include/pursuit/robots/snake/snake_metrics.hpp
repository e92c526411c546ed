#pragma once
// Seed 002's snake tracking accuracy (§5.4): an assessment is R repeats of N episodes on one
// scenario; an episode is successful when it ends without the failure condition (the head more
// than 15 m from the target), by reaching the track's finish or the 1024-step limit. The answer is
// the mean and standard deviation over repeats of the per-repeat success rate, plus the mean
// episode length and return over all episodes. The same fields as report.json's `eval` entries
// (summary.hpp's head equivalent).

#include <nlohmann/json.hpp>

#include <vector>

namespace pursuit::eval {

// One finished episode, as the runner saw it.
struct SnakeEpisodeResult {
  bool success = false;           // terminated at the finish or truncated at the step limit
  int length = 0;                 // control steps
  double total_reward = 0.0;      // undiscounted sum of rewards (eq. 4.4: metres gained)
  double final_distance_m = 0.0;  // head-to-target distance after the last step
};

struct SnakeSummary {
  double success_mean = 0.0;  // mean over repeats of the success rate, in [0, 1]
  double success_std = 0.0;   // population std over repeats of the rate; 0 for one repeat
  int episodes = 0;           // per repeat (the first repeat's size)
  int repeats = 0;
  double mean_episode_length = 0.0;        // over all episodes of all repeats, steps
  double mean_return = 0.0;                // over all episodes of all repeats
  std::vector<double> success_per_repeat;  // rate of each repeat, in [0, 1]
};

// `per_repeat[r]` holds the episodes of repeat r. success_std is the population standard
// deviation (divide by R, not R - 1) of the R per-repeat rates, as in SummariseHead: seed 002
// §5.4 gives "mean and standard deviation" over 5 repeats of 1000 episodes without saying which
// estimator; with R = 5 the sample std would be sqrt(5/4) = 1.118 times larger. A repeat without
// episodes has rate 0; no repeats or no episodes at all give zeros everywhere.
SnakeSummary SummariseSnake(const std::vector<std::vector<SnakeEpisodeResult>>& per_repeat);

// Keys: success_mean, success_std, episodes (per repeat), repeats, mean_episode_length,
// mean_return, success_per_repeat (array, one rate per repeat). Non-finite numbers become null.
nlohmann::json ToJson(const SnakeSummary& summary);

}  // namespace pursuit::eval
