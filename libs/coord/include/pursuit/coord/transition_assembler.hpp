#pragma once
// Joins the three streams of one episode attempt, Observation(t), Action(t) and Reward(t), into
// transitions (o_t, a_t, r_t, o_{t+1}). An attempt must be opened with Expect() first; samples
// of attempts not open (stale retries, other runs) are counted and dropped, and a second sample
// for the same (episode, attempt, step) is counted as a duplicate and dropped. An episode is
// complete when the reward that ends it has arrived and every step before it, and the final
// observation, are present.
//
// Streaming (for on-policy learners, whose next batch waits for the steps of open episodes):
// with SetStreaming(true) each transition is also handed out by TakeStreamed() as soon as its
// observation, action, reward and next observation are present, once, in no particular order. A
// streamed transition of an attempt that is later abandoned or fails has been handed out all
// the same; the completed episode still lists every transition.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pursuit/coord/episode.hpp"

namespace pursuit::coord {

using NamedValues = std::vector<std::pair<std::string, double>>;

// Value of a named entry (e.g. of a reward's ground truth), or `fallback`.
double Lookup(const NamedValues& values, const std::string& name, double fallback);

struct StepObservation {
  std::vector<float> features;
  bool visible = false;
  bool terminal = false;
};

struct StepAction {
  std::vector<float> values;
  std::string behaviour;
};

struct StepReward {
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  bool success = false;
  uint32_t status = 0;  // 0 ok; otherwise the episode failed (e.g. a rejected action)
  std::string status_detail;
  NamedValues terms;
  NamedValues ground_truth;
};

struct Transition {
  uint64_t episode_id = 0;
  uint32_t attempt = 0;
  uint32_t step = 0;
  std::string behaviour;
  std::vector<float> observation;
  std::vector<float> action;
  double reward = 0.0;
  std::vector<float> next_observation;
  bool terminated = false;
  bool truncated = false;
};

struct CompletedEpisode {
  EpisodeKey key;
  uint32_t env_id = 0;
  bool failed = false;          // ended by an error status
  std::string failure;          // why
  double total_reward = 0.0;
  bool success = false;
  std::vector<Transition> transitions;  // one per action, in step order
  std::vector<StepObservation> observations;  // length+1 (includes the final observation)
  std::vector<StepReward> rewards;            // one per action
};

class TransitionAssembler {
 public:
  void Expect(const EpisodeKey& key, uint32_t env_id);
  // Stops accepting samples of `key` (its attempt was abandoned).
  void Abandon(const EpisodeKey& key);

  void AddObservation(const EpisodeKey& key, uint32_t step, StepObservation obs);
  void AddAction(const EpisodeKey& key, uint32_t step, StepAction action);
  void AddReward(const EpisodeKey& key, uint32_t step, StepReward reward);

  // Episodes that became complete since the last call.
  std::vector<CompletedEpisode> TakeCompleted();

  void SetStreaming(bool streaming) { streaming_ = streaming; }
  // Transitions that became ready since the last call (streaming only).
  std::vector<Transition> TakeStreamed();

  uint64_t Duplicates() const { return duplicates_; }
  uint64_t Stale() const { return stale_; }
  size_t Open() const { return open_.size(); }

 private:
  struct Partial {
    uint32_t env_id = 0;
    std::map<uint32_t, StepObservation> observations;
    std::map<uint32_t, StepAction> actions;
    std::map<uint32_t, StepReward> rewards;
    std::optional<uint32_t> length;  // number of actions, known once the last reward arrived
    std::set<uint32_t> streamed_steps;  // steps handed out by TakeStreamed()
  };
  Partial* Find(const EpisodeKey& key);
  void CheckComplete(const EpisodeKey& key);
  void Stream(const EpisodeKey& key, Partial& p, uint32_t step);
  static Transition MakeTransition(const EpisodeKey& key, const Partial& p, uint32_t t);

  std::map<EpisodeKey, Partial> open_;
  std::vector<CompletedEpisode> completed_;
  std::vector<Transition> streamed_;
  bool streaming_ = false;
  uint64_t duplicates_ = 0;
  uint64_t stale_ = 0;
};

}  // namespace pursuit::coord
