#include "pursuit/services/evaluator_service.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <thread>

#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/convert.hpp"
#include "pursuit/services/sample_limits.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

namespace {
// Hands finished episodes on in episode-id order rather than in the order they finish, so that
// an evaluation's sums (floating point) are the same from run to run: an episode that finishes
// before those ahead of it waits here (about as many as there are simulator slots).
class InIdOrder {
 public:
  using Add = std::function<void(coord::CompletedEpisode&&)>;
  InIdOrder(const std::vector<coord::EpisodeSpec>& specs, Add add)
      : specs_(specs), add_(std::move(add)) {}
  void Finished(coord::CompletedEpisode&& ep) {
    const uint64_t id = ep.key.episode_id;
    waiting_.emplace(id, std::move(ep));
    while (next_ < specs_.size()) {
      auto it = waiting_.find(specs_[next_].episode_id);
      if (it == waiting_.end()) break;
      add_(std::move(it->second));
      waiting_.erase(it);
      ++next_;
    }
  }
  // The run ended early (stopped): the rest, in id order.
  void Flush() {
    for (auto& [id, ep] : waiting_) add_(std::move(ep));
    waiting_.clear();
  }

 private:
  const std::vector<coord::EpisodeSpec>& specs_;
  const Add add_;
  std::map<uint64_t, coord::CompletedEpisode> waiting_;
  size_t next_ = 0;
};
}  // namespace

using transport::Purpose;

EvaluatorService::EvaluatorService(transport::Participant& participant, EvaluatorOptions options)
    : id_(options.service_id.empty() ? MakeServiceId("evaluator") : options.service_id),
      options_(options),
      peers_(participant),
      runner_(participant, peers_, RunnerOptions{id_, options.lease_s, 0.0}),
      actions_out_(participant, topics::kActionBatchPrefix, kMaxSimulatorRoutes),
      status_(participant, ServiceIdentity{id_, "evaluator", 0}, [this] { return CountersNow(); }) {
  // Created last: requests may arrive as soon as it exists.
  replier_ =
      std::make_unique<transport::Replier<msg::EvalRequestPubSubType, msg::EvalReportPubSubType>>(
          participant, topics::kEvalService,
          [this](const msg::EvalRequest& r) { return Handle(r); });
  probe_replier_ =
      std::make_unique<transport::Replier<msg::ProbeRequestPubSubType, msg::EvalReportPubSubType>>(
          participant, topics::kProbeService,
          [this](const msg::ProbeRequest& r) { return HandleProbe(r); });
}

EvaluatorService::~EvaluatorService() {
  Stop();
  probe_replier_.reset();
  replier_.reset();
}

namespace {
// Counts a request as being answered for as long as it lives.
struct Answering {
  explicit Answering(std::atomic<int>& count) : count_(count) { ++count_; }
  ~Answering() { --count_; }
  std::atomic<int>& count_;
};
}  // namespace

msg::EvalReport EvaluatorService::HandleProbe(const msg::ProbeRequest& request) {
  const Answering answering(answering_);
  msg::EvalReport report;
  try {
    // The probe's name first: the likelier mistake. Its robot says which scenario it runs on.
    const robots::Robot* robot = robots::Robots().FindForProbe(request.probe());
    if (robot == nullptr) {
      throw core::UsageError("unknown probe '" + request.probe() +
                             "'; known probes: " + core::JoinNames(robots::Robots().Probes()));
    }
    const auto scenario =
        robot->Build(robot->ProbeScenario(), request.scenario_yaml(), "scenario overrides");
    auto policy = robots::MakePolicy(request.policy(), *scenario, robots::Robots());
    nlohmann::json result = robot->RunProbe(*policy, request.probe(), *scenario);
    result["policy"] = request.policy();
    report.status(0);
    report.result_json(result.dump());
  } catch (const std::exception& e) {
    report.status(1);
    report.error(e.what());
  }
  return report;
}

