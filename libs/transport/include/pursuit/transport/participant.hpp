#pragma once
// One DomainParticipant per process (or per hosted service in tests), owning its publisher,
// subscriber, registered types and topics. Writers and readers (writer.hpp, reader.hpp) are
// separate RAII objects that must be destroyed before their Participant.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pursuit/transport/handshake_watch.hpp"

namespace pursuit::transport {

struct ParticipantOptions {
  int domain_id = 0;
  std::string name = "pursuit";
  // Participant lease: a process that dies is dropped by its peers after this long (Fast DDS's
  // default is 20 s). Dead services are detected sooner, by their status heartbeats (2 s, see
  // PeerDirectory); this lease only frees DDS's resources. It was 2 s, and under a load average
  // of 16 one side expired the other while the other did not: Fast DDS then re-discovers the
  // participant but never re-matches its endpoints (eProsima/Fast-DDS#155), and an evaluator
  // lost both simulators of its run for good. 10 s outlasts any stall seen here.
  double lease_s = 10.0;
  double announcement_s = 0.5;
  // A built-in DDS profile's name or an XML file (dds_profile.hpp); "" means
  // $PURSUIT_DDS_PROFILE, or "local" without it.
  std::string dds_profile = {};
};

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers PubSubT's type (once) and returns the topic `name` of that type.
  template <typename PubSubT>
  eprosima::fastdds::dds::Topic* TopicFor(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new PubSubT());
    const std::string type_name = type.get_type_name();
    if (registered_.count(type_name) == 0) {
      type.register_type(participant_);
      registered_[type_name] = true;
    }
    return CreateTopic(name, type_name);
  }

  // The publisher (subscriber) whose PartitionQos is `partitions`, made on first use and owned
  // by this participant; {} is the default partition's, Publisher() (Subscriber()).
  eprosima::fastdds::dds::Publisher* PublisherIn(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* SubscriberIn(const std::vector<std::string>& partitions);

  eprosima::fastdds::dds::DomainParticipant* Raw() { return participant_; }
  eprosima::fastdds::dds::Publisher* Publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* Subscriber() { return subscriber_; }
  int DomainId() const { return domain_id_; }
  // This participant's GUID prefix, as Fast DDS prints it.
  std::string Guid() const;
  // Under DDS Security, the credentialed peers whose authentication has not ended
  // `older_than_s` after their discovery (handshake_watch.hpp); without security, none.
  std::vector<StalledHandshake> StalledHandshakes(double older_than_s) const;
  // The other participants this one discovered on its domain (HandshakeLedger::Peers).
  std::vector<std::string> DiscoveredPeers() const { return handshakes_.Peers(); }

 private:
  class DiscoveryListener;
  eprosima::fastdds::dds::Topic* CreateTopic(const std::string& name, const std::string& type);

  int domain_id_;
  HandshakeLedger handshakes_;
  std::unique_ptr<DiscoveryListener> listener_;  // outlives participant_ (deleted in ~Participant)
  bool authenticates_ = false;                   // DDS Security's authentication is on
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, bool> registered_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Publisher*> partitioned_publishers_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Subscriber*> partitioned_subscribers_;
};

}  // namespace pursuit::transport
