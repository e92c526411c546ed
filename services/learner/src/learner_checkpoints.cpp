// The learner service's checkpoint requests: writing a hosted learner's described state with the
// coordinator's ledger into a core::CheckpointStore, and restoring the newest valid one.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <thread>

#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/sha256.hpp"
#include "pursuit/services/learner_service.hpp"

namespace pursuit::services {

namespace {

constexpr int kCheckpointsKept = 3;  // the store keeps the newest 3 checkpoints
// How long a write waits for the transitions the coordinator published before asking.
constexpr double kReceiptWaitS = 60.0;

// The store of a request: the directory of `path` (`<run>/checkpoints/latest` -> checkpoints/).
core::CheckpointStore StoreOf(const msg::CheckpointRequest& request) {
  const std::filesystem::path path(request.path());
  return core::CheckpointStore(path.has_parent_path() ? path.parent_path().string() : ".",
                               kCheckpointsKept, "learner");
}

// Fault injection for the tests of a learner killed while it writes a checkpoint:
// PURSUIT_FAULT_CHECKPOINT_PAUSE=<seq>:<seconds> makes checkpoint <seq> pause that long between
// its parts and its manifest. Unset (always, outside those tests), it does nothing.
std::function<void(uint64_t)> FaultPauseAfterParts() {
  const char* spec = std::getenv("PURSUIT_FAULT_CHECKPOINT_PAUSE");
  if (spec == nullptr || *spec == '\0') return {};
  const std::string s(spec);
  const auto colon = s.find(':');
  if (colon == std::string::npos) return {};
  const uint64_t at_seq = std::strtoull(s.substr(0, colon).c_str(), nullptr, 10);
  const double pause_s = std::strtod(s.substr(colon + 1).c_str(), nullptr);
  return [at_seq, pause_s](uint64_t seq) {
    if (seq != at_seq) return;
    core::Logger("learner")->warn(
        "fault injection: checkpoint {} pauses {:.1f} s before its manifest", seq, pause_s);
    std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
  };
}

std::vector<core::CheckpointPart> Parts(std::string learner, const std::string& ledger) {
  return {{"learner", std::move(learner)}, {"ledger", ledger.empty() ? "{}" : ledger}};
}

void Fill(msg::CheckpointReply& reply, const learn::LearnerState& state, double seconds) {
  reply.status(0);
  reply.updates(state.updates);
  reply.transitions(state.transitions);
  reply.version(state.version);
  reply.seconds(seconds);
}

}  // namespace

msg::CheckpointReply LearnerService::OnCheckpointRequest(const msg::CheckpointRequest& request) {
  ++checkpoint_requests_;
  try {
    return request.restore() ? RestoreCheckpoint(request) : WriteCheckpoint(request);
  } catch (const std::exception& e) {
    msg::CheckpointReply reply;
    reply.status(1);
    reply.error(e.what());
    return reply;
  }
}

LearnerService::Hosted& LearnerService::HostedFor(const std::string& behaviour,
                                                  const char* doing) {
  auto it = learners_.find(behaviour);
  if (it != learners_.end()) return it->second;
  std::vector<std::string> names;
  for (const auto& [name, hosted] : learners_) names.push_back(name);
  throw core::UsageError("learner " + id_ + " cannot " + doing + " behaviour '" + behaviour +
                         "': it hosts no such learner (learners hosted: " +
                         (names.empty() ? std::string("none") : core::JoinNames(names)) + ")");
}

msg::CheckpointReply LearnerService::WriteCheckpoint(const msg::CheckpointRequest& request) {
  Hosted& hosted = HostedFor(request.behaviour(), "checkpoint");
  // Every transition the coordinator published before asking must have arrived.
  const double receipt_until = core::MonotonicSeconds() + kReceiptWaitS;
  while (transitions_.load() < request.expect_transitions() && !StopRequested() &&
         core::MonotonicSeconds() < receipt_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (transitions_.load() < request.expect_transitions()) {
    throw std::runtime_error("only " + std::to_string(transitions_.load()) + " of the " +
                             std::to_string(request.expect_transitions()) +
                             " transitions published arrived within 60 s");
  }
  const learn::LearnerState state = hosted.learner->Checkpoint(
      {request.barrier(), request.at_update()}, [this] { return StopRequested(); });
  const core::Stopwatch watch;
  msg::CheckpointReply reply;
  if (request.barrier()) {  // train.sync_replay: the next batch acts with these weights
    Fill(reply, state, watch.Seconds());
    return reply;
  }
  learn::CheckpointDescription d = origin_;
  const learn::LearnerSpec spec = hosted.learner->Spec();
  d.algorithm = request.behaviour();
  d.observation_size = spec.observation_size;
  d.action_low = spec.action_low;
  d.action_high = spec.action_high;
  const std::string bytes = learn::DescribeCheckpoint(d, state.bytes);
  auto store = StoreOf(request);
  const uint64_t seq = store.Save(Parts(bytes, request.ledger()), FaultPauseAfterParts());
  Fill(reply, state, watch.Seconds());
  reply.path(store.PartPath(seq, "learner"));
  reply.seq(seq);
  reply.sha256(core::Sha256Hex(bytes));
  core::Logger("learner")->info(
      "checkpoint {} written: {} {} updates, {} transitions, {} bytes in {:.3f} s", reply.path(),
      request.behaviour(), state.updates, state.transitions, bytes.size(), reply.seconds());
  return reply;
}

msg::CheckpointReply LearnerService::RestoreCheckpoint(const msg::CheckpointRequest& request) {
  Hosted& hosted = HostedFor(request.behaviour(), "restore");
  const core::Stopwatch watch;
  const auto store = StoreOf(request);
  const auto loaded = store.LoadNewestValid();
  if (!loaded) {
    std::string why;
    for (const auto& w : store.Warnings()) why += "; " + w;
    throw std::runtime_error("no valid checkpoint in " + store.Directory() + why);
  }
  if (request.seq() != 0 && loaded->seq != request.seq()) {
    throw std::runtime_error("the newest valid checkpoint in " + store.Directory() + " is " +
                             std::to_string(loaded->seq) + ", not " +
                             std::to_string(request.seq()) + " as the coordinator read it");
  }
  const std::string file = store.PartPath(loaded->seq, "learner");
  const std::string& bytes = loaded->parts.at("learner");
  learn::LearnerState state;
  std::string again;
  try {
    const learn::DescribedCheckpoint split = learn::SplitCheckpoint(bytes);
    if (split.description && split.description->algorithm != request.behaviour()) {
      throw core::UsageError("a " + split.description->algorithm + " checkpoint, not " +
                             request.behaviour());
    }
    // Counts restart with the restored learner: the episodes committed after the checkpoint run
    // again with their ids and attempt numbers, and must not count as duplicates.
    std::lock_guard<std::mutex> lock(mutex_);
    state = hosted.learner->Restore(std::string(split.learner_bytes), request.min_version());
    again = split.description ? learn::DescribeCheckpoint(*split.description, state.bytes)
                              : state.bytes;
    seen_transitions_.Clear();
    transitions_ = 0;
    hosted.held.clear();  // rows of the episodes of before; they run again
    hosted.held_count = 0;
  } catch (const core::UsageError& e) {  // CheckpointFormatError, or of another algorithm
    throw core::UsageError("checkpoint " + file + ": " + e.what());
  }
  msg::CheckpointReply reply;
  Fill(reply, state, watch.Seconds());
  reply.path(file);
  reply.seq(loaded->seq);
  reply.sha256(core::Sha256Hex(again));
  reply.identical(again == bytes);
  core::Logger("learner")->info(
      "restored checkpoint {}: {} updates, {} transitions, {} bytes in {:.3f} s{}", reply.path(),
      state.updates, state.transitions, bytes.size(), reply.seconds(),
      reply.identical() ? "" : " (re-serialised bytes DIFFER from the loaded ones)");
  return reply;
}

}  // namespace pursuit::services
