#include "pursuit/services/experience_publisher.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

ExperiencePublisher::ExperiencePublisher(transport::Participant& participant,
                                         std::string coordinator_id, bool sync_replay,
                                         const std::atomic<bool>& stop,
                                         std::function<bool()> learner_gone)
    : writer_(participant, topics::kExperience, transport::Purpose::kExperience),
      coordinator_id_(std::move(coordinator_id)),
      sync_replay_(sync_replay),
      stop_(stop),
      learner_gone_(std::move(learner_gone)) {}

void ExperiencePublisher::WaitForReaders(size_t learners, double timeout_s) {
  const double match_until = core::MonotonicSeconds() + timeout_s;
  while (writer_.MatchedReaders() < static_cast<int>(learners) &&
         core::MonotonicSeconds() < match_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void ExperiencePublisher::Publish(const std::vector<coord::Transition>& transitions) {
  auto log = core::Logger("coordinator");
  for (size_t start = 0; start < transitions.size(); start += kTransitionsPerExperience) {
    msg::Experience batch;
    batch.coordinator_id(coordinator_id_);
    batch.batch_id(batch_id_++);
    batch.replay_at_barrier(sync_replay_);
    const size_t end = std::min(transitions.size(), start + kTransitionsPerExperience);
    for (size_t i = start; i < end; ++i) batch.transitions().push_back(ToMsg(transitions[i]));
    if (!writer_.WriteReliably(batch, [&] {
          log->warn("experience writer is full (learner slow or gone); retrying");
          return !stop_ && writer_.MatchedReaders() > 0 && !learner_gone_();
        })) {
      log->error("experience batch {} of {} transitions not delivered: no learner", batch_id_,
                 end - start);
      continue;
    }
    published_ += end - start;
  }
}

void ExperiencePublisher::Hold(uint64_t episode_id, std::vector<coord::Transition>&& transitions) {
  held_.emplace_back(episode_id, std::move(transitions));
}

void ExperiencePublisher::PublishHeld() {
  std::sort(held_.begin(), held_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [episode, transitions] : held_) Publish(transitions);
  held_.clear();
}

}  // namespace pursuit::services
