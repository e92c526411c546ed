#pragma once
// Hands queued episodes to free simulator slots and holds each running episode under a lease:
// a lease that is not renewed (by samples of the episode) before it expires puts the episode
// back in the queue with the next attempt number, so a dead or hung simulator costs time, not
// data. Envs are numbered by the scheduler in the order their slots were discovered.
//
// A simulator can be alive (its heartbeats heard) and still never finish an episode: seen with
// DDS Security under load, where one simulator's frames, or the actions to it, never matched
// while its status did. Its slots would take every retry and the run would loop on it. So a
// simulator whose attempts expire, as many times in a row as twice its slots with no episode
// finished on it in between, is benched: for kBenchLeases leases its slots take no episode while
// some other simulator is not benched. Then it is tried again, and one more expired attempt
// benches it again; one finished episode clears it. When attempts expire on every slot four
// times over with no episode finished anywhere, nothing is being done: StalledEverywhere().

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pursuit/coord/episode.hpp"

namespace pursuit::coord {

struct Assignment {
  uint32_t env_id = 0;
  std::string simulator_id;
  uint32_t slot = 0;
  EpisodeSpec spec;
  uint32_t attempt = 0;
};

class EpisodeScheduler {
 public:
  explicit EpisodeScheduler(double lease_s) : lease_s_(lease_s) {}

  // Registers `slots` slots of a simulator (idempotent; more slots later add envs).
  void AddSimulator(const std::string& simulator_id, uint32_t slots);
  // Forgets a simulator; its running episodes are re-queued with a new attempt.
  std::vector<Assignment> RemoveSimulator(const std::string& simulator_id);

  void Enqueue(EpisodeSpec spec);
  // Starts queued episodes on free slots; the returned assignments must be sent out.
  std::vector<Assignment> Assign(double now_s);
  // Renews the lease of the episode running on `env_id` if it is that attempt.
  void Touch(uint32_t env_id, const EpisodeKey& key, double now_s);
  // The episode finished (committed or failed for good): its slot is free again.
  void Finish(uint32_t env_id, const EpisodeKey& key);
  // Re-queues episodes whose lease expired; returns the expired assignments.
  std::vector<Assignment> ExpireLeases(double now_s);
  // Re-queues the attempt running on `env_id` at once, as a new attempt, when it is `key`: its
  // first rows were lost on the way to the runner, which is no fault of the simulator (no strike
  // towards benching it), but it counts towards StalledEverywhere. Returns the assignment given
  // up, or nothing when `key` is not what runs there.
  std::optional<Assignment> Restart(uint32_t env_id, const EpisodeKey& key);
  // Simulators benched since the last call (each time one is benched), for the log.
  std::vector<std::string> TakeBenched();
  bool Benched(const std::string& simulator_id, double now_s) const;
  // Attempts expired, since the last finished episode, four times the slots or more.
  bool StalledEverywhere() const {
    return !slots_.empty() && expired_since_finish_ >= 4 * slots_.size();
  }
  size_t ExpiredSinceFinish() const { return expired_since_finish_; }

  static constexpr double kBenchLeases = 4.0;

  size_t Pending() const { return queue_.size(); }
  size_t InFlight() const { return running_.size(); }
  size_t Slots() const { return slots_.size(); }
  bool Idle() const { return queue_.empty() && running_.empty(); }

 private:
  struct Slot {
    std::string simulator_id;
    uint32_t slot = 0;
  };
  struct Lease {
    Assignment assignment;
    double deadline_s = 0.0;
  };
  struct Stalls {
    uint32_t strikes = 0;  // attempts in a row that expired, none finished since
    double benched_until_s = -1.0;
  };
  void Requeue(const Assignment& a);
  void Strike(const std::string& simulator_id, double now_s);
  bool Usable(const std::string& simulator_id, double now_s) const;

  double lease_s_;
  std::map<uint32_t, Slot> slots_;                  // env id -> slot
  std::map<std::string, uint32_t> slot_count_;      // simulator -> slots registered
  std::deque<std::pair<EpisodeSpec, uint32_t>> queue_;  // spec, attempt
  std::map<uint32_t, Lease> running_;               // env id -> lease
  std::map<std::string, Stalls> stalls_;         // simulator -> its expired attempts
  std::vector<std::string> newly_benched_;
  size_t expired_since_finish_ = 0;
  uint32_t next_env_id_ = 0;
};

}  // namespace pursuit::coord
