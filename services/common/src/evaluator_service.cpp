#include "pursuit/services/evaluator_service.hpp"

#include <algorithm>
#include <cmath>

#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/eval/summary.hpp"
#include "pursuit/learn/policy_registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/head_probe.hpp"
#include "pursuit/services/head_trace.hpp"
#include "pursuit/services/snake_scenario.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

using transport::Purpose;

EvaluatorService::EvaluatorService(transport::Participant& participant, EvaluatorOptions options)
    : participant_(participant),
      id_(options.service_id.empty() ? MakeServiceId("evaluator") : options.service_id),
      options_(options),
      peers_(participant),
      runner_(participant, peers_, RunnerOptions{id_, options.lease_s, 0.0}),
      actions_out_(participant, topics::kAction, Purpose::kControl),
      status_(participant, ServiceIdentity{id_, "evaluator", 0}, [this] { return CountersNow(); }) {
  // Created last: requests may arrive as soon as it exists.
  replier_ = std::make_unique<
      transport::Replier<msg::EvalRequestPubSubType, msg::EvalReportPubSubType>>(
      participant, topics::kEvalService,
      [this](const msg::EvalRequest& r) { return Handle(r); });
  probe_replier_ = std::make_unique<
      transport::Replier<msg::ProbeRequestPubSubType, msg::EvalReportPubSubType>>(
      participant, topics::kProbeService,
      [this](const msg::ProbeRequest& r) { return HandleProbe(r); });
}

EvaluatorService::~EvaluatorService() {
  Stop();
  probe_replier_.reset();
  replier_.reset();
}

msg::EvalReport EvaluatorService::HandleProbe(const msg::ProbeRequest& request) {
  msg::EvalReport report;
  try {
    if (std::find(KnownProbes().begin(), KnownProbes().end(), request.probe()) ==
        KnownProbes().end()) {  // before loading the policy: the name is the likelier mistake
      throw core::UsageError("unknown probe '" + request.probe() +
                             "'; known probes: " + core::JoinNames(KnownProbes()));
    }
    const sim::HeadScenarioConfig scenario =
        BuildHeadScenario("head/swing", request.scenario_yaml(), "scenario overrides");
    auto policy = learn::LoadPolicy(request.policy(), HeadPolicyOptions(scenario),
                                    learn::kHeadObservationSize, 1);
    nlohmann::json result = RunHeadProbe(*policy, request.probe(), scenario);
    result["policy"] = request.policy();
    report.status(0);
    report.result_json(result.dump());
  } catch (const std::exception& e) {
    report.status(1);
    report.error(e.what());
  }
  return report;
}

RunHooks EvaluatorService::ActingHooks() {
  RunHooks hooks;
  // Observations of our episodes are acted on by Run(), on the service's own thread.
  hooks.on_observation = [this](const msg::Observation& o) {
    if (!o.terminal()) observations_in_.Push(msg::Observation(o));
  };
  return hooks;
}

Counters EvaluatorService::CountersNow() const {
  return {{"requests", static_cast<double>(requests_.load())},
          {"episodes", static_cast<double>(episodes_.load())},
          {"actions", static_cast<double>(actions_.load())}};
}

void EvaluatorService::Run() {
  core::Logger("evaluator")->info("{} ready", id_);
  while (!StopRequested()) {
    auto first = observations_in_.Pop(std::chrono::milliseconds(100));
    if (!first) continue;
    std::deque<msg::Observation> batch = observations_in_.Drain();
    batch.push_front(std::move(*first));
    std::lock_guard<std::mutex> lock(policy_mutex_);
    if (!policy_) continue;
    std::vector<const msg::Observation*> rows;
    for (const auto& o : batch) rows.push_back(&o);
    const learn::Matrix out = policy_->Act(ObservationRows(rows, policy_->ObservationSize()));
    for (size_t i = 0; i < rows.size(); ++i) {
      actions_out_.Write(
          MakeAction(*rows[i], out, static_cast<Eigen::Index>(i), policy_name_, policy_->Version()));
      ++actions_;
    }
  }
  status_.PublishNow("stopping");
}

msg::EvalReport EvaluatorService::Answer(nlohmann::json summary, const msg::EvalRequest& request,
                                         uint64_t failed_episodes, nlohmann::json first_trace) {
  summary["scenario"] = request.scenario();
  summary["policy"] = request.policy();
  summary["seed"] = request.seed();
  summary["failed_episodes"] = failed_episodes;
  summary["trace"] = std::move(first_trace);
  msg::EvalReport report;
  report.status(0);
  report.result_json(summary.dump());
  return report;
}

msg::EvalReport EvaluatorService::Handle(const msg::EvalRequest& request) {
  auto log = core::Logger("evaluator");
  ++requests_;
  msg::EvalReport report;
  try {
    if (request.episodes() == 0 || request.repeats() == 0) {
      throw core::UsageError("episodes and repeats must be at least 1");
    }
    if (IsSnakeScenario(request.scenario())) return HandleSnake(request);
    const sim::HeadScenarioConfig scenario =
        BuildHeadScenario(request.scenario(), request.scenario_yaml(), "scenario overrides");
    {
      std::lock_guard<std::mutex> lock(policy_mutex_);
      policy_ = learn::LoadPolicy(request.policy(), HeadPolicyOptions(scenario),
                                  learn::kHeadObservationSize, 1);
      policy_name_ = request.policy();
    }
    log->info("evaluating {} on {}: {} episodes x {} repeats", request.policy(),
              request.scenario(), request.episodes(), request.repeats());
    std::vector<coord::EpisodeSpec> specs;
    std::map<uint64_t, std::pair<uint32_t, uint32_t>> index_of;  // id -> (repeat, episode)
    for (uint32_t r = 0; r < request.repeats(); ++r) {
      for (uint32_t e = 0; e < request.episodes(); ++e) {
        const uint64_t id = next_episode_id_++;
        // Seeds depend only on the request's seed and the episode's index.
        specs.push_back({id, core::EpisodeSeed(request.seed(), r * request.episodes() + e),
                         request.scenario(), request.scenario_yaml(), request.policy()});
        index_of[id] = {r, e};
      }
    }
    const double dt = 1.0 / scenario.control_hz;
    std::vector<std::vector<eval::HeadMetrics>> per_repeat(request.repeats());
    nlohmann::json first_trace;
    uint64_t failed = 0;
    runner_.Run(
        specs,
        [&](coord::CompletedEpisode&& ep) {
          ++episodes_;
          const auto [r, e] = index_of.at(ep.key.episode_id);
          if (ep.failed) {
            ++failed;
            per_repeat[r].push_back(eval::HeadMetrics{});  // counts as unsuccessful
            return;
          }
          const eval::HeadTrace trace = MakeHeadTrace(ep, dt);
          per_repeat[r].push_back(eval::ComputeHeadMetrics(trace));
          if (r == 0 && e == 0) first_trace = TraceToJson(trace);
        },
        StopFlag(), ActingHooks());
    report = Answer(eval::ToJson(eval::SummariseHead(per_repeat)), request, failed,
                    std::move(first_trace));
  } catch (const std::exception& e) {
    log->error("eval request {} from {}: {}", request.request_id(), request.client_id(), e.what());
    report.status(1);
    report.error(e.what());
  }
  return report;
}

}  // namespace pursuit::services
