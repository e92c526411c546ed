#pragma once
// Success over repeats, as the seeds report it (seed 002 §5.4): each repeat's success rate, then
// their mean and population standard deviation (divide by R, not R - 1). Every robot's summary
// uses these; JSON carries non-finite values as null.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <vector>

namespace pursuit::eval {

// successes / episodes; 0 for a repeat without episodes.
double SuccessRate(int successes, std::size_t episodes);

struct SuccessOverRepeats {
  double mean = 0.0;
  double std_dev = 0.0;
};
// Of the per-repeat rates; both 0 when there is no repeat.
SuccessOverRepeats SummariseSuccess(const std::vector<double>& rates);

// `v` as a JSON number, or null when it is NaN or infinite.
nlohmann::json NumberOrNull(double v);

}  // namespace pursuit::eval
