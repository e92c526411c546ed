#include "pursuit/services/report_builder.hpp"

#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/report.hpp"

namespace pursuit::services {

namespace {
nlohmann::json CheckpointJson(const msg::CheckpointReply& reply) {
  return {{"path", reply.path()},
          {"seq", reply.seq()},
          {"sha256", reply.sha256()},
          {"write_s", reply.seconds()},
          {"replay_updates", reply.updates()},
          {"replay_transitions", reply.transitions()},
          {"policy_version", reply.version()}};
}
}  // namespace

ReportBuilder::ReportBuilder(const Experiment& experiment, bool streaming)
    : experiment_(experiment), streaming_(streaming) {}

void ReportBuilder::AddTraining(const TrainingTally& tally, double train_s, uint64_t published,
                                const LearnerWatch& learners, const RunnerCounters& counters) {
  report_["experiment"] = experiment_.name;
  report_["seed"] = experiment_.seed;
  // Steps of committed episodes; a PPO run also learned from the steps of the episodes it
  // stopped at its end (streamed_steps).
  report_["env_steps"] = tally.env_steps;
  if (streaming_) {
    report_["streamed_steps"] = tally.streamed_steps;
    report_["ppo_iterations"] = learners.Sum("ppo_iterations");
    // Acted steps whose outcome never came (an attempt abandoned after a fault): the update
    // that waited for them went on without them.
    report_["ppo_abandoned_steps"] = learners.Sum("ppo_abandoned_steps");
    report_["ppo_expired_updates"] = learners.Sum("ppo_expired_updates");
  }
  report_["episodes"] = tally.episodes_done;
  report_["train_s"] = tally.train_s_before + train_s;
  // In episode-id order: the same run seed gives the same list however many simulators ran it.
  report_["episode_returns"] = nlohmann::json::array();
  for (const auto& [episode, total] : tally.returns) report_["episode_returns"].push_back(total);
  report_["transitions"] = TransitionsJson(tally, published, learners, counters);
}

// Whole-run counts: a resumed run adds what the sessions before it committed (a learner that
// wrote their checkpoint had received every transition they published).
nlohmann::json ReportBuilder::TransitionsJson(const TrainingTally& tally, uint64_t published,
                                              const LearnerWatch& learners,
                                              const RunnerCounters& counters) const {
  nlohmann::json transitions = {
      {"published", tally.published_before + published},
      {"received_by_learners",
       static_cast<double>(tally.published_before * learners.Count()) +
           learners.Sum("transitions_received")},
      {"duplicates_at_learners", learners.Sum("duplicate_transitions")},
      {"learners", learners.Count()},
      {"committed_episodes", tally.committed_before + counters.committed},
      {"failed_episodes", tally.failed_ids.size()},
      {"retried_attempts", counters.retried},
      {"benched_simulators", counters.benched},
      {"duplicates_dropped", counters.duplicates},
      {"late_samples_dropped", counters.stale},
      {"refused_rows", counters.refused},
      {"max_policy_version", counters.max_policy_version},
      {"version_regressions", counters.version_regressions}};
  if (!streaming_) {
    uint64_t sum = 0;
    for (const auto& [episode, n] : tally.lengths) sum += n;
    transitions["sum_of_episode_lengths"] = sum;
  }
  return transitions;
}

void ReportBuilder::AddCheckpoint(const msg::CheckpointReply& reply) {
  report_["checkpoint"] = CheckpointJson(reply);
}

void ReportBuilder::AddCheckpointError(const std::string& what) {
  report_["checkpoint_error"] = what;
}

void ReportBuilder::SetTrainS(double train_s) { report_["train_s"] = train_s; }

void ReportBuilder::AddEvalCurve(nlohmann::json curve) { report_["eval_curve"] = std::move(curve); }

void ReportBuilder::AddSyncReplay(const CheckpointClient* checkpoints) {
  report_["sync_replay"] = {
      {"barriers", checkpoints ? checkpoints->Barriers() : 0},
      {"updates_at_barriers",
       checkpoints ? checkpoints->UpdatesAtBarriers() : nlohmann::json::array()}};
}

void ReportBuilder::AddCheckpoints(const CheckpointClient& checkpoints,
                                   const std::string& directory) {
  report_["checkpoints"] = {{"every_episodes", experiment_.train.checkpoint_every},
                            {"written", checkpoints.Written()},
                            {"failed", checkpoints.Failures()},
                            {"directory", directory}};
}

void ReportBuilder::AddResume(nlohmann::json resumed, const TrainingTally& tally,
                              const RunnerCounters& counters) {
  resumed["episodes_before"] = tally.episodes_done - counters.committed - counters.failed;
  resumed["episodes_this_session"] = counters.committed + counters.failed;
  report_["resumed"] = resumed;
  report_["resumes"] = tally.resumes;  // every resume of the run, this one last
}

void ReportBuilder::Evaluate(transport::Participant& participant, const std::string& client_id,
                             const std::string& checkpoint, const std::atomic<bool>& stop) {
  auto log = core::Logger("coordinator");
  nlohmann::json eval = nlohmann::json::object();
  for (const auto& policy : experiment_.eval.policies) {
    for (const auto& scenario : experiment_.eval.scenarios) {
      if (stop) break;
      log->info("evaluating {} on {}", policy, scenario);
      // The trained behaviour is evaluated from its checkpoint, frozen.
      const std::string spec =
          policy == experiment_.train.behaviour && !checkpoint.empty() ? checkpoint : policy;
      nlohmann::json result;
      try {
        result = RequestEvaluation(
            participant, client_id, spec, scenario, ScenarioOverrides(experiment_, scenario),
            static_cast<uint32_t>(experiment_.eval.episodes),
            static_cast<uint32_t>(experiment_.eval.repeats), core::Mix64(experiment_.seed + 1),
            3600.0, [&stop] { return stop.load(); });
      } catch (const Interrupted&) {  // what was evaluated before stays in the report
        interrupted_at_ = policy + " on " + scenario;
        break;
      }
      result["policy"] = policy;
      eval_by_policy_[policy][scenario] = result;
      if (policy == experiment_.eval.policies.front()) {
        nlohmann::json summary = result;
        summary.erase("trace");
        eval[scenario] = summary;
      }
    }
  }
  report_["eval"] = eval;
}

void ReportBuilder::SetInterrupted(const std::string& phase) {
  report_["interrupted"] = {{"phase", phase}};
  if (!interrupted_at_.empty()) report_["interrupted"]["evaluating"] = interrupted_at_;
}

nlohmann::json ReportBuilder::Write(
    coord::RunDirectory& run, double wall_s,
    const std::function<std::vector<std::string>()>& restarted_services,
    const std::vector<std::vector<double>>& curve) {
  report_["wall_s"] = wall_s;
  if (restarted_services) report_["restarted_services"] = restarted_services();
  nlohmann::json stored = report_;
  stored["eval_by_policy"] = eval_by_policy_;
  for (auto& [policy, scenarios] : stored["eval_by_policy"].items()) {
    for (auto& [scenario, result] : scenarios.items()) result.erase("trace");
  }
  run.WriteReport(stored);
  report_["eval_by_policy"] = eval_by_policy_;  // with traces, for the plots
  WriteHumanReport(run, report_, curve);
  return stored;
}

}  // namespace pursuit::services
