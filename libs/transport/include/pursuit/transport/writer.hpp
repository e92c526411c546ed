#pragma once
// A typed DataWriter bound to one topic, QoS chosen by purpose.

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <atomic>
#include <stdexcept>
#include <string>

#include "pursuit/transport/participant.hpp"
#include "pursuit/transport/qos.hpp"

namespace pursuit::transport {

template <typename PubSubT>
class Writer {
 public:
  using Sample = typename PubSubT::type;

  // `partitions` (DDS partition names) add to the default partition, so that readers of the
  // default one still match and a reader can also pick this writer out by name (reader.hpp).
  Writer(Participant& participant, const std::string& topic, Purpose purpose,
         const std::vector<std::string>& partitions = {})
      : publisher_(participant.PublisherIn(partitions)) {
    auto* t = participant.template TopicFor<PubSubT>(topic);
    writer_ = publisher_->create_datawriter(t, WriterQos(purpose), &listener_);
    // Under DDS Security, access control refuses a writer the identity may not publish.
    if (writer_ == nullptr) {
      throw std::runtime_error("cannot create DDS writer for " + topic +
                               " (under the secure profile: is this identity permitted to publish "
                               "it? see deploy/security/make-credentials.sh)");
    }
  }
  ~Writer() { publisher_->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Returns false when the sample could not be queued (e.g. resource limits reached).
  bool Write(const Sample& sample) { return writer_->write(const_cast<Sample*>(&sample)); }
  // For keep-all streams that must not lose a sample: retries while the history is full (each
  // try blocks up to the QoS's max_blocking_time) until written or `keep_trying()` says stop.
  template <typename KeepTrying>
  bool WriteReliably(const Sample& sample, KeepTrying&& keep_trying) {
    while (!Write(sample)) {
      if (!keep_trying()) return false;
    }
    return true;
  }

  // Blocks until every matched reader acknowledged every sample written (true), or for at most
  // `timeout_s` (false): a service that stops sends its last samples before its participant goes.
  bool WaitForAcknowledgments(double timeout_s) {
    return writer_->wait_for_acknowledgments(DdsDuration(timeout_s)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  int MatchedReaders() const { return listener_.matched.load(); }
  // How many times a reader matched, since this writer was made (a reader that comes back counts
  // again): a sample written before the latest match may not have reached that reader.
  uint64_t Matches() const { return listener_.matches.load(); }

 private:
  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    void on_publication_matched(eprosima::fastdds::dds::DataWriter* /*writer*/,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& info)
        override {
      if (info.current_count_change > 0) matches += static_cast<uint64_t>(info.current_count_change);
      matched = info.current_count;
    }
    std::atomic<int> matched{0};
    std::atomic<uint64_t> matches{0};
  };

  eprosima::fastdds::dds::Publisher* publisher_;
  Listener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace pursuit::transport
