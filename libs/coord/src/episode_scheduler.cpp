#include "pursuit/coord/episode_scheduler.hpp"

namespace pursuit::coord {

void EpisodeScheduler::AddSimulator(const std::string& simulator_id, uint32_t slots) {
  uint32_t& have = slot_count_[simulator_id];
  for (; have < slots; ++have) slots_[next_env_id_++] = Slot{simulator_id, have};
}

std::vector<Assignment> EpisodeScheduler::RemoveSimulator(const std::string& simulator_id) {
  std::vector<Assignment> lost;
  for (auto it = slots_.begin(); it != slots_.end();) {
    if (it->second.simulator_id != simulator_id) {
      ++it;
      continue;
    }
    auto run = running_.find(it->first);
    if (run != running_.end()) {
      lost.push_back(run->second.assignment);
      Requeue(run->second.assignment);
      running_.erase(run);
    }
    it = slots_.erase(it);
  }
  slot_count_.erase(simulator_id);
  stalls_.erase(simulator_id);  // one that comes back has announced itself anew
  return lost;
}

void EpisodeScheduler::Enqueue(EpisodeSpec spec) { queue_.emplace_back(std::move(spec), 0); }

void EpisodeScheduler::Requeue(const Assignment& a) {
  // A retry goes to the front: it is the oldest work.
  queue_.emplace_front(a.spec, a.attempt + 1);
}

std::vector<Assignment> EpisodeScheduler::Assign(double now_s) {
  std::vector<Assignment> out;
  for (const auto& [env_id, slot] : slots_) {
    if (queue_.empty()) break;
    if (running_.count(env_id) != 0 || !Usable(slot.simulator_id, now_s)) continue;
    auto [spec, attempt] = std::move(queue_.front());
    queue_.pop_front();
    Assignment a{env_id, slot.simulator_id, slot.slot, std::move(spec), attempt};
    running_[env_id] = Lease{a, now_s + lease_s_};
    out.push_back(std::move(a));
  }
  return out;
}

void EpisodeScheduler::Touch(uint32_t env_id, const EpisodeKey& key, double now_s) {
  auto it = running_.find(env_id);
  if (it == running_.end()) return;
  const Assignment& a = it->second.assignment;
  if (a.spec.episode_id == key.episode_id && a.attempt == key.attempt) {
    it->second.deadline_s = now_s + lease_s_;
  }
}

void EpisodeScheduler::Finish(uint32_t env_id, const EpisodeKey& key) {
  auto it = running_.find(env_id);
  if (it == running_.end()) return;
  const Assignment& a = it->second.assignment;
  if (a.spec.episode_id == key.episode_id && a.attempt == key.attempt) {
    stalls_.erase(a.simulator_id);
    expired_since_finish_ = 0;
    running_.erase(it);
  }
}

std::vector<Assignment> EpisodeScheduler::ExpireLeases(double now_s) {
  std::vector<Assignment> expired;
  for (auto it = running_.begin(); it != running_.end();) {
    if (it->second.deadline_s < now_s) {
      Strike(it->second.assignment.simulator_id, now_s);
      ++expired_since_finish_;
      expired.push_back(it->second.assignment);
      Requeue(it->second.assignment);
      it = running_.erase(it);
    } else {
      ++it;
    }
  }
  return expired;
}

std::optional<Assignment> EpisodeScheduler::Restart(uint32_t env_id, const EpisodeKey& key) {
  const auto it = running_.find(env_id);
  if (it == running_.end()) return std::nullopt;
  const Assignment a = it->second.assignment;
  if (a.spec.episode_id != key.episode_id || a.attempt != key.attempt) return std::nullopt;
  ++expired_since_finish_;
  Requeue(a);
  running_.erase(it);
  return a;
}

void EpisodeScheduler::Strike(const std::string& simulator_id, double now_s) {
  const auto slots = slot_count_.find(simulator_id);  // a running attempt's simulator is known
  Stalls& s = stalls_[simulator_id];
  ++s.strikes;
  if (slots != slot_count_.end() && s.strikes >= 2 * slots->second && s.benched_until_s <= now_s) {
    s.benched_until_s = now_s + kBenchLeases * lease_s_;
    newly_benched_.push_back(simulator_id);
  }
}

bool EpisodeScheduler::Benched(const std::string& simulator_id, double now_s) const {
  auto it = stalls_.find(simulator_id);
  return it != stalls_.end() && it->second.benched_until_s > now_s;
}

bool EpisodeScheduler::Usable(const std::string& simulator_id, double now_s) const {
  if (!Benched(simulator_id, now_s)) return true;
  // Benched, but worth trying while every simulator is (a perception down silences them all).
  for (const auto& [other, count] : slot_count_) {
    if (count > 0 && !Benched(other, now_s)) return false;
  }
  return true;
}

std::vector<std::string> EpisodeScheduler::TakeBenched() {
  std::vector<std::string> out;
  out.swap(newly_benched_);
  return out;
}

}  // namespace pursuit::coord
