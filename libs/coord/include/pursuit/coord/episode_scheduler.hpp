#pragma once
// Hands queued episodes to free simulator slots and holds each running episode under a lease:
// a lease that is not renewed (by samples of the episode) before it expires puts the episode
// back in the queue with the next attempt number, so a dead or hung simulator costs time, not
// data. Envs are numbered by the scheduler in the order their slots were discovered.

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
  void Requeue(const Assignment& a);

  double lease_s_;
  std::map<uint32_t, Slot> slots_;                  // env id -> slot
  std::map<std::string, uint32_t> slot_count_;      // simulator -> slots registered
  std::deque<std::pair<EpisodeSpec, uint32_t>> queue_;  // spec, attempt
  std::map<uint32_t, Lease> running_;               // env id -> lease
  uint32_t next_env_id_ = 0;
};

}  // namespace pursuit::coord
