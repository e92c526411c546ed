#pragma once
// A hosted learner's counter by name, -1 when it reports none of that name.

#include <string>

#include "pursuit/learn/hosted_learner.hpp"

namespace pursuit::learn {

inline double CounterOf(const HostedLearner& l, const std::string& name) {
  for (const auto& [k, v] : l.Counters()) {
    if (k == name) return v;
  }
  return -1.0;
}

}  // namespace pursuit::learn
