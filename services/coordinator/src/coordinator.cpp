#include "pursuit/services/coordinator.hpp"

#include <chrono>
#include <filesystem>
#include <thread>

#include "pursuit/coord/run_ledger.hpp"
#include "pursuit/core/checkpoint_store.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/msg/evalPubSubTypes.h"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/services/training_run.hpp"
#include "pursuit/transport/request_reply.hpp"

namespace pursuit::services {

void WaitForServices(const PeerDirectory& peers, const std::vector<std::string>& kinds,
                     double timeout_s, const std::atomic<bool>* stop) {
  const double until = core::MonotonicSeconds() + timeout_s;
  std::vector<std::string> missing;
  do {
    if (stop != nullptr && *stop) throw Interrupted("stopped while waiting for the services");
    missing.clear();
    for (const auto& k : kinds) {
      if (peers.Live(k).empty()) missing.push_back(k);
    }
    if (missing.empty()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (core::MonotonicSeconds() < until);
  std::string refused;
  if (peers.Refused() > 0) {
    refused = "; " + std::to_string(peers.Refused()) +
              " peer(s) were refused for a mismatched message schema";
  }
  // What DDS itself met tells a deaf process (it discovered nobody) from silent peers.
  const auto met = peers.DiscoveredParticipants();
  std::string dds = "; DDS here discovered no other participant on the domain (other DDS profile, "
                    "firewall, or no service started?)";
  if (!met.empty()) {
    dds = "; DDS here discovered " + std::to_string(met.size()) +
          " other participant(s): " + core::JoinNames(met);
  }
  throw std::runtime_error("no live " + core::JoinNames(missing) + " service on the domain after " +
                           std::to_string(static_cast<int>(timeout_s)) + " s" + refused + dds);
}

ResumePoint LoadResumePoint(const std::string& run_dir) {
  ResumePoint point;
  point.started_at = core::MonotonicSeconds();
  const std::string dir = run_dir + "/checkpoints";
  if (!std::filesystem::is_directory(dir)) {
    throw core::UsageError("--resume " + run_dir + ": no checkpoints directory (" + dir +
                           "); only runs of a learning behaviour write checkpoints");
  }
  const core::CheckpointStore store(dir, 3, "learner");
  const auto loaded = store.LoadNewestValid();
  point.rejected = store.Warnings();
  if (!loaded) {
    std::string why = point.rejected.empty() ? " (no checkpoint files)" : "";
    for (const auto& w : point.rejected) why += "\n  rejected: " + w;
    throw core::UsageError("--resume " + run_dir + ": no valid checkpoint in " + dir + why);
  }
  point.seq = loaded->seq;
  point.learner_path = store.PartPath(loaded->seq, "learner");
  const auto ledger = loaded->parts.find("ledger");
  if (ledger == loaded->parts.end()) {
    throw core::UsageError("--resume " + run_dir + ": checkpoint " + std::to_string(loaded->seq) +
                           " has no ledger part (" + store.PartPath(loaded->seq, "ledger") + ")");
  }
  try {
    point.ledger = nlohmann::json::parse(ledger->second);
    (void)coord::RunLedger::FromJson(point.ledger);  // every field a resume reads
  } catch (const std::exception& e) {
    throw core::UsageError("--resume " + run_dir + ": ledger " +
                           store.PartPath(loaded->seq, "ledger") + " is unusable: " + e.what());
  }
  for (const auto& w : point.rejected) core::Logger("coordinator")->warn("resume: {}", w);
  return point;
}

nlohmann::json RequestEvaluation(transport::Participant& participant, const std::string& client_id,
                                 const std::string& policy, const std::string& scenario,
                                 const std::string& scenario_yaml, uint32_t episodes,
                                 uint32_t repeats, uint64_t seed, double timeout_s,
                                 const std::function<bool()>& give_up) {
  transport::Requester<msg::EvalRequestPubSubType, msg::EvalReportPubSubType> requester(
      participant, topics::kEvalService, client_id);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (!requester.WaitForService(std::chrono::milliseconds(100))) {
    if (give_up && give_up()) throw Interrupted("stopped before the evaluator answered");
    if (std::chrono::steady_clock::now() >= until) {
      throw std::runtime_error("no evaluator answers on the domain");
    }
  }
  msg::EvalRequest request;
  request.policy(policy);
  request.scenario(scenario);
  request.scenario_yaml(scenario_yaml);
  request.episodes(episodes);
  request.repeats(repeats);
  request.seed(seed);
  const auto reply = requester.Call(
      request, std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000.0)), give_up);
  if (!reply && give_up && give_up()) {
    throw Interrupted("stopped while evaluating " + policy + " on " + scenario);
  }
  if (!reply) {
    throw std::runtime_error("the evaluator did not answer within " +
                             std::to_string(static_cast<int>(timeout_s)) + " s");
  }
  if (reply->status() != 0) throw core::UsageError(reply->error());
  return nlohmann::json::parse(reply->result_json());
}

nlohmann::json RunTraining(transport::Participant& participant, const Experiment& experiment,
                           coord::RunDirectory& run, const CoordinatorOptions& options,
                           const std::atomic<bool>& stop) {
  return TrainingRun(participant, experiment, run, options, stop).Run();
}

}  // namespace pursuit::services
