#pragma once
// A learner as the learner service hosts it: one interface for every learning algorithm, so the
// host never names one. The host answers observations in batches, hands every received
// transition (of any behaviour, each once) to every learner it hosts, runs each learner's
// background work on a thread of its own, and writes and restores checkpoints of it. What the
// learner does with experience (replay it off-policy, pair it with the steps it acted on-policy),
// when it updates and what its checkpoint holds is its own business.
//
// Threads: Act, Quota and Receive are called by the host one at a time (under the host's lock);
// Work runs on the learner's own thread; Checkpoint, Restore, Counters and Version may come from
// any thread at any time. Each learner guards its own state.

#include <Eigen/Dense>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/learn/learners.hpp"
#include "pursuit/learn/policy.hpp"

namespace pursuit::learn {

// One step of one attempt of one episode: the identity of a row acted and of its transition.
struct StepKey {
  uint64_t episode_id = 0;
  uint32_t attempt = 0;
  uint32_t step = 0;
  auto operator<=>(const StepKey&) const = default;
};

// One transition of pooled experience, as the host received it.
struct ExperienceStep {
  StepKey key;
  std::string behaviour;  // the policy that acted it
  Eigen::VectorXd observation;
  Eigen::VectorXd action;
  double reward = 0.0;
  Eigen::VectorXd next_observation;
  bool terminated = false;
  bool truncated = false;
};

// What a checkpoint request asks of the learner.
struct CheckpointPoint {
  // Only settle: pay what is owed and publish the weights; nothing is serialised (the barrier
  // of train.sync_replay between batches).
  bool barrier = false;
  // The learner as it was right after this update (on-policy learners, whose checkpoints are
  // taken at batch boundaries); 0: as it is once settled.
  uint64_t at_update = 0;
};

// A learner's state, handed out for a checkpoint or after a restore.
struct LearnerState {
  std::string bytes;         // in the learner's own checkpoint format (empty for a barrier)
  uint64_t updates = 0;      // updates done (replay updates, PPO iterations)
  uint64_t transitions = 0;  // transitions it holds or has learned from
  unsigned version = 0;      // of the weights it acts with
};

using LearnerCounters = std::vector<std::pair<std::string, double>>;

class HostedLearner {
 public:
  virtual ~HostedLearner() = default;
  virtual std::string Name() const = 0;
  // The spec it acts in: observation size and action bounds (recorded in its checkpoints).
  virtual LearnerSpec Spec() const = 0;
  int ObservationSize() const { return Spec().observation_size; }

  // Rows it may answer now. An on-policy learner answers one batch of steps per version; the
  // host holds the rows beyond its quota until Receive or Work reports an update.
  virtual size_t Quota() const { return std::numeric_limits<size_t>::max(); }
  // Actions for keys.size() rows of `observations` (at most Quota()). Exploration is drawn per
  // key, so an answer does not depend on how rows were batched.
  virtual Matrix Act(const std::vector<StepKey>& keys, const Matrix& observations) = 0;
  virtual unsigned Version() const = 0;

  // A transition received (the host drops duplicates). `deferred`: experience of a
  // train.sync_replay batch, whose updates fall due at the next Checkpoint. Returns true when the
  // learner's acting policy changed and held rows may be answered.
  virtual bool Receive(const ExperienceStep& step, bool deferred, double now_s) = 0;
  // Background work on the learner's thread (replay updates owed; giving up on outcomes that
  // never come), waiting at most about `max_wait_s` for some. Returns true when held rows may be
  // answered now.
  virtual bool Work(double max_wait_s, const std::function<bool()>& stopping) = 0;

  // Brings the learner to `point` (pays the updates owed, waits for the update asked) and
  // returns its state. Throws std::runtime_error when it cannot (in time, or at all).
  virtual LearnerState Checkpoint(const CheckpointPoint& point,
                                  const std::function<bool()>& stopping) = 0;
  // Replaces the learner's state with the one serialised in `bytes` (its own format); weight
  // versions go on above `min_version` and above its own. Returns the restored state, bytes
  // re-serialised before it acts or learns. Throws CheckpointFormatError for malformed bytes or
  // a checkpoint of other sizes, leaving the learner as it was.
  virtual LearnerState Restore(const std::string& bytes, unsigned min_version) = 0;

  // Its own counters, for `pursuit status`.
  virtual LearnerCounters Counters() const = 0;
};

}  // namespace pursuit::learn
