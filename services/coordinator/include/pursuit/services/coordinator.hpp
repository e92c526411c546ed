#pragma once
// The coordinator of a training run: waits for the services it needs on the domain, runs the
// experiment's training episodes on every simulator slot (EpisodeRunner), publishes each
// committed episode's transitions as Experience to every learner, writes metrics.csv as it goes,
// then asks the evaluator for each (policy, scenario) of the experiment's eval section and
// writes report.json and report.md with plots into the run directory.

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pursuit/coord/run_directory.hpp"
#include "pursuit/services/experiment.hpp"
#include "pursuit/transport/participant.hpp"

namespace pursuit::services {

// Checkpoints and resume. A learning behaviour's checkpoint is written by the learner into
// <run>/checkpoints/ through a core::CheckpointStore (the last 3 kept): ckpt-NNNNNN.learner (its
// serialised learner) and ckpt-NNNNNN.ledger (this coordinator's ledger, sent with the request)
// are two parts of one checkpoint, listed with their sha256 in one MANIFEST.json, so the newest
// valid checkpoint and its ledger always belong together; `latest` links to the newest learner
// file. The ledger (JSON, format 1) holds what the run had committed when the checkpoint was
// requested: run seed, behaviour, episodes done (committed and failed), their ids, returns and
// lengths, next episode id, env steps, transitions published, metrics.csv rows, the partial
// metrics batch, training seconds, and the resumes before. Its checkpoint's seq is the one of
// the checkpoint that holds it.
struct ResumePoint {
  uint64_t seq = 0;                   // the newest valid checkpoint
  std::string learner_path;           // its learner part
  nlohmann::json ledger;              // its ledger
  std::vector<std::string> rejected;  // newer checkpoints that were not valid, and why
  double started_at = 0.0;            // core::MonotonicSeconds() when the resume began
  std::string reason = "pursuit train --resume";  // or why the run continued by itself
};

// The newest valid checkpoint of <run_dir>/checkpoints and its ledger. Throws core::UsageError
// when there is none (naming the files rejected and why) or its ledger is unreadable.
ResumePoint LoadResumePoint(const std::string& run_dir);

struct CoordinatorOptions {
  std::string service_id;
  bool progress = true;
  std::optional<ResumePoint> resume;  // continue the run of this checkpoint
  // The highest weight version a learner of this run handed out before (when a run continues
  // after its learner died): the restored learner's versions continue above it.
  unsigned version_floor = 0;
  // The local services restarted so far (pursuit train --restart-failed), for report.json.
  std::function<std::vector<std::string>()> restarted_services;
};

// Thrown by RunTraining when a learner it started with leaves the domain (killed, crashed): the
// run stops its episodes, and what it recorded stays on disk. The run continues from its newest
// valid checkpoint like `pursuit train --resume`, which `pursuit train` does by itself once a
// learner is back (restarted with --restart-failed, or by whoever runs the attached services).
class LearnerLost : public std::runtime_error {
 public:
  LearnerLost(const std::string& what, unsigned last_version)
      : std::runtime_error(what), last_version_(last_version) {}
  unsigned LastVersion() const { return last_version_; }

 private:
  unsigned last_version_;
};

// Returns report.json's content (also written to the run directory). Throws std::runtime_error
// when services are missing or the run cannot make progress; what was recorded stays on disk.
nlohmann::json RunTraining(transport::Participant& participant, const Experiment& experiment,
                           coord::RunDirectory& run, const CoordinatorOptions& options,
                           const std::atomic<bool>& stop);

// Thrown when a wait was given up because the command is stopping (SIGINT/SIGTERM).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Sends one evaluation request and waits for the answer; throws with the evaluator's error, or
// Interrupted as soon as `give_up` says so (checked every 100 ms).
nlohmann::json RequestEvaluation(transport::Participant& participant, const std::string& client_id,
                                 const std::string& policy, const std::string& scenario,
                                 const std::string& scenario_yaml, uint32_t episodes,
                                 uint32_t repeats, uint64_t seed, double timeout_s,
                                 const std::function<bool()>& give_up = {});

// Waits until the domain has at least one live service of each kind; throws naming the missing.
// Throws Interrupted as soon as `stop` (when given) is set.
void WaitForServices(const class PeerDirectory& peers, const std::vector<std::string>& kinds,
                     double timeout_s, const std::atomic<bool>* stop = nullptr);

}  // namespace pursuit::services
