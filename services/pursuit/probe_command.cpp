#include <atomic>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "help_text.hpp"
#include "pursuit/coord/run_directory.hpp"
#include "pursuit/core/atomic_file.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/eval/plot.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"
#include "pursuit/msg/evalPubSubTypes.h"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/report.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/services/topics.hpp"
#include "pursuit/transport/request_reply.hpp"

namespace pursuit::cli {

void AddProbeOptions(CLI::App& cmd, ProbeArgs& args) {
  cmd.add_option("--policy", args.policy, "checkpoint path or built-in controller")->required();
  cmd.add_option("--probe", args.probe, ProbeHelp())->required();
  cmd.add_flag("--json", args.json, "print the answer as JSON (with the sampled curve)");
  cmd.add_flag("--attach", args.attach, "use the evaluator already on --domain");
  cmd.add_option("--experiment", args.experiment,
                 "take the probe scenario's overrides (e.g. pendulum, camera) from this "
                 "experiment (default: the experiment a checkpoint was trained with)");
  cmd.add_option("--set", args.sets,
                 "override a key of the experiment (--experiment's or the checkpoint's)");
  cmd.add_option("--out", args.out,
                 "where to store the answer (default: runs/probes/<probe>-<time>.json, plot beside)");
  services::AddCommonFlags(cmd, args.flags);
  cmd.callback([&cmd, &args] { args.domain_given = cmd.count("--domain") > 0; });
}

int RunProbe(ProbeArgs& args) {
  return services::GuardedMain("pursuit probe", [&] {
    core::SetupLogging(args.flags.log_level);
    const robots::Robot* robot = robots::Robots().FindForProbe(args.probe);
    if (robot == nullptr) {
      throw core::UsageError("--probe " + args.probe + ": unknown probe; known probes: " +
                             core::JoinNames(robots::Robots().Probes()));
    }
    const std::string overrides = services::EvaluationOverrides(
        args.policy, robot->ProbeScenario(), args.experiment, args.sets);
    // A policy that cannot act in the probe's scenario is refused before any process starts.
    robots::MakePolicy(args.policy,
                       *robot->Build(robot->ProbeScenario(), overrides, "scenario overrides"),
                       robots::Robots());
    const std::string out =
        args.out.empty() ? coord::DefaultRunPath("probes/" + args.probe) + ".json" : args.out;
    const auto parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    const int domain = args.attach || args.domain_given ? args.flags.domain : PrivateDomain();
    std::atomic<bool> stop{false};
    services::HandleStopSignals([&] {
      std::fprintf(stderr, "\npursuit probe: stopping\n");
      stop = true;
    });
    std::vector<services::ChildProcess> children;
    if (!args.attach) {
      services::LocalServices local;
      local.simulators = 0;
      local.perception = false;
      local.learner = false;
      children = services::StartLocalServices(local, domain, out + ".logs", args.flags.log_level);
    }
    transport::Participant participant({domain, "pursuit-probe"});
    transport::Requester<msg::ProbeRequestPubSubType, msg::EvalReportPubSubType> requester(
        participant, services::topics::kProbeService, services::MakeServiceId("probe-client"));
    // Waits in slices of 100 ms, so that a stop ends the command at once, nothing stored.
    const auto stopped = [&] {
      if (!stop) return false;
      std::fprintf(stderr, "pursuit probe: stopped; nothing stored\n");
      services::StopAll(children);
      return true;
    };
    const double until = core::MonotonicSeconds() + 30.0;
    while (!requester.WaitForService(std::chrono::milliseconds(100))) {
      if (stopped()) return 130;
      if (core::MonotonicSeconds() > until) {
        throw std::runtime_error("no evaluator answers probes on DDS domain " +
                                 std::to_string(domain));
      }
    }
    msg::ProbeRequest request;
    request.policy(args.policy);
    request.probe(args.probe);
    request.scenario_yaml(overrides);
    const auto reply =
        requester.Call(request, std::chrono::seconds(60), [&stop] { return stop.load(); });
    if (stopped()) return 130;
    if (!reply) throw std::runtime_error("the evaluator did not answer the probe in time");
    if (reply->status() != 0) throw core::UsageError(reply->error());
    const nlohmann::json result = nlohmann::json::parse(reply->result_json());
    core::WriteFileAtomic(out, result.dump(2) + "\n");
    const std::string png = out.substr(0, out.size() - (out.size() > 5 ? 5 : 0)) + ".png";
    const auto xs = result["x"].get<std::vector<double>>();
    eval::WritePlotPng(png,
                       {args.probe + " probe: " + args.policy, result["x_label"].get<std::string>(),
                        "joint acceleration (rad/s^2)"},
                       {{"policy", xs, result["acceleration"].get<std::vector<double>>(),
                         {200, 60, 20}},
                        {"pendulum model", xs, result["pendulum"].get<std::vector<double>>(),
                         {20, 20, 200}},
                        {"static model", xs, result["static"].get<std::vector<double>>(),
                         {30, 140, 30}}});
    if (args.json) {
      std::printf("%s\n", result.dump(2).c_str());
    } else {
      const auto num = [&](const char* k) {
        return services::FormatMetric(result.value(k, nlohmann::json()));
      };
      std::printf("probe %s of %s\n  pendulum model: r %s, rmse %s rad/s^2\n"
                  "  static model:   r %s, rmse %s rad/s^2\nstored: %s (plot %s)\n",
                  args.probe.c_str(), args.policy.c_str(), num("r_pendulum").c_str(),
                  num("rmse_pendulum").c_str(), num("r_static").c_str(),
                  num("rmse_static").c_str(), out.c_str(), png.c_str());
    }
    services::StopAll(children);
    return 0;
  });
}

}  // namespace pursuit::cli
