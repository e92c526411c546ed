#pragma once
// The learners a training run started with, and whether one of them left the domain. A learner
// that leaves ends this session of a learning run (LearnerLost): its replay buffer and weights
// are gone, so the run continues from the newest checkpoint. A learner counts as gone after
// kLearnerSilenceS without a heartbeat, longer than a peer's 1.5 s: under a sanitizer build and
// two tests at once a live learner's heartbeats paused that long, and a false loss costs a
// roll-back to the last checkpoint, not just a re-run of episodes. A behaviour that does not
// learn (tpm, ...) loses nothing with its host: its episodes stall until a learner is back or
// their leases re-run them, so for such a run nothing is ever lost.

#include <cstddef>
#include <map>
#include <set>
#include <string>

#include "pursuit/services/status_board.hpp"

namespace pursuit::services {

class LearnerWatch {
 public:
  static constexpr double kLearnerSilenceS = 5.0;

  LearnerWatch(const PeerDirectory& peers, bool learning);

  // The learners live on the domain now are the run's (once the services it needs are up).
  void Enrol();

  size_t Count() const { return ids_.size(); }
  // A counter summed over the learners live now.
  double Sum(const std::string& counter) const;
  // Every counter of the learners live now, each summed over them.
  std::map<std::string, double> Sums() const;

  // Every learner counts as heard now: the watch begins when the episodes do (a restore before
  // them may take long).
  void Start();
  // True once a learner was silent for kLearnerSilenceS (looked at every 0.2 s at most); stays
  // true.
  bool Lost();
  const std::string& LostLearner() const { return lost_; }

 private:
  const PeerDirectory& peers_;
  const bool learning_;
  std::set<std::string> ids_;
  std::map<std::string, double> last_live_;
  std::string lost_;
  double next_check_ = 0.0;
};

}  // namespace pursuit::services
