#pragma once
// The coordinator of a training run: waits for the services it needs on the domain, runs the
// experiment's training episodes on every simulator slot (EpisodeRunner), publishes each
// committed episode's transitions as Experience to every learner, writes metrics.csv as it goes,
// then asks the evaluator for each (policy, scenario) of the experiment's eval section and
// writes report.json and report.md with plots into the run directory.

#include <nlohmann/json.hpp>

#include <atomic>
#include <string>

#include "pursuit/coord/run_directory.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/transport/participant.hpp"

namespace pursuit::services {

struct CoordinatorOptions {
  std::string service_id;
  bool progress = true;
};

// Returns report.json's content (also written to the run directory). Throws std::runtime_error
// when services are missing or the run cannot make progress; what was recorded stays on disk.
nlohmann::json RunTraining(transport::Participant& participant, const Experiment& experiment,
                           coord::RunDirectory& run, const CoordinatorOptions& options,
                           const std::atomic<bool>& stop);

// Sends one evaluation request and waits for the answer; throws with the evaluator's error.
nlohmann::json RequestEvaluation(transport::Participant& participant, const std::string& client_id,
                                 const std::string& policy, const std::string& scenario,
                                 const std::string& scenario_yaml, uint32_t episodes,
                                 uint32_t repeats, uint64_t seed, double timeout_s);

// Waits until the domain has at least one live service of each kind; throws naming the missing.
void WaitForServices(const class PeerDirectory& peers, const std::vector<std::string>& kinds,
                     double timeout_s);

}  // namespace pursuit::services
