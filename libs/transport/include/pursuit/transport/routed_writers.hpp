#pragma once
// Writers of one message type to many receivers, each receiver on its own topic
// (`prefix` + route, e.g. pursuit/action_batch/<simulator id>): a receiver is sent only the
// samples meant for it, instead of every sample of the domain to filter (DESIGN.md §4).
//
// A route's writer is created the first time something is written to it and lives as long as
// this object. Writes come from DDS callbacks, where Fast DDS must not create entities (doing so
// stalled the participant: heartbeats stopped and peers were declared gone), so a new route's
// writer is made on this object's own thread, and samples for it wait there until it exists. The
// topic's QoS is kRouted, transient-local, so the first samples also wait in the writer for the
// receiver's reader to match instead of being lost.
//
// A route known in advance can be opened (Open) before anything is written to it: its writer
// then matches its readers ahead of the first sample. Readers of one route that are not in lock
// step (a learner answers observations while the coordinator only watches them) need that: the
// history is kBatchDepth samples, and a watcher whose reader matched a lazily made writer after
// the first kBatchDepth samples never saw the first steps of its episodes.
//
// Routes are capped (`max_routes`): each is a topic and a writer, and a route name can come
// from a sample anyone on the domain wrote, so a sender cannot make this object grow without end.

#include <condition_variable>
#include <deque>
#include <map>
#include <cstddef>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>

#include "pursuit/transport/writer.hpp"

namespace pursuit::transport {

template <typename PubSubT>
class RoutedWriters {
 public:
  using Sample = typename PubSubT::type;

  RoutedWriters(Participant& participant, std::string prefix,
                size_t max_routes = std::numeric_limits<size_t>::max())
      : participant_(participant),
        prefix_(std::move(prefix)),
        max_routes_(max_routes),
        maker_([this] { MakeWriters(); }) {}
  ~RoutedWriters() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    maker_.join();
  }
  RoutedWriters(const RoutedWriters&) = delete;
  RoutedWriters& operator=(const RoutedWriters&) = delete;

  // Has the route's writer made ahead of its first sample, if it has none: queued for this
  // object's thread, like a first Write, so it exists soon after. False for a new route beyond
  // max_routes.
  bool Open(const std::string& route) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (routes_.count(route) != 0) return true;
    if (routes_.size() >= max_routes_) return false;
    routes_.insert(route);
    waiting_.emplace_back(route, std::nullopt);
    wake_.notify_one();
    return true;
  }

  // False, and nothing written, for a new route beyond max_routes.
  bool Write(const std::string& route, const Sample& sample) {
    Writer<PubSubT>* writer = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = writers_.find(route);
      if (it == writers_.end()) {
        if (routes_.count(route) == 0) {
          if (routes_.size() >= max_routes_) return false;
          routes_.insert(route);
        }
        waiting_.emplace_back(route, sample);  // in order, behind any others of this route
        wake_.notify_one();
        return true;
      }
      writer = it->second.get();
    }
    writer->Write(sample);  // writers are never removed while this object lives
    return true;
  }

 private:
  void MakeWriters() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stopping_ || !waiting_.empty(); });
      if (stopping_) return;
      const std::string route = waiting_.front().first;
      lock.unlock();
      auto made = std::make_unique<Writer<PubSubT>>(participant_, prefix_ + route,
                                                    Purpose::kRouted);
      lock.lock();
      // The route's waiting samples go out in order before it is listed, so that a Write of
      // this route from now on comes after them.
      for (auto it = waiting_.begin(); it != waiting_.end();) {
        if (it->first == route) {
          if (it->second) made->Write(*it->second);
          it = waiting_.erase(it);
        } else {
          ++it;
        }
      }
      writers_.emplace(route, std::move(made));
    }
  }

  Participant& participant_;
  std::string prefix_;
  size_t max_routes_;
  std::mutex mutex_;
  std::set<std::string> routes_;  // with a writer or waiting for one
  std::condition_variable wake_;
  bool stopping_ = false;
  std::map<std::string, std::unique_ptr<Writer<PubSubT>>> writers_;
  std::deque<std::pair<std::string, std::optional<Sample>>> waiting_;  // none: opened only
  std::thread maker_;  // last: started once everything it uses exists
};

}  // namespace pursuit::transport
