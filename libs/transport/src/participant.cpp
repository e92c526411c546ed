#include "pursuit/transport/participant.hpp"

#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <mutex>
#include <stdexcept>

#include "pursuit/transport/shm_cleanup.hpp"

namespace pursuit::transport {

namespace dds = eprosima::fastdds::dds;

namespace {
eprosima::fastrtps::Duration_t Seconds(double s) {
  const auto whole = static_cast<int32_t>(s);
  return {whole, static_cast<uint32_t>((s - whole) * 1e9)};
}
}  // namespace

namespace {
// Intra-process delivery calls a reader's listener inside the writer's write(). Services do their
// work in listeners and write onwards, so services hosted in one process (the integration tests)
// would recurse through the whole episode and deadlock on their own locks. Delivery between
// participants of one process therefore goes through the transports, as between processes.
void DisableIntraprocessDelivery() {
  static std::once_flag once;
  std::call_once(once, [] {
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  });
}
}  // namespace

Participant::Participant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  DisableIntraprocessDelivery();
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::invalid_argument("DDS domain id " + std::to_string(options.domain_id) +
                                " is out of range; accepted: [0, 232]");
  }
  // Start from the factory's default, which honours an XML profile given through
  // FASTRTPS_DEFAULT_PROFILES_FILE (e.g. deploy/dds/discovery-server.xml) and the
  // ROS_DISCOVERY_SERVER environment variable.
  dds::DomainParticipantQos qos = dds::DomainParticipantFactory::get_instance()->get_default_participant_qos();
  qos.name(options.name);
  // Never the port of a killed process (see shm_cleanup.hpp), unless the user's XML profile
  // fixed the id.
  if (qos.wire_protocol().participant_id < 0) {
    qos.wire_protocol().participant_id =
        ChooseParticipantId(options.domain_id, "/dev/shm", static_cast<int>(::getpid() % 120));
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = Seconds(options.lease_s);
  discovery.leaseDuration_announcementperiod = Seconds(options.announcement_s);
  participant_ =
      dds::DomainParticipantFactory::get_instance()->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant on domain " +
                             std::to_string(options.domain_id));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

dds::Topic* Participant::CreateTopic(const std::string& name, const std::string& type) {
  dds::Topic* topic = participant_->create_topic(name, type, dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("cannot create DDS topic " + name);
  topics_[name] = topic;
  return topic;
}

}  // namespace pursuit::transport
