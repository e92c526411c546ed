#include "pursuit/coord/transition_assembler.hpp"

namespace pursuit::coord {

double Lookup(const NamedValues& values, const std::string& name, double fallback) {
  for (const auto& [n, v] : values) {
    if (n == name) return v;
  }
  return fallback;
}

void TransitionAssembler::Expect(const EpisodeKey& key, uint32_t env_id) {
  open_[key].env_id = env_id;
}

void TransitionAssembler::Abandon(const EpisodeKey& key) { open_.erase(key); }

TransitionAssembler::Partial* TransitionAssembler::Find(const EpisodeKey& key) {
  auto it = open_.find(key);
  if (it == open_.end()) {
    ++stale_;
    return nullptr;
  }
  return &it->second;
}

void TransitionAssembler::AddObservation(const EpisodeKey& key, uint32_t step,
                                         StepObservation obs) {
  Partial* p = Find(key);
  if (p == nullptr) return;
  if (!p->observations.emplace(step, std::move(obs)).second) {
    ++duplicates_;
    return;
  }
  if (step > 0) Stream(key, *p, step - 1);  // observation t is transition t-1's next one
  Stream(key, *p, step);
  CheckComplete(key);
}

void TransitionAssembler::AddAction(const EpisodeKey& key, uint32_t step, StepAction action) {
  Partial* p = Find(key);
  if (p == nullptr) return;
  if (!p->actions.emplace(step, std::move(action)).second) {
    ++duplicates_;
    return;
  }
  Stream(key, *p, step);
  CheckComplete(key);
}

void TransitionAssembler::AddReward(const EpisodeKey& key, uint32_t step, StepReward reward) {
  Partial* p = Find(key);
  if (p == nullptr) return;
  const bool last = reward.terminated || reward.truncated || reward.status != 0;
  if (!p->rewards.emplace(step, std::move(reward)).second) {
    ++duplicates_;
    return;
  }
  if (last) p->length = step + 1;
  Stream(key, *p, step);
  CheckComplete(key);
}

Transition TransitionAssembler::MakeTransition(const EpisodeKey& key, const Partial& p,
                                               uint32_t t) {
  const StepReward& r = p.rewards.at(t);
  Transition tr;
  tr.episode_id = key.episode_id;
  tr.attempt = key.attempt;
  tr.step = t;
  tr.behaviour = p.actions.at(t).behaviour;
  tr.observation = p.observations.at(t).features;
  tr.action = p.actions.at(t).values;
  tr.reward = r.reward;
  tr.next_observation = p.observations.at(t + 1).features;
  tr.terminated = r.terminated;
  tr.truncated = r.truncated;
  return tr;
}

void TransitionAssembler::Stream(const EpisodeKey& key, Partial& p, uint32_t t) {
  // Any step whose four samples are in, not only the next one in order: a sample that comes
  // late (repaired by DDS) must not hold back the steps after it.
  auto reward = p.rewards.find(t);
  if (!streaming_ || reward == p.rewards.end() || reward->second.status != 0 ||
      p.streamed_steps.count(t) != 0 || p.actions.count(t) == 0 ||
      p.observations.count(t) == 0 || p.observations.count(t + 1) == 0) {
    return;
  }
  streamed_.push_back(MakeTransition(key, p, t));
  p.streamed_steps.insert(t);
}

std::vector<Transition> TransitionAssembler::TakeStreamed() {
  std::vector<Transition> out;
  out.swap(streamed_);
  return out;
}

void TransitionAssembler::CheckComplete(const EpisodeKey& key) {
  auto it = open_.find(key);
  Partial& p = it->second;
  if (!p.length) return;
  const uint32_t n = *p.length;
  const StepReward& last = p.rewards.at(n - 1);
  CompletedEpisode done;
  done.key = key;
  done.env_id = p.env_id;
  if (last.status != 0) {
    // A failed episode commits nothing; its record is kept for the report.
    done.failed = true;
    done.failure = last.status_detail;
    completed_.push_back(std::move(done));
    open_.erase(it);
    return;
  }
  for (uint32_t t = 0; t <= n; ++t) {
    if (p.observations.count(t) == 0) return;
    if (t < n && (p.actions.count(t) == 0 || p.rewards.count(t) == 0)) return;
  }
  done.success = last.success;
  for (uint32_t t = 0; t < n; ++t) {
    const StepReward& r = p.rewards.at(t);
    done.total_reward += r.reward;
    done.transitions.push_back(MakeTransition(key, p, t));
    done.rewards.push_back(r);
  }
  for (uint32_t t = 0; t <= n; ++t) done.observations.push_back(std::move(p.observations.at(t)));
  completed_.push_back(std::move(done));
  open_.erase(it);
}

std::vector<CompletedEpisode> TransitionAssembler::TakeCompleted() {
  std::vector<CompletedEpisode> out;
  out.swap(completed_);
  return out;
}

}  // namespace pursuit::coord
