#include "pursuit/services/eval_curve.hpp"

#include <chrono>
#include <filesystem>
#include <system_error>
#include <thread>

#include "pursuit/core/logging.hpp"
#include "pursuit/core/seeding.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/report.hpp"
#include "pursuit/transport/qos.hpp"

namespace pursuit::services {

EvalCurve::EvalCurve(transport::Participant& participant, std::string client_id,
                     const Experiment& experiment, const core::Stopwatch& wall,
                     const std::atomic<bool>& stop, std::string best_copy_path)
    : participant_(participant),
      client_id_(std::move(client_id)),
      experiment_(experiment),
      wall_(wall),
      stop_(stop),
      best_copy_path_(std::move(best_copy_path)) {}

void EvalCurve::EvaluateAt(const std::string& checkpoint_path, const TrainingTally& tally,
                           const Counters& learner_counters) {
  auto log = core::Logger("coordinator");
  const std::string& scenario = CurveScenario();
  const uint64_t episodes = tally.episodes_done;
  const uint64_t env_steps = tally.env_steps;
  // The pause is timed on the run's own clock from the instant the point is stamped, so the
  // point's train_s can never exceed a train_s read later (a second stopwatch started a moment
  // earlier could, by microseconds).
  const double pause_began_s = wall_.Seconds();
  nlohmann::json point = {{"episodes", episodes},
                          {"env_steps", env_steps},
                          {"train_s", tally.train_s_before + pause_began_s - paused_s_}};
  // The final evaluation's episodes are drawn from seed + 1; keep_best chooses on others, so that
  // the final figure is not the maximum of several noisy draws on the same episodes.
  const uint64_t episode_seed = core::Mix64(experiment_.seed + (experiment_.eval.keep_best ? 2 : 1));
  try {
    nlohmann::json result = RequestEvaluation(
        participant_, client_id_, checkpoint_path, scenario,
        ScenarioOverrides(experiment_, scenario), static_cast<uint32_t>(experiment_.eval.episodes),
        1, episode_seed, 600.0, [this] { return stop_.load(); });
    result.erase("trace");
    point["result"] = result;
    log->info("evaluation after {} episodes ({} steps): {}", episodes, env_steps,
              FormatMetrics(result, scenario));
    if (experiment_.eval.keep_best) KeepIfBest(checkpoint_path, result, episodes, env_steps);
  } catch (const std::exception& e) {  // the run goes on; the point records why it is empty
    log->warn("evaluation after {} episodes failed: {}", episodes, e.what());
    point["error"] = e.what();
  }
  // Nothing changes them during the pause (no episode runs; the checkpoint waited for every
  // transition published), but the heartbeat that reports them may be older than the
  // checkpoint: two heartbeat periods after it, one sent after it has come.
  if (learner_counters) {
    const double wait_s = 2.5 * transport::kHeartbeatPeriodS - (wall_.Seconds() - pause_began_s);
    if (wait_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
    point["learner_counters"] = learner_counters();
  }
  points_.push_back(point);
  paused_s_ += wall_.Seconds() - pause_began_s;
}

void EvalCurve::KeepIfBest(const std::string& checkpoint_path, const nlohmann::json& result,
                           uint64_t episodes, uint64_t env_steps) {
  auto log = core::Logger("coordinator");
  if (!result.contains("success_mean") || !result["success_mean"].is_number()) {
    log->warn("eval.keep_best: the evaluation after {} episodes has no success rate", episodes);
    return;
  }
  const double score = result["success_mean"].get<double>();
  if (!best_.WouldTake(score)) return;  // before copying: best.learner holds the best only
  // The learner's checkpoint store keeps its newest 3: the best is copied out of it, next to the
  // run's report. Where this coordinator cannot read the learner's files (another host), the
  // path is kept as it is and may be gone by the end of the run.
  std::string kept = best_copy_path_;
  std::error_code error;
  const std::string partial = best_copy_path_ + ".partial";
  std::filesystem::copy_file(checkpoint_path, partial,
                             std::filesystem::copy_options::overwrite_existing, error);
  if (!error) std::filesystem::rename(partial, best_copy_path_, error);
  if (error) {
    log->warn("eval.keep_best: could not copy {} to {}: {}; the final evaluation uses it in place",
              checkpoint_path, best_copy_path_, error.message());
    kept = checkpoint_path;
  }
  best_.Offer({kept, score, episodes, env_steps});
  log->info("eval.keep_best: the checkpoint after {} episodes is the best so far (success {})",
            episodes, score);
}

std::string EvalCurve::BestCheckpointPath() const {
  return best_.Best() ? best_.Best()->path : "";
}

const std::string& EvalCurve::CurveScenario() const {
  return experiment_.eval.curve_scenario.empty() ? experiment_.train.scenario
                                                 : experiment_.eval.curve_scenario;
}

nlohmann::json EvalCurve::Json() const {
  nlohmann::json curve = {{"every_episodes", experiment_.eval.every},
                          {"scenario", CurveScenario()},
                          {"points", points_},
                          {"paused_s", paused_s_}};
  robots::Robots()
      .Build(CurveScenario(), ScenarioOverrides(experiment_, CurveScenario()), "run")
      ->DescribeEvalCurve(curve);
  return curve;
}

}  // namespace pursuit::services
