#pragma once
// A typed DataReader that hands every valid sample to a callback. Callbacks run on a Fast DDS
// thread: they must be short and must not throw (services push into their own queue).

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pursuit/transport/participant.hpp"
#include "pursuit/transport/qos.hpp"

namespace pursuit::transport {

// Who wrote a sample: a hash of its DataWriter's GUID (participant prefix and entity id), the
// same for every sample of one writer. 0 is never a writer.
using WriterId = uint64_t;

inline WriterId WriterOf(const eprosima::fastdds::dds::InstanceHandle_t& publication) {
  WriterId h = 1469598103934665603ULL;  // FNV-1a over the 16 bytes of the handle
  const auto& handle = publication.value;
  for (size_t i = 0; i < 16; ++i) h = (h ^ static_cast<uint8_t>(handle[i])) * 1099511628211ULL;
  return h == 0 ? 1 : h;
}
inline WriterId WriterOf(const eprosima::fastdds::dds::SampleInfo& info) {
  return WriterOf(info.publication_handle);
}

template <typename PubSubT>
class Reader {
 public:
  using Sample = typename PubSubT::type;
  using Callback = std::function<void(Sample&&)>;
  // Receives every sample that was available at once: the natural batch for batched work.
  using BatchCallback = std::function<void(std::vector<Sample>&&)>;
  // Called with the number of writers still alive when a matched writer loses liveliness.
  using LivelinessCallback = std::function<void(int alive_writers)>;
  // As BatchCallback, with the writer of each sample (writers[i] wrote batch[i]): a receiver can
  // hold the samples of one episode to the writer that sent its first (hostile peers).
  using SourcedBatchCallback =
      std::function<void(std::vector<Sample>&& batch, std::vector<WriterId>&& writers)>;

  Reader(Participant& participant, const std::string& topic, Purpose purpose, Callback callback,
         LivelinessCallback on_liveliness = nullptr)
      : participant_(participant),
        listener_(std::move(callback), nullptr, std::move(on_liveliness)) {
    Create(topic, purpose);
  }
  // With `partitions` (DDS partition names, '*' and '?' as wildcards) the reader matches only
  // the writers in a matching partition (writer.hpp): the others never send it a sample.
  Reader(Participant& participant, const std::string& topic, Purpose purpose,
         BatchCallback callback, const std::vector<std::string>& partitions = {})
      : participant_(participant), listener_(nullptr, std::move(callback), nullptr) {
    Create(topic, purpose, partitions);
  }
  Reader(Participant& participant, const std::string& topic, Purpose purpose,
         SourcedBatchCallback callback, const std::vector<std::string>& partitions = {})
      : participant_(participant), listener_(nullptr, nullptr, nullptr) {
    listener_.sourced_callback = std::move(callback);
    Create(topic, purpose, partitions);
  }
  ~Reader() {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int MatchedWriters() const { return listener_.matched.load(); }
  // Whether `writer` (WriterOf a sample) is matched now. A writer is unmatched when it is deleted
  // or its participant leaves the domain or falls silent for its lease (ParticipantOptions).
  bool Matched(WriterId writer) const {
    std::lock_guard<std::mutex> lock(listener_.writers_mutex);
    return listener_.matched_writers.count(writer) != 0;
  }
  // How many times a matched writer went away, since this reader was made: a receiver that holds
  // state per writer looks again when it changes.
  uint64_t Unmatches() const { return listener_.unmatches.load(); }

 private:
  void Create(const std::string& topic, Purpose purpose,
              const std::vector<std::string>& partitions = {}) {
    auto* t = participant_.template TopicFor<PubSubT>(topic);
    subscriber_ = participant_.SubscriberIn(partitions);
    reader_ = subscriber_->create_datareader(t, ReaderQos(purpose), &listener_);
    if (reader_ == nullptr) throw std::runtime_error("cannot create DDS reader for " + topic);
  }

  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    Listener(Callback cb, BatchCallback bcb, LivelinessCallback lcb)
        : callback(std::move(cb)), batch_callback(std::move(bcb)), on_liveliness(std::move(lcb)) {}

    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      Sample sample;
      std::vector<Sample> batch;
      std::vector<WriterId> writers;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
          if (sourced_callback) {
            batch.push_back(std::move(sample));
            writers.push_back(WriterOf(info));
          } else if (batch_callback) {
            batch.push_back(std::move(sample));
          } else {
            callback(std::move(sample));
          }
        }
        sample = Sample();
      }
      if (batch.empty()) return;
      if (sourced_callback) {
        sourced_callback(std::move(batch), std::move(writers));
      } else if (batch_callback) {
        batch_callback(std::move(batch));
      }
    }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader* /*reader*/,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& info)
        override {
      {
        const WriterId writer = WriterOf(info.last_publication_handle);
        std::lock_guard<std::mutex> lock(writers_mutex);
        if (info.current_count_change > 0) matched_writers.insert(writer);
        if (info.current_count_change < 0) matched_writers.erase(writer);
      }
      if (info.current_count_change < 0) ++unmatches;
      matched = info.current_count;
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader* /*reader*/,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& status)
        override {
      if (on_liveliness && status.not_alive_count_change > 0) on_liveliness(status.alive_count);
    }

    Callback callback;
    BatchCallback batch_callback;
    SourcedBatchCallback sourced_callback;
    LivelinessCallback on_liveliness;
    std::atomic<int> matched{0};
    mutable std::mutex writers_mutex;
    std::set<WriterId> matched_writers;
    std::atomic<uint64_t> unmatches{0};
  };

  Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace pursuit::transport
