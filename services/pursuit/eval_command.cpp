#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "pursuit/coord/run_directory.hpp"
#include "pursuit/core/atomic_file.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/services/child_process.hpp"
#include "pursuit/services/coordinator.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/services/report.hpp"
#include "pursuit/services/snake_scenario.hpp"
#include "pursuit/services/snake_trace.hpp"
#include "pursuit/services/status_board.hpp"
#include "pursuit/sim/head_config.hpp"

namespace pursuit::cli {

void AddEvalOptions(CLI::App& cmd, EvalArgs& args) {
  cmd.add_option("--policy", args.policy,
                 "built-in controller (tpm, proportional for the head; gait-steer for the snake; "
                 "wfnn, ppo = untrained) or checkpoint path")
      ->required();
  cmd.add_option("--scenario", args.scenario,
                 "scenario name (head/static, head/swing, snake/train, snake/eval)")
      ->required();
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
                 "take scenario overrides from this experiment's `scenarios` section");
  cmd.add_option("--set", args.sets, "override a key of the experiment (with --experiment)");
  cmd.add_option("--out", args.out,
                 "where to store the answer (default: runs/evals/<policy>-<scenario>-<time>.json)");
  services::AddCommonFlags(cmd, args.flags);
  cmd.callback([&cmd, &args] { args.domain_given = cmd.count("--domain") > 0; });
}

int RunEval(EvalArgs& args) {
  return services::GuardedMain("pursuit eval", [&] {
    core::SetupLogging(args.flags.log_level);
    // Check names here, before any process starts, with the accepted values in the message.
    bool known = false;
    for (const auto& s : services::KnownScenarios()) known = known || s == args.scenario;
    if (!known) {
      throw core::UsageError("unknown scenario '" + args.scenario + "'; known scenarios: " +
                             core::JoinNames(services::KnownScenarios()));
    }
    std::string overrides;
    if (!args.experiment.empty()) {
      overrides = services::ScenarioOverrides(
          services::LoadExperiment(args.experiment, args.sets), args.scenario);
    }
    const services::ScenarioShape shape =
        services::ShapeOfScenario(args.scenario, overrides, "scenario overrides");
    learn::LoadPolicy(args.policy, shape.options, shape.observation_size, shape.action_size);

    std::string out = args.out;
    if (out.empty()) {
      std::string name = args.policy + "-" + args.scenario;
      for (auto& c : name) c = c == '/' ? '-' : c;
      out = coord::DefaultRunPath("evals/" + name) + ".json";
    }
    std::filesystem::create_directories(std::filesystem::path(out).parent_path());
    const int domain = args.attach || args.domain_given ? args.flags.domain : PrivateDomain();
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
    {
      services::PeerDirectory peers(participant);
      services::WaitForServices(peers, {"simulator", "perception", "evaluator"}, 30.0);
    }
    nlohmann::json result = services::RequestEvaluation(
        participant, services::MakeServiceId("eval-client"), args.policy, args.scenario, overrides,
        static_cast<uint32_t>(args.episodes), static_cast<uint32_t>(args.repeats), args.seed,
        3600.0);
    core::WriteFileAtomic(out, result.dump(2) + "\n");
    std::vector<std::string> pictures;
    if (services::IsSnakeScenario(args.scenario) && result.contains("trace")) {
      // The first episode as a trajectory plot and a video, beside the stored answer.
      const std::string prefix = out.substr(0, out.size() - (out.size() > 5 && out.ends_with(".json") ? 5 : 0)) + ".";
      pictures = services::WriteSnakeTraceFiles(prefix, args.policy + " on " + args.scenario,
                                                 services::SnakeTraceFromJson(result["trace"]),
                                                 20.0);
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
    for (auto& c : children) c.Stop();
    return 0;
  });
}

}  // namespace pursuit::cli
