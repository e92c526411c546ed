#include "pursuit/services/learner_watch.hpp"

#include "pursuit/core/clock.hpp"

namespace pursuit::services {

LearnerWatch::LearnerWatch(const PeerDirectory& peers, bool learning)
    : peers_(peers), learning_(learning) {}

void LearnerWatch::Enrol() {
  for (const auto& l : peers_.Live("learner")) ids_.insert(l.service_id());
}

double LearnerWatch::Sum(const std::string& counter) const {
  double total = 0.0;
  for (const auto& s : peers_.Live("learner")) total += CounterValue(s, counter, 0);
  return total;
}

std::map<std::string, double> LearnerWatch::Sums() const {
  std::map<std::string, double> sums;
  for (const auto& s : peers_.Live("learner")) {
    for (const auto& c : s.counters()) sums[c.name()] += c.value();
  }
  return sums;
}

void LearnerWatch::Start() {
  for (const auto& l : ids_) last_live_[l] = core::MonotonicSeconds();
}

bool LearnerWatch::Lost() {
  const double now = core::MonotonicSeconds();
  if (!learning_ || !lost_.empty() || now < next_check_) return !lost_.empty();
  next_check_ = now + 0.2;
  for (const auto& l : peers_.Live("learner")) {
    auto it = last_live_.find(l.service_id());
    if (it != last_live_.end()) it->second = now;
  }
  for (const auto& [l, last] : last_live_) {
    if (now - last > kLearnerSilenceS) lost_ = l;
  }
  return !lost_.empty();
}

}  // namespace pursuit::services
