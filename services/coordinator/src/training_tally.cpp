#include "pursuit/services/training_tally.hpp"

#include <algorithm>

#include "pursuit/services/experiment.hpp"

namespace pursuit::services {

namespace {
void KeepNewest(std::deque<std::pair<double, double>>& last_100, double total, double length) {
  last_100.emplace_back(total, length);
  if (last_100.size() > 100) last_100.pop_front();
}
}  // namespace

void TrainingTally::CountEpisode(uint64_t episode_id, bool failed, double total_reward,
                                 uint64_t steps) {
  ++episodes_done;
  if (failed) return;
  env_steps += steps;
  returns[episode_id] = total_reward;
  batch_reward += total_reward;
  reward_sum += total_reward;
  KeepNewest(last_100, total_reward, static_cast<double>(steps));
}

void TrainingTally::CountInBatch(uint64_t episode_id, bool failed, uint64_t steps) {
  if (failed) {
    failed_ids.push_back(episode_id);
  } else {
    lengths[episode_id] = steps;
  }
  ++batch_episodes;
}

bool TrainingTally::BatchDone(int episodes_per_batch, int episode_count) const {
  return batch_episodes == episodes_per_batch ||
         episodes_done == static_cast<uint64_t>(episode_count);
}

void TrainingTally::EndBatch() {
  ++metrics_rows;
  batch_reward = 0.0;
  batch_episodes = 0;
}

TrainingTally::Means TrainingTally::Last100() const {
  double r = 0.0;
  double l = 0.0;
  for (const auto& [ret, len] : last_100) {
    r += ret;
    l += len;
  }
  const double n = std::max<double>(1.0, static_cast<double>(last_100.size()));
  return {r / n, l / n};
}

std::set<uint64_t> TrainingTally::DoneIds() const {
  std::set<uint64_t> done;
  for (const auto& [episode, r] : returns) done.insert(episode);
  for (const auto f : failed_ids) done.insert(f);
  return done;
}

coord::RunLedger TrainingTally::ToLedger(const Experiment& experiment, int episodes_planned,
                                         uint64_t published, double train_s) const {
  coord::RunLedger l;
  l.experiment = experiment.name;
  l.seed = experiment.seed;
  l.behaviour = experiment.train.behaviour;
  l.episodes_planned = episodes_planned;
  l.episodes_done = episodes_done;
  l.returns = returns;
  l.lengths = lengths;
  l.failed = failed_ids;
  l.env_steps = env_steps;
  l.transitions_published = published_before + published;
  l.metrics_rows = metrics_rows;
  l.streamed_steps = streamed_steps;
  l.batch_reward = batch_reward;
  l.batch_episodes = batch_episodes;
  l.train_s = train_s_before + train_s;
  l.resumed = resumes;
  return l;
}

TrainingTally TrainingTally::FromLedger(const coord::RunLedger& ledger,
                                        const nlohmann::json& resumed) {
  TrainingTally t;
  t.returns = ledger.returns;
  t.lengths = ledger.lengths;
  for (const auto& [episode, total] : t.returns) {
    t.reward_sum += total;
    KeepNewest(t.last_100, total, static_cast<double>(t.lengths[episode]));
  }
  t.failed_ids = ledger.failed;
  t.episodes_done = ledger.episodes_done;
  t.env_steps = t.env_steps_before = ledger.env_steps;
  t.published_before = ledger.transitions_published;
  t.committed_before = t.returns.size();
  t.metrics_rows = ledger.metrics_rows;
  t.streamed_steps = ledger.streamed_steps;
  t.batch_reward = ledger.batch_reward;
  t.batch_episodes = ledger.batch_episodes;
  t.train_s_before = ledger.train_s;
  t.resumes = ledger.resumed;
  t.resumes.push_back(resumed);  // later checkpoints' ledgers carry it
  return t;
}

}  // namespace pursuit::services