RunHooks EvaluatorService::ActingHooks(learn::Policy& policy, Recording& recording) {
  RunHooks hooks;
  // The observations of our episodes, acted on at once on the request's thread, in one
  // ActionBatch per simulator; the traced episode's images are kept on the way.
  hooks.on_observations = [this, &policy,
                           &recording](const std::deque<msg::ObservationBatch>& batches) {
    std::vector<PendingObservation> rows;
    for (const auto& b : batches) {
      AppendRowsToAnswer(b, rows);
      for (const auto& row : b.rows()) Record(row, recording);
    }
    // The runner took only rows of its open attempts; their features must also fit the policy.
    const auto misfit = [&](const PendingObservation& r) {
      return static_cast<int>(r.row.features().size()) != policy.ObservationSize();
    };
    const auto first_misfit = std::remove_if(rows.begin(), rows.end(), misfit);
    refused_observations_ += static_cast<uint64_t>(rows.end() - first_misfit);
    rows.erase(first_misfit, rows.end());
    if (rows.empty()) return;
    std::vector<const msg::ObservationRow*> acting;
    acting.reserve(rows.size());
    for (const auto& r : rows) acting.push_back(&r.row);
    const learn::Matrix out = policy.Act(ObservationRows(acting, policy.ObservationSize()));
    ActionBatches answer(actions_out_);
    for (size_t i = 0; i < rows.size(); ++i) {
      answer.Add(rows[i],
                 MakeActionRow(*acting[i], out, static_cast<Eigen::Index>(i), policy.Version()));
    }
    actions_ += answer.Send();
    refused_routes_ += answer.Refused();
  };
  return hooks;
}

void EvaluatorService::Record(const msg::ObservationRow& row, Recording& recording) {
  if (row.image().empty() || row.episode_id() != recording.episode_id) return;
  std::string error;
  const auto image = RecordedImage(row, error);
  if (image) recording.images[row.step()] = image->clone();
}

Counters EvaluatorService::CountersNow() const {
  return {{"requests", static_cast<double>(requests_.load())},
          {"episodes", static_cast<double>(episodes_.load())},
          {"actions", static_cast<double>(actions_.load())},
          {"refused_rows", static_cast<double>(runner_.RefusedRows())},
          {"dropped_batches", static_cast<double>(runner_.DroppedBatches())},
          {"refused_observations", static_cast<double>(refused_observations_.load())},
          {"refused_routes", static_cast<double>(refused_routes_.load())},
          {"refused_peers", static_cast<double>(peers_.Refused())}};
}

void EvaluatorService::Run() {
  core::Logger("evaluator")->info("{} ready", id_);
  WaitForStop();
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
  const Answering answering(answering_);
  auto log = core::Logger("evaluator");
  ++requests_;
  msg::EvalReport report;
  try {
    if (request.episodes() == 0 || request.repeats() == 0) {
      throw core::UsageError("episodes and repeats must be at least 1");
    }
    const auto scenario =
        robots::Robots().Build(request.scenario(), request.scenario_yaml(), "scenario overrides");
    const auto policy = robots::MakePolicy(request.policy(), *scenario, robots::Robots());
    log->info("evaluating {} on {}: {} episodes x {} repeats", request.policy(), request.scenario(),
              request.episodes(), request.repeats());
    std::vector<coord::EpisodeSpec> specs;
    std::map<uint64_t, uint32_t> repeat_of;
    for (uint32_t r = 0; r < request.repeats(); ++r) {
      for (uint32_t e = 0; e < request.episodes(); ++e) {
        const uint64_t id = next_episode_id_++;
        // Seeds depend only on the request's seed and the episode's index.
        specs.push_back({id, core::EpisodeSeed(request.seed(), r * request.episodes() + e),
                         request.scenario(), request.scenario_yaml(), request.policy()});
        repeat_of[id] = r;
      }
    }
    // The first episode is traced (with its sensor images where the robot shows them).
    const uint64_t traced = specs.front().episode_id;
    Recording recording;
    if (scenario->RecordsImages()) {
      specs.front().record_images = true;
      recording.episode_id = traced;
    }
    const auto evaluation = scenario->MakeEvaluation(static_cast<int>(request.repeats()));
    nlohmann::json first_trace;
    uint64_t failed = 0;
    InIdOrder in_order(specs, [&](coord::CompletedEpisode&& ep) {
      const auto r = static_cast<int>(repeat_of.at(ep.key.episode_id));
      if (ep.failed) {
        ++failed;
        evaluation->AddFailed(r);  // counts as unsuccessful
        return;
      }
      evaluation->AddEpisode(r, ep);
      if (ep.key.episode_id == traced) first_trace = scenario->Trace(ep, recording.images);
    });
    runner_.Run(
        specs,
        [&](coord::CompletedEpisode&& ep) {
          ++episodes_;
          in_order.Finished(std::move(ep));
        },
        StopFlag(), ActingHooks(*policy, recording));
    in_order.Flush();
    report = Answer(evaluation->Summary(), request, failed, std::move(first_trace));
  } catch (const std::exception& e) {
    log->error("eval request {} from {}: {}", request.request_id(), request.client_id(), e.what());
    report.status(1);
    report.error(e.what());
  }
  return report;
}

}  // namespace pursuit::services
