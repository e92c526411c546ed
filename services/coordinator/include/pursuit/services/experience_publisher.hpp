#pragma once
// A training run's experience out to every learner: committed transitions as Experience samples
// of at most kTransitionsPerExperience (samples stay well under 64 KiB), never dropped (a full
// writer history, i.e. a slow learner, blocks the run instead), counted in Published(). With
// train.sync_replay a batch's episodes are held (Hold) until the batch is done and then go out in
// episode order (PublishHeld), so that the learner trains only between batches and a seed gives
// one run however the episodes interleaved.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/coord/transition_assembler.hpp"
#include "pursuit/msg/experiencePubSubTypes.h"
#include "pursuit/transport/writer.hpp"

namespace pursuit::services {

class ExperiencePublisher {
 public:
  static constexpr size_t kTransitionsPerExperience = 256;

  // `learner_gone` (checked while the writer is full) gives up on a batch, as do `stop` and a
  // domain without learners.
  ExperiencePublisher(transport::Participant& participant, std::string coordinator_id,
                      bool sync_replay, const std::atomic<bool>& stop,
                      std::function<bool()> learner_gone);

  // Experience is volatile: waits (up to `timeout_s`) until `learners` readers are matched.
  void WaitForReaders(size_t learners, double timeout_s);
  void Publish(const std::vector<coord::Transition>& transitions);
  // sync_replay: keeps an episode's transitions for PublishHeld.
  void Hold(uint64_t episode_id, std::vector<coord::Transition>&& transitions);
  // Publishes the held episodes in episode-id order.
  void PublishHeld();
  // Transitions delivered to the writer in this session (read by the status thread too).
  uint64_t Published() const { return published_.load(); }

 private:
  transport::Writer<msg::ExperiencePubSubType> writer_;
  const std::string coordinator_id_;
  const bool sync_replay_;
  const std::atomic<bool>& stop_;
  const std::function<bool()> learner_gone_;
  std::atomic<uint64_t> published_{0};
  uint64_t batch_id_ = 0;
  std::vector<std::pair<uint64_t, std::vector<coord::Transition>>> held_;
};

}  // namespace pursuit::services
