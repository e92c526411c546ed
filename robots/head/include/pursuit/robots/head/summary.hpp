#pragma once
// Aggregation over episodes and repeats into the fields every eval answer and report.json use:
// success_mean, success_std (over repeats of the per-repeat success rate), episodes, repeats,
// and the mean of each metric over all episodes (NaN-valued episodes skipped; null in JSON when
// none has a value).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "pursuit/robots/head/head_metrics.hpp"

namespace pursuit::eval {

struct ScenarioSummary {
  int episodes = 0;  // per repeat
  int repeats = 0;
  double success_mean = 0.0;
  double success_std = 0.0;
  std::vector<std::pair<std::string, double>> metrics;  // name -> mean, fixed order
};

// `per_repeat[r][e]` is episode e of repeat r.
ScenarioSummary SummariseHead(const std::vector<std::vector<HeadMetrics>>& per_repeat);

nlohmann::json ToJson(const ScenarioSummary& summary);

}  // namespace pursuit::eval
