#pragma once
// The coordinator's copy of the learner's observation rows, gathered into batches.
//
// The learner answers every observation batch at once; the coordinator's runner only watches
// them (it joins rows into transitions, keeps leases and starts the next episode of an env whose
// attempt ended). Read from the learner's own route, the watcher was a fifth process woken on
// every frame batch of every simulator: on these 2-core VMs a hop between processes costs 75-100
// us, about half the work of a head step (docs/results/pipeline.md). Perception therefore writes the
// watcher's rows to a topic of their own (topics::WatchTopic), gathered across simulators and
// frame batches:
//   - at once when a row ends its attempt: the runner then dispatches the env's next episode, so
//     a slot never idles for the batching;
//   - otherwise once the oldest row gathered is `period_s` old, checked when rows are added and by
//     the caller's clock (FlushIfDue), so rows also go when no frame follows them (a PPO learner
//     holds its actions until the outcomes of its batch's last steps reach it through the runner);
//   - and before a batch grows past `max_rows`.
// Rows keep their order: the runner takes an attempt's rows in step order only. A batch carries
// rows of several simulators, so its simulator_id is empty (the runner reads rows only).

#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

#include "pursuit/msg/control.h"

namespace pursuit::services {

class WatchBatches {
 public:
  using Send = std::function<void(const msg::ObservationBatch&)>;

  WatchBatches(std::string actor, double period_s, size_t max_rows, Send send);

  // Gathers the rows of one answer (sent at `now`, monotonic seconds); sends the gathered batch
  // when a row is terminal, the oldest row is due, or the batch is full.
  void Add(const msg::ObservationBatch& answer, double now);
  // Sends the gathered rows if the oldest is due; for the caller's clock.
  void FlushIfDue(double now);
  // Sends whatever is gathered (at a stop).
  void Flush();

  double PeriodS() const { return period_s_; }
  // When rows were last added (monotonic seconds; 0 before any), so that the caller's clock can
  // tick fast only while rows flow.
  double LastAddS() const;

 private:
  void SendLocked();

  const std::string actor_;
  const double period_s_;
  const size_t max_rows_;
  const Send send_;
  mutable std::mutex mutex_;  // perception's DDS callbacks and its clock thread
  msg::ObservationBatch gathered_;
  double oldest_s_ = 0.0;  // when the oldest gathered row came
  double last_add_s_ = 0.0;
};

}  // namespace pursuit::services
