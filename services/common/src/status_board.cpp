#include "pursuit/services/status_board.hpp"

#include <unistd.h>

#include <cstdlib>
#include <iterator>

#include "pursuit/core/clock.hpp"
#include "pursuit/core/logging.hpp"
#include "pursuit/msg/schema_hash.hpp"
#include "pursuit/services/sample_limits.hpp"
#include "pursuit/services/topics.hpp"

namespace pursuit::services {

std::string AnnouncedSchemaHash() {
  const char* override_hash = std::getenv("PURSUIT_SCHEMA_HASH_OVERRIDE");
  if (override_hash != nullptr && *override_hash != '\0') return override_hash;
  return msg::kSchemaHash;
}

std::string HostName() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

std::string MakeServiceId(const std::string& kind, const std::string& suffix) {
  std::string id = kind + "-" + HostName() + "-" + std::to_string(::getpid());
  if (!suffix.empty()) id += "-" + suffix;
  return id;
}

StatusPublisher::StatusPublisher(transport::Participant& participant, ServiceIdentity identity,
                                 std::function<Counters()> counters)
    : identity_(std::move(identity)),
      counters_(std::move(counters)),
      writer_(participant, topics::kStatus, transport::Purpose::kHeartbeat),
      started_s_(core::MonotonicSeconds()),
      thread_([this] { Loop(); }) {}

StatusPublisher::~StatusPublisher() {
  stop_ = true;
  thread_.join();
  PublishNow("stopped");
}

void StatusPublisher::PublishNow(const std::string& state) {
  msg::ServiceStatus s;
  s.service_id(identity_.service_id);
  s.kind(identity_.kind);
  s.host(HostName());
  s.pid(static_cast<uint32_t>(::getpid()));
  s.slots(identity_.slots);
  s.schema_hash(AnnouncedSchemaHash());
  s.state(state);
  s.uptime_s(core::MonotonicSeconds() - started_s_);
  for (const auto& [name, value] : counters_ ? counters_() : Counters{}) {
    msg::NamedValue nv;
    nv.name(name);
    nv.value(value);
    s.counters().push_back(nv);
  }
  writer_.Write(s);
}

void StatusPublisher::Loop() {
  const auto period = std::chrono::duration<double>(transport::kHeartbeatPeriodS);
  while (!stop_) {
    PublishNow("running");
    const auto until = std::chrono::steady_clock::now() + period;
    while (!stop_ && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
}

PeerDirectory::PeerDirectory(transport::Participant& participant)
    : participant_(participant),
      our_hash_(AnnouncedSchemaHash()),
      reader_(participant, topics::kStatus, transport::Purpose::kHeartbeat,
              [this](msg::ServiceStatus&& s) { OnStatus(std::move(s)); }) {}

void PeerDirectory::OnStatus(msg::ServiceStatus&& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const bool known = peers_.count(status.service_id()) != 0;
  if (!known && peers_.size() >= kMaxPeers) {
    // Anybody can announce services: peers long silent make room, and beyond the limit a new
    // one is not listed (counted).
    const double now = core::MonotonicSeconds();
    for (auto it = peers_.begin(); it != peers_.end();) {
      it = now - it->second.last_seen_s > kForgetPeerS ? peers_.erase(it) : std::next(it);
    }
    if (peers_.size() >= kMaxPeers) {
      ++unlisted_;
      return;
    }
  }
  PeerInfo& info = peers_[status.service_id()];
  info.schema_ok = status.schema_hash() == our_hash_;
  if (!info.schema_ok && !known && LogThisRefusal(++mismatches_)) {
    core::Logger("peers")->error(
        "refusing {} '{}' (host {}, pid {}): its message schema hash {} differs from ours {}; "
        "rebuild it from the same IDL",
        status.kind(), status.service_id(), status.host(), status.pid(), status.schema_hash(),
        our_hash_);
  }
  info.last_seen_s = core::MonotonicSeconds();
  info.status = std::move(status);
}

std::vector<msg::ServiceStatus> PeerDirectory::Live(const std::string& kind) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = core::MonotonicSeconds();
  std::vector<msg::ServiceStatus> out;
  for (const auto& [id, info] : peers_) {
    if (!info.schema_ok || now - info.last_seen_s > kPeerSilenceS) continue;
    if (info.status.state() != "running") continue;
    if (!kind.empty() && info.status.kind() != kind) continue;
    out.push_back(info.status);
  }
  return out;
}

std::vector<PeerInfo> PeerDirectory::All() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = core::MonotonicSeconds();
  std::vector<PeerInfo> out;
  for (const auto& [id, info] : peers_) {
    if (now - info.last_seen_s <= kPeerSilenceS) out.push_back(info);
  }
  return out;
}

size_t PeerDirectory::Refused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  size_t n = unlisted_;
  for (const auto& [id, info] : peers_) n += info.schema_ok ? 0 : 1;
  return n;
}

double CounterValue(const msg::ServiceStatus& status, const std::string& name, double fallback) {
  for (const auto& c : status.counters()) {
    if (c.name() == name) return c.value();
  }
  return fallback;
}

}  // namespace pursuit::services
