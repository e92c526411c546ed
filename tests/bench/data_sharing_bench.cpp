// Does Fast DDS data sharing help the hot path? (issue 14, item 2.) A ping process and an echo
// process on this host bounce one sample back and forth, one in flight, with the hot path's
// batch QoS (transport::WriterQos(Purpose::kBatch), the "local" DDS profile), for each way of
// carrying the same payload:
//   unbounded     sequence<octet>: serialised, sent by the shared-memory transport (as now)
//   bounded       sequence<octet, 65536>, data sharing left to Fast DDS (AUTO: on, one host)
//   bounded-off   the same type with data sharing off: the transport again
//   plain         octet[65536] with its length: data sharing, no serialisation
// It prints the round trip's p50/p99 and the CPU (user + system, both processes) per round trip.
//
//   build/bin/pursuit_data_sharing_bench [--bytes 38400] [--round-trips 20000] [--domain 175]
#include <CLI/CLI.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "process_cpu.hpp"
#include "pursuit/core/clock.hpp"
#include "pursuit/msg/pingPubSubTypes.h"  // generated from idl/ping.idl
#include "pursuit/services/child_process.hpp"
#include "pursuit/transport/participant.hpp"
#include "pursuit/transport/qos.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
using namespace pursuit;

// Payload access that differs between the sequence types and the plain array.
template <typename T>
void SetPayload(T& s, size_t bytes) {
  s.data().assign(bytes, 0x5a);
}
template <>
void SetPayload(bench::PingPlain& s, size_t bytes) {
  s.size(static_cast<uint32_t>(bytes));
  std::fill_n(s.data().begin(), bytes, static_cast<uint8_t>(0x5a));
}

bool UsesDataSharingFiles() {
  // Fast DDS names a data-sharing writer's pool fast_datasharing_<guid> under /dev/shm.
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator("/dev/shm", ec)) {
    if (f.path().filename().string().rfind("fast_datasharing", 0) == 0) return true;
  }
  return false;
}

// One endpoint: reads `in`, and on each sample calls on_sample (in the listener's thread).
template <typename PubSubT>
class Endpoint : public dds::DataReaderListener, public dds::DataWriterListener {
 public:
  using Sample = typename PubSubT::type;
  Endpoint(transport::Participant& p, const std::string& in, const std::string& out,
           bool data_sharing_off)
      : participant_(p) {
    dds::DataWriterQos wq = transport::WriterQos(transport::Purpose::kBatch);
    dds::DataReaderQos rq = transport::ReaderQos(transport::Purpose::kBatch);
    if (data_sharing_off) {
      wq.data_sharing().off();
      rq.data_sharing().off();
    }
    writer_ = p.Publisher()->create_datawriter(p.TopicFor<PubSubT>(out), wq, this);
    reader_ = p.Subscriber()->create_datareader(p.TopicFor<PubSubT>(in), rq, this);
    if (writer_ == nullptr || reader_ == nullptr) throw std::runtime_error("cannot create endpoints");
  }
  ~Endpoint() override {
    reader_->set_listener(nullptr);
    participant_.Subscriber()->delete_datareader(reader_);
    participant_.Publisher()->delete_datawriter(writer_);
  }
  std::function<void(Sample&)> on_sample;
  void Write(Sample& s) { writer_->write(&s); }
  int matched() const { return matched_writers_.load() + matched_readers_.load(); }

  void on_data_available(dds::DataReader* r) override {
    dds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && on_sample) on_sample(sample_);
    }
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
    matched_writers_ = s.current_count;
  }
  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched_readers_ = s.current_count;
  }

 private:
  transport::Participant& participant_;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  Sample sample_;
  std::atomic<int> matched_writers_{0};
  std::atomic<int> matched_readers_{0};
};

std::atomic<bool> g_stop{false};

template <typename PubSubT>
int Echo(transport::Participant& p, bool off) {
  Endpoint<PubSubT> e(p, "bench/ping", "bench/pong", off);
  e.on_sample = [&e](typename PubSubT::type& s) { e.Write(s); };
  std::signal(SIGTERM, [](int) { g_stop = true; });
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return 0;
}

struct Figures {
  double p50_us = 0.0, p99_us = 0.0, cpu_us = 0.0;
  bool data_sharing_files = false;
};

