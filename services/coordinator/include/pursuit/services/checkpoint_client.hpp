#pragma once
// A learning run's requests to the learner's checkpoint service: write a checkpoint with the
// coordinator's ledger (Write), restore one to resume a run (Restore), and the sync_replay
// barrier (Barrier: the learner pays its replay debt before the next batch acts). Every write
// and barrier first waits for the experience published so far (expect_transitions), so a
// checkpoint holds every transition its ledger counts. It keeps what report.json's
// "checkpoints" and "sync_replay" sections list: the checkpoints written, the failures, the
// barriers and the replay updates at each.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "pursuit/msg/learnerPubSubTypes.h"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/transport/request_reply.hpp"

namespace pursuit::services {

class CheckpointClient {
 public:
  // `published` reads the transitions published so far; `give_up` ends a wait for a
  // reply: a learner that left the domain, or a stop that waited long enough.
  CheckpointClient(transport::Participant& participant, const std::string& coordinator_id,
                   std::string behaviour, std::string checkpoint_link,
                   std::function<uint64_t()> published, std::function<bool()> give_up);

  // Restores `point`'s checkpoint in the learner (its weight versions continue above
  // `version_floor`); returns report.json's "resumed" entry for it.
  nlohmann::json Restore(const ResumePoint& point, unsigned version_floor);
  // Writes a checkpoint holding `ledger`, taken after `episodes_done` episodes. `at_update`
  // (on-policy learners): the learner as it was right after that update, the batch boundary at
  // which the ledger was taken (0: once its last update is done).
  msg::CheckpointReply Write(const nlohmann::json& ledger, uint64_t episodes_done,
                             double wait_for_service_s, uint64_t at_update = 0);
  void Barrier();
  // A checkpoint that was due and not written (the run went on).
  void CountFailure() { ++failures_; }

  const nlohmann::json& Written() const { return written_; }
  int Failures() const { return failures_; }
  uint64_t Barriers() const { return barriers_; }
  const nlohmann::json& UpdatesAtBarriers() const { return updates_at_barriers_; }

 private:
  using Requester =
      transport::Requester<msg::CheckpointRequestPubSubType, msg::CheckpointReplyPubSubType>;
  // A write request: every transition published so far must be in the learner's buffer.
  msg::CheckpointRequest WriteRequest() const;
  msg::CheckpointReply Call(const msg::CheckpointRequest& request, double wait_for_service_s,
                            const std::function<bool()>& give_up);

  Requester requester_;
  const std::string behaviour_;
  const std::string checkpoint_link_;
  const std::function<uint64_t()> published_;
  const std::function<bool()> give_up_;
  nlohmann::json written_ = nlohmann::json::array();
  int failures_ = 0;
  uint64_t barriers_ = 0;
  nlohmann::json updates_at_barriers_ = nlohmann::json::array();
};

}  // namespace pursuit::services
