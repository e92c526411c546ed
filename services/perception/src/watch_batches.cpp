#include "pursuit/services/watch_batches.hpp"

#include <utility>

namespace pursuit::services {

WatchBatches::WatchBatches(std::string actor, double period_s, size_t max_rows, Send send)
    : actor_(std::move(actor)), period_s_(period_s), max_rows_(max_rows), send_(std::move(send)) {
  gathered_.actor(actor_);
}

void WatchBatches::Add(const msg::ObservationBatch& answer, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_add_s_ = now;
  bool ends_an_attempt = false;
  for (const auto& row : answer.rows()) {
    if (gathered_.rows().size() >= max_rows_) SendLocked();
    if (gathered_.rows().empty()) oldest_s_ = now;
    gathered_.rows().push_back(row);
    ends_an_attempt = ends_an_attempt || row.terminal();
  }
  if (gathered_.rows().empty()) return;
  gathered_.frame_publish_ns(answer.frame_publish_ns());
  if (ends_an_attempt || now - oldest_s_ >= period_s_) SendLocked();
}

void WatchBatches::FlushIfDue(double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!gathered_.rows().empty() && now - oldest_s_ >= period_s_) SendLocked();
}

void WatchBatches::Flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!gathered_.rows().empty()) SendLocked();
}

double WatchBatches::LastAddS() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_add_s_;
}

void WatchBatches::SendLocked() {
  // Sent under the lock: two threads sending at once could otherwise reorder an attempt's rows.
  send_(gathered_);
  gathered_.rows().clear();
}

}  // namespace pursuit::services
