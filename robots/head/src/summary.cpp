#include "pursuit/robots/head/summary.hpp"

#include <cmath>
#include <limits>

#include "pursuit/eval/success.hpp"

namespace pursuit::eval {
namespace {

struct MetricField {
  const char* name;
  double HeadMetrics::*field;
};

constexpr MetricField kHeadMetricFields[] = {
    {"position_bias_px", &HeadMetrics::position_bias_px},
    {"position_std_px", &HeadMetrics::position_std_px},
    {"velocity_bias_pxps", &HeadMetrics::velocity_bias_pxps},
    {"velocity_std_pxps", &HeadMetrics::velocity_std_pxps},
    {"lag_s", &HeadMetrics::lag_s},
    {"settle_s", &HeadMetrics::settle_s},
    {"overshoot_px", &HeadMetrics::overshoot_px},
};

}  // namespace

// episodes is the size of the first repeat (repeats are expected to be equally long); each
// repeat's success rate uses its own size, and a repeat without episodes has rate 0.
ScenarioSummary SummariseHead(const std::vector<std::vector<HeadMetrics>>& per_repeat) {
  ScenarioSummary s;
  s.repeats = static_cast<int>(per_repeat.size());
  s.episodes = per_repeat.empty() ? 0 : static_cast<int>(per_repeat.front().size());

  std::vector<double> rates;
  rates.reserve(per_repeat.size());
  for (const auto& repeat : per_repeat) {
    int successes = 0;
    for (const HeadMetrics& m : repeat) successes += m.success ? 1 : 0;
    rates.push_back(SuccessRate(successes, repeat.size()));
  }
  const SuccessOverRepeats success = SummariseSuccess(rates);
  s.success_mean = success.mean;
  s.success_std = success.std_dev;

  for (const MetricField& f : kHeadMetricFields) {
    double sum = 0.0;
    int count = 0;
    for (const auto& repeat : per_repeat) {
      for (const HeadMetrics& m : repeat) {
        const double v = m.*f.field;
        if (std::isfinite(v)) {
          sum += v;
          ++count;
        }
      }
    }
    s.metrics.emplace_back(f.name, count > 0 ? sum / count
                                             : std::numeric_limits<double>::quiet_NaN());
  }
  return s;
}

nlohmann::json ToJson(const ScenarioSummary& summary) {
  nlohmann::json j = nlohmann::json::object();
  j["success_mean"] = NumberOrNull(summary.success_mean);
  j["success_std"] = NumberOrNull(summary.success_std);
  j["episodes"] = summary.episodes;
  j["repeats"] = summary.repeats;
  for (const auto& [name, value] : summary.metrics) j[name] = NumberOrNull(value);
  return j;
}

}  // namespace pursuit::eval
