#include <atomic>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "help_text.hpp"
#include "pursuit/coord/run_directory.hpp"
#include "pursuit/core/atomic_file.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/main_support.hpp"
#include "pursuit/services/report.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/robots/policies.hpp"
#include "pursuit/robots/registry.hpp"

namespace pursuit::cli {

void AddEvalOptions(CLI::App& cmd, EvalArgs& args) {
  cmd.add_option("--policy", args.policy, PolicyHelp())->required();
  cmd.add_option("--scenario", args.scenario, ScenarioHelp())->required();
  cmd.add_option("--episodes", args.episodes, "episodes per repeat")->check(CLI::Range(1, 1000000));
  cmd.add_option("--repeats", args.repeats, "independent repeats (success_std is over these)")
      ->check(CLI::Range(1, 1000));
  cmd.add_option("--seed", args.seed, "seed of the evaluation episodes");
  cmd.add_flag("--json", args.json, "print the result as JSON");
  cmd.add_flag("--attach", args.attach, "use the services already on --domain");
  cmd.add_option("--simulators", args.simulators, "simulator processes to start (embedded)")
      ->check(CLI::Range(1, 64));
  cmd.add_option("--slots", args.slots, "envs per simulator (embedded)")->check(CLI::Range(1, 256));
  cmd.add_option("--experiment", args.experiment,
                 "take scenario overrides from this experiment's `scenarios` section (default: "
                 "the experiment a checkpoint was trained with)");
  cmd.add_option("--set", args.sets,
                 "override a key of the experiment (--experiment's or the checkpoint's)");
  cmd.add_option("--out", args.out,
                 "where to store the answer (default: runs/evals/<policy>-<scenario>-<time>.json)");
  services::AddCommonFlags(cmd, args.flags);
  cmd.callback([&cmd, &args] { args.domain_given = cmd.count("--domain") > 0; });
}

int RunEval(EvalArgs& args) {
  return services::GuardedMain("pursuit eval", [&] {
    core::SetupLogging(args.flags.log_level);
    // Check names here, before any process starts, with the accepted values in the message.
    const robots::Robot& robot = robots::Robots().ForScenario(args.scenario);
    // A checkpoint is evaluated with the scenario settings it was trained with unless
    // --experiment (and --set) say otherwise.
    const std::string overrides =
        services::EvaluationOverrides(args.policy, args.scenario, args.experiment, args.sets);
    // A policy that cannot act in the scenario is refused here, before any process starts.
    robots::MakePolicy(args.policy,
                       *robot.Build(args.scenario, overrides, "scenario overrides"),
                       robots::Robots());

    std::string out = args.out;
    if (out.empty()) {
      std::string name = args.policy + "-" + args.scenario;
      for (auto& c : name) c = c == '/' ? '-' : c;
      out = coord::DefaultRunPath("evals/" + name) + ".json";
    }
    std::filesystem::create_directories(std::filesystem::path(out).parent_path());
    const int domain = args.attach || args.domain_given ? args.flags.domain : PrivateDomain();
    std::atomic<bool> stop{false};
    services::HandleStopSignals([&] {
      std::fprintf(stderr, "\npursuit eval: stopping\n");
      stop = true;
    });
    services::CleanStaleSharedMemoryAtStart();
    std::vector<services::ChildProcess> children;
    if (!args.attach) {
      services::LocalServices local;
      local.simulators = args.simulators;
      local.slots = args.slots;
      local.learner = false;
      children = services::StartLocalServices(local, domain, out + ".logs", args.flags.log_level);
    }
    transport::Participant participant({domain, "pursuit-eval"});
    nlohmann::json result;
    try {
      {
        services::PeerDirectory peers(participant);
        services::WaitForServices(peers, {"simulator", "perception", "evaluator"}, 30.0, &stop);
      }
      result = services::RequestEvaluation(
          participant, services::MakeServiceId("eval-client"), args.policy, args.scenario,
          overrides, static_cast<uint32_t>(args.episodes), static_cast<uint32_t>(args.repeats),
          args.seed, 3600.0, [&stop] { return stop.load(); });
    } catch (const services::Interrupted& e) {
      std::fprintf(stderr, "pursuit eval: %s; nothing stored\n", e.what());
      services::StopAll(children);
      return 130;
    }
    core::WriteFileAtomic(out, result.dump(2) + "\n");
    std::vector<std::string> pictures;
    if (result.contains("trace") && !result["trace"].is_null()) {
      // The first episode's plots (and video, for robots that film it), beside the answer.
      const std::string stem = out.ends_with(".json") ? out.substr(0, out.size() - 5) : out;
      pictures = robot.WriteTraceFiles(stem + ".", args.policy + " on " + args.scenario,
                                       result["trace"]);
    }
    result.erase("trace");
    if (args.json) {
      std::printf("%s\n", result.dump(2).c_str());
    } else {
      nlohmann::json table;
      table[args.policy][args.scenario] = result;
      std::printf("%s", services::FormatEvalTable(table).c_str());
      std::printf("stored: %s\n", out.c_str());
      for (const auto& p : pictures) std::printf("first episode: %s\n", p.c_str());
    }
    services::StopAll(children);
    return 0;
  });
}

}  // namespace pursuit::cli
