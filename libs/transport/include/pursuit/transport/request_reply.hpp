#pragma once
// Request/reply over two topics, "<service>/request" and "<service>/reply". Request and reply
// types have `client_id` (string) and `request_id` (uint64) fields: the requester stamps them,
// the replier copies them into its reply, and a requester only accepts replies that carry its own
// client_id and a request_id it is waiting for. Handlers run on the replier's own worker thread,
// never inside a DDS callback, so a long request (an evaluation) does not block reception.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "pursuit/core/blocking_queue.hpp"
#include "pursuit/transport/reader.hpp"
#include "pursuit/transport/writer.hpp"

namespace pursuit::transport {

template <typename ReqPS, typename RepPS>
class Requester {
 public:
  using Request = typename ReqPS::type;
  using Reply = typename RepPS::type;

  Requester(Participant& participant, const std::string& service, std::string client_id)
      : client_id_(std::move(client_id)),
        writer_(participant, service + "/request", Purpose::kRequest),
        reader_(participant, service + "/reply", Purpose::kRequest,
                [this](Reply&& reply) { OnReply(std::move(reply)); }) {}

  // True once a replier is matched both ways (or false after `timeout`).
  bool WaitForService(std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (writer_.MatchedReaders() > 0 && reader_.MatchedWriters() > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // Sends `request` and waits up to `timeout` for its reply; nullopt on timeout, or as soon as
  // `give_up` (checked every 100 ms) says the replier is gone.
  std::optional<Reply> Call(Request request, std::chrono::milliseconds timeout,
                            const std::function<bool()>& give_up = {}) {
    uint64_t id = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      id = ++next_id_;
      waiting_[id] = std::nullopt;
    }
    request.client_id(client_id_);
    request.request_id(id);
    if (!writer_.Write(request)) {
      std::lock_guard<std::mutex> lock(mutex_);
      waiting_.erase(id);
      return std::nullopt;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!waiting_[id].has_value() && std::chrono::steady_clock::now() < until) {
      cv_.wait_for(lock, std::chrono::milliseconds(100), [&] { return waiting_[id].has_value(); });
      if (give_up && !waiting_[id].has_value()) {
        lock.unlock();  // give_up may take other locks
        const bool gone = give_up();
        lock.lock();
        if (gone) break;
      }
    }
    std::optional<Reply> out = std::move(waiting_[id]);
    waiting_.erase(id);
    return out;
  }

 private:
  void OnReply(Reply&& reply) {
    if (reply.client_id() != client_id_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = waiting_.find(reply.request_id());
    if (it == waiting_.end()) return;  // late reply of a request that timed out
    it->second = std::move(reply);
    cv_.notify_all();
  }

  std::string client_id_;
  std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t next_id_ = 0;
  std::map<uint64_t, std::optional<Reply>> waiting_;
  Writer<ReqPS> writer_;
  Reader<RepPS> reader_;
};

template <typename ReqPS, typename RepPS>
class Replier {
 public:
  using Request = typename ReqPS::type;
  using Reply = typename RepPS::type;
  using Handler = std::function<Reply(const Request&)>;

  Replier(Participant& participant, const std::string& service, Handler handler)
      : handler_(std::move(handler)),
        writer_(participant, service + "/reply", Purpose::kRequest),
        reader_(participant, service + "/request", Purpose::kRequest,
                [this](Request&& request) { queue_.Push(std::move(request)); }),
        worker_([this] { Work(); }) {}

  // Requesters whose reply readers this replier's writer has matched. Discovery is not
  // symmetric in time: a requester may see the replier before the replier sees it, and a reply
  // sent before then is lost (replies are volatile).
  int MatchedRequesters() const { return writer_.MatchedReaders(); }

  ~Replier() {
    stop_ = true;
    worker_.join();
  }
  Replier(const Replier&) = delete;
  Replier& operator=(const Replier&) = delete;

 private:
  void Work() {
    while (!stop_) {
      auto request = queue_.Pop(std::chrono::milliseconds(100));
      if (!request) continue;
      Reply reply = handler_(*request);
      reply.client_id(request->client_id());
      reply.request_id(request->request_id());
      writer_.Write(reply);
    }
  }

  Handler handler_;
  core::BlockingQueue<Request> queue_;
  std::atomic<bool> stop_{false};
  Writer<RepPS> writer_;
  Reader<ReqPS> reader_;
  std::thread worker_;
};

}  // namespace pursuit::transport
