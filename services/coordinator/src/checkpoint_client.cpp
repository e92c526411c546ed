#include "pursuit/services/checkpoint_client.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"

namespace pursuit::services {

CheckpointClient::CheckpointClient(transport::Participant& participant,
                                   const std::string& coordinator_id, std::string behaviour,
                                   std::string checkpoint_link,
                                   std::function<uint64_t()> published,
                                   std::function<bool()> give_up)
    : requester_(participant, "pursuit/learner/checkpoint", coordinator_id + "-checkpoint"),
      behaviour_(std::move(behaviour)),
      checkpoint_link_(std::move(checkpoint_link)),
      published_(std::move(published)),
      give_up_(std::move(give_up)) {}

// Asks the learner to write (or restore) a checkpoint; a write first waits for the experience
// the ledger counts and pays the replay debt. Throws with the learner's error.
msg::CheckpointReply CheckpointClient::Call(const msg::CheckpointRequest& request,
                                            double wait_for_service_s,
                                            const std::function<bool()>& give_up) {
  if (!requester_.WaitForService(
          std::chrono::milliseconds(static_cast<int64_t>(wait_for_service_s * 1000.0)))) {
    throw std::runtime_error("no learner answers checkpoint requests on the domain");
  }
  // A restore is idempotent and is sent again every 2 s (for up to 60 s) until a learner answers:
  // requests and replies are volatile, and matching is not symmetric in time. Just after a
  // learner died DDS still matches its endpoints for the participant lease, so the service looks
  // present while the new learner's reader is not matched yet; and our reply reader may know the
  // learner's writer before that writer knows it, so the reply is lost (a restarted coordinator
  // waited 5 s for its first one). A write is sent once and may take long (the learner first
  // pays its replay debt).
  const bool restore = request.restore();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(restore ? 60 : 900);
  std::optional<msg::CheckpointReply> reply;
  while (!reply && std::chrono::steady_clock::now() < deadline) {
    reply = requester_.Call(request, std::chrono::seconds(restore ? 2 : 900), give_up);
    if (!restore || (give_up && give_up())) break;
  }
  const std::string what = restore ? "restore checkpoint from " : "checkpoint ";
  if (!reply) {
    throw std::runtime_error("the learner did not " + std::string(restore ? "restore" : "write") +
                             " checkpoint " + request.path() + " in time");
  }
  if (reply->status() != 0) throw std::runtime_error(what + request.path() + ": " + reply->error());
  return *reply;
}

nlohmann::json CheckpointClient::Restore(const ResumePoint& point, unsigned version_floor) {
  auto log = core::Logger("coordinator");
  msg::CheckpointRequest request;
  request.behaviour(behaviour_);
  request.path(checkpoint_link_);
  request.restore(true);
  request.seq(point.seq);
  request.min_version(version_floor);
  const msg::CheckpointReply reply = Call(request, 15.0, {});
  nlohmann::json resumed = {{"from_checkpoint_seq", reply.seq()},
                            {"checkpoint", reply.path()},
                            {"restored_sha256", reply.sha256()},
                            {"identical", reply.identical()},
                            {"restored_transitions", reply.transitions()},
                            {"restored_updates", reply.updates()},
                            {"restore_s", reply.seconds()},
                            {"resume_s", core::MonotonicSeconds() - point.started_at},
                            {"rejected", point.rejected},
                            {"reason", point.reason}};
  if (!reply.identical()) {
    log->error("the restored learner re-serialises to other bytes than checkpoint {}",
               reply.path());
  }
  log->info("resumed from checkpoint {} ({} transitions, {} updates) in {:.2f} s", reply.seq(),
            reply.transitions(), reply.updates(), resumed["resume_s"].get<double>());
  return resumed;
}

msg::CheckpointRequest CheckpointClient::WriteRequest() const {
  msg::CheckpointRequest request;
  request.behaviour(behaviour_);
  request.path(checkpoint_link_);
  request.expect_transitions(published_());
  return request;
}

msg::CheckpointReply CheckpointClient::Write(const nlohmann::json& ledger,
                                             uint64_t episodes_done, double wait_for_service_s,
                                             uint64_t at_update) {
  msg::CheckpointRequest request = WriteRequest();
  request.ledger(ledger.dump());
  request.at_update(at_update);
  const msg::CheckpointReply reply = Call(request, wait_for_service_s, give_up_);
  written_.push_back({{"seq", reply.seq()},
                      {"episodes_done", episodes_done},
                      {"replay_updates", reply.updates()},
                      {"write_s", reply.seconds()}});
  return reply;
}

void CheckpointClient::Barrier() {
  msg::CheckpointRequest request = WriteRequest();
  request.barrier(true);
  const msg::CheckpointReply reply = Call(request, 15.0, give_up_);
  ++barriers_;
  updates_at_barriers_.push_back(reply.updates());
}

}  // namespace pursuit::services
