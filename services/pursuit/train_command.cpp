#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "pursuit/coord/run_directory.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/learn/learners.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/report.hpp"
#include "pursuit/services/service_supervisor.hpp"

namespace pursuit::cli {

// Domains 200-232 are kept for runs that start their own services; the tests use fixed domains
// below 200, so a test never meets a user's run (which corrupted a run once: its learner took
// the test's experience).
int PrivateDomain() { return 200 + static_cast<int>(::getpid() % 33); }

namespace {
// A run whose learner dies goes on from its newest valid checkpoint once a learner is back, as
// `pursuit train --resume` would (episodes committed after that checkpoint run again), when
// someone brings learners back: pursuit train itself with --restart-failed, or whoever runs the
// attached services. Otherwise, and for runs that cannot resume, the loss ends the run with an
// error that says how to continue it.
nlohmann::json RunSurvivingLearnerLoss(transport::Participant& participant,
                                       const services::Experiment& experiment,
                                       coord::RunDirectory& run,
                                       services::CoordinatorOptions& options,
                                       const std::atomic<bool>& stop, bool learners_come_back) {
  constexpr int kMaxSessions = 10;
  auto log = core::Logger("pursuit");
  for (int session = 1;; ++session) {
    try {
      return services::RunTraining(participant, experiment, run, options, stop);
    } catch (const services::LearnerLost& lost) {
      const std::string how = "; continue it with: pursuit train --resume " + run.Path();
      if (stop) throw;
      if (!services::IsLearningBehaviour(experiment.train.behaviour)) {
        throw std::runtime_error(std::string(lost.what()) + "; a " + experiment.train.behaviour +
                                 " run learns nothing and has no checkpoint to continue from");
      }
      if (!learners_come_back) {
        throw std::runtime_error(std::string(lost.what()) +
                                 "; give --restart-failed to restart it" + how);
      }
      if (session >= kMaxSessions) {
        throw std::runtime_error(std::string(lost.what()) + "; the learner was lost " +
                                 std::to_string(session) + " times" + how);
      }
      options.version_floor = std::max(options.version_floor, lost.LastVersion());
      try {
        options.resume = services::LoadResumePoint(run.Path());
      } catch (const core::UsageError& e) {
        throw std::runtime_error(std::string(lost.what()) +
                                 "; the run has no checkpoint to continue from yet (" + e.what() +
                                 "); start it again");
      }
      options.resume->started_at = core::MonotonicSeconds();
      options.resume->reason = lost.what();
      log->warn("{}; the run continues from checkpoint {} once a learner is back", lost.what(),
                options.resume->seq);
    }
  }
}
}  // namespace

void AddTrainOptions(CLI::App& cmd, TrainArgs& args) {
  cmd.add_option("experiment", args.experiment,
                 "experiment YAML, e.g. deploy/experiments/head-tpm.yaml (not with --resume)");
  cmd.add_option("--resume", args.resume,
                 "continue the run in this run directory from its newest valid checkpoint, with "
                 "its config.yaml and any --set (e.g. --set train.episodes=160)");
  cmd.add_option("--out", args.out, "run directory (default: runs/<experiment>-<timestamp>)");
  cmd.add_option("--set", args.sets, "override a YAML key: --set train.episodes=8 (repeatable)");
  cmd.add_flag("--attach", args.attach,
               "use the services already on --domain instead of starting them");
  cmd.add_flag("--restart-failed", args.restart_failed,
               "restart a local service that dies during the run (a lost learner's run "
               "continues from its newest checkpoint); not with --attach");
  services::AddCommonFlags(cmd, args.flags);
  cmd.callback([&cmd, &args] { args.domain_given = cmd.count("--domain") > 0; });
}

namespace {
// The experiment file to run: the one given, or a resumed run directory's config.yaml. Throws
// core::UsageError for arguments that do not go together.
std::string ExperimentFileOf(const TrainArgs& args) {
  const bool resume = !args.resume.empty();
  if (resume == !args.experiment.empty()) {
    throw core::UsageError(resume ? "give either an experiment or --resume <run-dir>, not both"
                                  : "give an experiment YAML, or --resume <run-dir>");
  }
  std::string experiment_file = args.experiment;
  if (resume) {
    if (!args.out.empty()) {
      throw core::UsageError("--out with --resume: a resumed run stays in its run directory");
    }
    if (!std::filesystem::is_directory(args.resume)) {
      throw core::UsageError("--resume " + args.resume + ": no such run directory");
    }
    experiment_file = args.resume + "/config.yaml";
    if (!std::filesystem::is_regular_file(experiment_file)) {
      throw core::UsageError("--resume " + args.resume +
                             ": no config.yaml in it (not a run directory of pursuit train)");
    }
  }
  if (args.restart_failed && args.attach) {
    throw core::UsageError(
        "--restart-failed restarts the services pursuit train starts; attached services are "
        "restarted by whoever runs them (deploy/systemd's units restart on failure)");
  }
  return experiment_file;
}

// --resume's checkpoint, its resume begun at `started`.
services::ResumePoint ResumePointOf(const TrainArgs& args, const services::Experiment& experiment,
                                    double started) {
  if (!services::IsLearningBehaviour(experiment.train.behaviour)) {
    throw core::UsageError("--resume " + args.resume + ": the run trains " +
                           experiment.train.behaviour + ", which learns nothing; resuming " +
                           "supports the runs of a learner (" +
                           core::JoinNames(learn::LearnerNames()) + ")");
  }
  services::ResumePoint point = services::LoadResumePoint(args.resume);
  point.started_at = started;
  core::Logger("pursuit")->info("resuming {} from checkpoint {} ({} episodes done)",
                                args.resume, point.seq, point.ledger.value("episodes_done", 0));
  return point;
}

// Every service of the run as a local process (the embedded default; not with --attach).
std::unique_ptr<services::ServiceSupervisor> StartLocalServices(
    const TrainArgs& args, const services::Experiment& experiment, coord::RunDirectory& run,
    int domain, const std::string& out) {
  services::LocalServices local;
  local.simulators = experiment.services.simulators;
  local.slots = experiment.services.slots;
  local.lanes = experiment.services.lanes;
  local.stepping_threads = experiment.services.stepping_threads;
  local.extracting_threads = experiment.services.extracting_threads;
  local.evaluator = !experiment.eval.scenarios.empty();
  local.learner_args = {"--experiment", run.File("config.yaml")};
  auto supervisor = std::make_unique<services::ServiceSupervisor>(
      services::LocalServiceCommands(local, domain, out + "/logs", args.flags.log_level),
      args.restart_failed);
  core::Logger("pursuit")->info("started {} local services on DDS domain {} (logs in {}/logs)",
                                supervisor->Size(), domain, out);
  return supervisor;
}

void PrintSummary(const nlohmann::json& report, const std::string& out) {
  if (report.contains("eval_by_policy")) {
    std::printf("%s", services::FormatEvalTable(report["eval_by_policy"]).c_str());
  }
  std::printf("%llu env steps, %llu episodes in %.1f s\n",
              static_cast<unsigned long long>(report["env_steps"].get<uint64_t>()),
              static_cast<unsigned long long>(report["episodes"].get<uint64_t>()),
              report["wall_s"].get<double>());
  std::printf("run directory: %s\n", out.c_str());
}
}  // namespace

int RunTrain(TrainArgs& args) {
  return services::GuardedMain("pursuit train", [&] {
    core::SetupLogging(args.flags.log_level);
    const double started = core::MonotonicSeconds();
    const bool resume = !args.resume.empty();
    const services::Experiment experiment =
        services::LoadExperiment(ExperimentFileOf(args), args.sets);
    std::optional<services::ResumePoint> point;
    if (resume) point = ResumePointOf(args, experiment, started);
    const int domain = args.attach || args.domain_given ? args.flags.domain : PrivateDomain();
    const std::string out = resume ? args.resume
                                   : args.out.empty() ? coord::DefaultRunPath(experiment.name)
                                                      : args.out;
    coord::RunDirectory run(out, resume);
    run.WriteConfig(experiment.effective_yaml);

    std::atomic<bool> stop{false};
    services::HandleStopSignals([&] {
      std::fprintf(stderr, "\npursuit train: stopping; what is recorded stays in %s\n",
                   out.c_str());
      stop = true;
    });
    services::CleanStaleSharedMemoryAtStart();
    std::unique_ptr<services::ServiceSupervisor> local_services;
    if (!args.attach) local_services = StartLocalServices(args, experiment, run, domain, out);
    transport::Participant participant({domain, "pursuit-coordinator"});
    services::CoordinatorOptions options;
    options.service_id = args.flags.id;
    options.resume = point;
    if (local_services) {
      options.restarted_services = [&local_services] { return local_services->Restarts(); };
    }
    nlohmann::json report;
    try {
      report = RunSurvivingLearnerLoss(participant, experiment, run, options, stop,
                                       args.attach || args.restart_failed);
    } catch (const services::Interrupted& e) {  // before any episode: nothing to report
      std::fprintf(stderr, "pursuit train: %s; nothing was trained\n", e.what());
      if (local_services) local_services->StopAll();
      return 130;
    }
    PrintSummary(report, out);
    if (local_services) local_services->StopAll();
    return stop ? 130 : 0;
  });
}

}  // namespace pursuit::cli