template <typename PubSubT>
Figures Ping(transport::Participant& p, bool off, size_t bytes, int round_trips, pid_t echo) {
  using Sample = typename PubSubT::type;
  Endpoint<PubSubT> e(p, "bench/pong", "bench/ping", off);
  std::mutex m;
  std::condition_variable cv;
  uint64_t answered = 0;
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<size_t>(round_trips));
  e.on_sample = [&](Sample& s) {
    const double us = static_cast<double>(core::MonotonicNanos() - s.sent_ns()) / 1e3;
    std::lock_guard<std::mutex> lock(m);
    if (s.seq() >= 100) rtt_us.push_back(us);  // the first 100 warm up
    answered = s.seq() + 1;
    cv.notify_one();
  };
  const double until = core::MonotonicSeconds() + 10.0;
  while (e.matched() < 2 && core::MonotonicSeconds() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the echo's side matches too
  Sample s;
  SetPayload(s, bytes);
  double cpu0 = 0.0;
  for (int i = 0; i < round_trips + 100; ++i) {
    if (i == 100) cpu0 = bench::CpuSeconds(getpid()) + bench::CpuSeconds(echo);
    s.seq(static_cast<uint64_t>(i));
    s.sent_ns(core::MonotonicNanos());
    e.Write(s);
    std::unique_lock<std::mutex> lock(m);
    if (!cv.wait_for(lock, std::chrono::seconds(2), [&] { return answered > s.seq(); })) {
      throw std::runtime_error("no answer to ping " + std::to_string(i) + " in 2 s");
    }
  }
  Figures f;
  f.cpu_us = (bench::CpuSeconds(getpid()) + bench::CpuSeconds(echo) - cpu0) * 1e6 / round_trips;
  f.data_sharing_files = UsesDataSharingFiles();
  std::sort(rtt_us.begin(), rtt_us.end());
  f.p50_us = rtt_us[rtt_us.size() / 2];
  f.p99_us = rtt_us[rtt_us.size() * 99 / 100];
  return f;
}

template <typename PubSubT>
int Run(const std::string& role, transport::Participant& p, bool off, size_t bytes, int trips,
        pid_t echo, Figures* out) {
  if (role == "echo") return Echo<PubSubT>(p, off);
  *out = Ping<PubSubT>(p, off, bytes, trips, echo);
  return 0;
}

int RunVariant(const std::string& role, const std::string& variant, int domain, size_t bytes,
               int trips, pid_t echo, Figures* out) {
  transport::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "data-sharing-bench-" + role;
  transport::Participant p(o);
  if (variant == "unbounded") return Run<bench::PingUnboundedPubSubType>(role, p, false, bytes, trips, echo, out);
  if (variant == "bounded") return Run<bench::PingBoundedPubSubType>(role, p, false, bytes, trips, echo, out);
  if (variant == "bounded-off") return Run<bench::PingBoundedPubSubType>(role, p, true, bytes, trips, echo, out);
  if (variant == "plain") return Run<bench::PingPlainPubSubType>(role, p, false, bytes, trips, echo, out);
  throw std::invalid_argument("unknown variant " + variant);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pursuit_data_sharing_bench: one sample's round trip between two processes, "
               "unbounded type vs bounded types with Fast DDS data sharing"};
  std::string role = "ping";
  std::string only;
  int bytes = 38400;
  int trips = 20000;
  int domain = 175;
  app.add_option("--bytes", bytes, "payload per sample (38400: the head's 2-slot frames; "
                                   "6144: the snake's)")->check(CLI::Range(1, 65536));
  app.add_option("--round-trips", trips, "round trips measured per variant")
      ->check(CLI::PositiveNumber);
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232));
  app.add_option("--variant", only, "one variant only: unbounded, bounded, bounded-off, plain")
      ->check(CLI::IsMember({"unbounded", "bounded", "bounded-off", "plain"}));
  app.add_option("--role", role, "internal: ping (measures) or echo (answers)")
      ->check(CLI::IsMember({"ping", "echo"}));
  CLI11_PARSE(app, argc, argv);
  try {
    if (role == "echo") return RunVariant("echo", only, domain, 0, 0, 0, nullptr);
    std::printf("%-12s %9s %9s %14s %s\n", "variant", "p50 us", "p99 us", "CPU us/trip",
                "data-sharing pools in /dev/shm");
    const std::vector<std::string> variants =
        only.empty() ? std::vector<std::string>{"unbounded", "bounded", "bounded-off", "plain"}
                     : std::vector<std::string>{only};
    for (const auto& v : variants) {
      // The echo stops (SIGTERM) when `echo` goes out of scope, whatever the ping did.
      services::ChildProcess echo({services::ExecutableDirectory() + "/pursuit_data_sharing_bench",
                                   "--role", "echo", "--variant", v, "--domain",
                                   std::to_string(domain)},
                                  (std::filesystem::temp_directory_path() /
                                   "pursuit-data-sharing-echo.log").string());
      Figures f;
      RunVariant("ping", v, domain, static_cast<size_t>(bytes), trips, echo.Pid(), &f);
      std::printf("%-12s %9.1f %9.1f %14.1f %s\n", v.c_str(), f.p50_us, f.p99_us, f.cpu_us,
                  f.data_sharing_files ? "yes" : "no");
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pursuit_data_sharing_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
