#include "pursuit/eval/success.hpp"

#include <cmath>

namespace pursuit::eval {

double SuccessRate(int successes, std::size_t episodes) {
  return episodes == 0 ? 0.0 : static_cast<double>(successes) / static_cast<double>(episodes);
}

SuccessOverRepeats SummariseSuccess(const std::vector<double>& rates) {
  SuccessOverRepeats s;
  if (rates.empty()) return s;
  double sum = 0.0;
  for (double r : rates) sum += r;
  const auto n = static_cast<double>(rates.size());
  s.mean = sum / n;
  double ss = 0.0;
  for (double r : rates) ss += (r - s.mean) * (r - s.mean);
  s.std_dev = std::sqrt(ss / n);
  return s;
}

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace pursuit::eval
