#include "pursuit/transport/participant.hpp"

#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <mutex>
#include <sstream>
#include <stdexcept>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/errors.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/transport/dds_profile.hpp"
#include "pursuit/transport/qos.hpp"
#include "pursuit/transport/shm_cleanup.hpp"

namespace pursuit::transport {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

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

// The participant QoS of `profile`. Fast DDS keeps loaded profiles for the life of the process
// and refuses a second profile of the same name, so a process loads one profile, once.
dds::DomainParticipantQos QosFromProfile(const DdsProfile& profile) {
  static std::mutex mutex;
  static std::string loaded;  // the profile's name, once loaded
  std::lock_guard<std::mutex> lock(mutex);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  if (loaded.empty()) {
    if (factory->load_XML_profiles_string(profile.xml.c_str(), profile.xml.size()) !=
        ReturnCode_t::RETCODE_OK) {
      throw core::UsageError(profile.source + " is not a valid Fast DDS XML profile (Fast DDS "
                             "logs why above)");
    }
    loaded = profile.name;
  } else if (loaded != profile.name) {
    throw core::UsageError("this process runs under DDS profile '" + loaded +
                           "' and cannot also use '" + profile.name + "'");
  }
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (factory->get_participant_qos_from_profile(kParticipantProfileName, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw core::UsageError(profile.source + " has no participant profile named '" +
                           std::string(kParticipantProfileName) + "'");
  }
  return qos;
}
template <typename Guid>
std::string PrefixOf(const Guid& guid) {
  std::ostringstream out;
  out << guid.guidPrefix;
  return out.str();
}

// Whether the participant QoS turns DDS Security's authentication on.
bool Authenticates(const dds::DomainParticipantQos& qos) {
  return eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(
             qos.properties(), "dds.sec.auth.plugin") != nullptr;
}
}  // namespace

// Feeds the participant's HandshakeLedger from Fast DDS's discovery and authentication events,
// and logs them (debug level: `--log-level debug` shows which peers a process met and
// authenticated).
class Participant::DiscoveryListener final : public dds::DomainParticipantListener {
 public:
  DiscoveryListener(HandshakeLedger& ledger, std::string me)
      : ledger_(ledger), me_(std::move(me)) {}

  void on_participant_discovery(
      dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const std::string guid = PrefixOf(info.info.m_guid);
    const std::string name = info.info.m_participantName.c_str();
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT: {
        const bool credentialed = !info.info.identity_token_.class_id().empty();
        core::Logger("dds")->debug("{} discovered {} ({}{})", me_, name, guid,
                                   credentialed ? ", with credentials" : "");
        ledger_.Discovered(guid, name, credentialed, core::MonotonicSeconds());
        break;
      }
      case Status::REMOVED_PARTICIPANT:
      case Status::DROPPED_PARTICIPANT:
        core::Logger("dds")->debug("{} lost {} ({})", me_, name, guid);
        ledger_.Removed(guid);
        break;
      default:
        break;
    }
  }

  void onParticipantAuthentication(
      dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    const std::string guid = PrefixOf(info.guid);
    core::Logger("dds")->debug("{} {} {}", me_,
                               info.status == Status::AUTHORIZED_PARTICIPANT ? "authenticated"
                                                                             : "refused",
                               guid);
    ledger_.Decided(guid);
  }

 private:
  HandshakeLedger& ledger_;
  const std::string me_;
};

Participant::Participant(const ParticipantOptions& options) : domain_id_(options.domain_id) {
  DisableIntraprocessDelivery();
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::invalid_argument("DDS domain id " + std::to_string(options.domain_id) +
                                " is out of range; accepted: [0, 232]");
  }
  // The process's DDS profile (dds_profile.hpp). Fast DDS still honours ROS_DISCOVERY_SERVER.
  const std::string choice =
      options.dds_profile.empty() ? DdsProfileFromEnvironment() : options.dds_profile;
  dds::DomainParticipantQos qos =
      QosFromProfile(ResolveDdsProfile(choice, ProfileVariables(options.name)));
  qos.name(options.name);
  // Never the port of a killed process (see shm_cleanup.hpp), unless the user's XML profile
  // fixed the id.
  if (qos.wire_protocol().participant_id < 0) {
    qos.wire_protocol().participant_id =
        ChooseParticipantId(options.domain_id, "/dev/shm", static_cast<int>(::getpid() % 120));
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = DdsDuration(options.lease_s);
  discovery.leaseDuration_announcementperiod = DdsDuration(options.announcement_s);
  // Only the discovery events reach the listener.
  authenticates_ = Authenticates(qos);
  listener_ = std::make_unique<DiscoveryListener>(handshakes_, options.name);
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      options.domain_id, qos, listener_.get(), dds::StatusMask::none());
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

std::string Participant::Guid() const { return PrefixOf(participant_->guid()); }

std::vector<StalledHandshake> Participant::StalledHandshakes(double older_than_s) const {
  if (!authenticates_) return {};
  return handshakes_.Stalled(core::MonotonicSeconds(), older_than_s);
}

dds::Topic* Participant::CreateTopic(const std::string& name, const std::string& type) {
  dds::Topic* topic = participant_->create_topic(name, type, dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("cannot create DDS topic " + name);
  topics_[name] = topic;
  return topic;
}

dds::Publisher* Participant::PublisherIn(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return publisher_;
  std::lock_guard<std::mutex> lock(mutex_);
  auto& publisher = partitioned_publishers_[partitions];
  if (publisher == nullptr) {
    dds::PublisherQos qos = dds::PUBLISHER_QOS_DEFAULT;
    for (const auto& p : partitions) qos.partition().push_back(p.c_str());
    publisher = participant_->create_publisher(qos);
    if (publisher == nullptr) throw std::runtime_error("cannot create DDS publisher");
  }
  return publisher;
}

dds::Subscriber* Participant::SubscriberIn(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return subscriber_;
  std::lock_guard<std::mutex> lock(mutex_);
  auto& subscriber = partitioned_subscribers_[partitions];
  if (subscriber == nullptr) {
    dds::SubscriberQos qos = dds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& p : partitions) qos.partition().push_back(p.c_str());
    subscriber = participant_->create_subscriber(qos);
    if (subscriber == nullptr) throw std::runtime_error("cannot create DDS subscriber");
  }
  return subscriber;
}

}  // namespace pursuit::transport
