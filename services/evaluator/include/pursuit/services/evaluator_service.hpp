#pragma once
// Evaluator service: answers EvalRequest over request/reply. It runs the requested episodes on
// the simulators of the domain, acting itself with the requested policy, frozen (no exploration,
// no learning), and replies with seed 000's metrics aggregated over episodes and repeats, plus
// the trace of the first episode for plots; the scenario's robot (robots::Robots()) computes
// the metrics and the trace. Bad requests (unknown scenario or policy, zero
// episodes) get an error reply that says what is accepted. Probes (pursuit/probe) feed synthetic
// states to a policy and compare its response with a pendulum and a static-target model.

#include <atomic>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "pursuit/learn/policy.hpp"
#include "pursuit/msg/controlPubSubTypes.h"
#include "pursuit/msg/evalPubSubTypes.h"
#include "pursuit/services/action_batches.hpp"
#include "pursuit/services/episode_runner.hpp"
#include "pursuit/services/service.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/transport/request_reply.hpp"

namespace pursuit::services {

struct EvaluatorOptions {
  std::string service_id;
  double lease_s = 15.0;
};

class EvaluatorService final : public Service {
 public:
  EvaluatorService(transport::Participant& participant, EvaluatorOptions options);
  ~EvaluatorService() override;
  void Run() override;
  // While it answers no request: one in flight would be lost.
  bool Restartable() const override { return answering_ == 0; }

  msg::EvalReport Handle(const msg::EvalRequest& request);
  // Implicit-model probe: synthetic states straight to the policy, no simulation.
  msg::EvalReport HandleProbe(const msg::ProbeRequest& request);

 private:
  Counters CountersNow() const;
  // The sensor images of the request's traced episode, by step (they come with its rows).
  struct Recording {
    uint64_t episode_id = 0;
    std::map<uint32_t, cv::Mat> images;
  };
  // Hooks that act with `policy` on the observations of this evaluator's episodes and keep the
  // traced episode's images in `recording`.
  RunHooks ActingHooks(learn::Policy& policy, Recording& recording);
  static void Record(const msg::ObservationRow& row, Recording& recording);
  // The successful answer: `summary` plus the request's identity, the failed episode count and
  // the first episode's trace. Shared by the head and snake evaluations.
  static msg::EvalReport Answer(nlohmann::json summary, const msg::EvalRequest& request,
                                uint64_t failed_episodes, nlohmann::json first_trace);

  std::string id_;
  EvaluatorOptions options_;
  PeerDirectory peers_;
  EpisodeRunner runner_;
  uint64_t next_episode_id_ = 1ULL << 62U;  // apart from training episode ids
  std::atomic<uint64_t> requests_{0};
  std::atomic<int> answering_{0};  // requests being answered now
  std::atomic<uint64_t> episodes_{0};
  std::atomic<uint64_t> actions_{0};
  std::atomic<uint64_t> refused_observations_{0};
  std::atomic<uint64_t> refused_routes_{0};
  transport::RoutedWriters<msg::ActionBatchPubSubType> actions_out_;
  StatusPublisher status_;
  std::unique_ptr<transport::Replier<msg::EvalRequestPubSubType, msg::EvalReportPubSubType>>
      replier_;
  std::unique_ptr<transport::Replier<msg::ProbeRequestPubSubType, msg::EvalReportPubSubType>>
      probe_replier_;
};

}  // namespace pursuit::services
