#include "pursuit/transport/qos.hpp"

namespace pursuit::transport {

namespace dds = eprosima::fastdds::dds;

eprosima::fastrtps::Duration_t DdsDuration(double seconds) {
  const auto whole = static_cast<int32_t>(seconds);
  return {whole, static_cast<uint32_t>((seconds - whole) * 1e9)};
}

namespace {

template <typename Qos>
void Limit(Qos& qos, int instances, int per_instance) {
  qos.resource_limits().max_instances = instances;
  qos.resource_limits().max_samples_per_instance = per_instance;
  qos.resource_limits().max_samples = instances * per_instance;
}

template <typename Qos>
void Apply(Purpose purpose, Qos& qos) {
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  switch (purpose) {
    case Purpose::kControl:
      // Lock-step envs have one sample per topic in flight; the depth covers repairs of samples
      // lost under load (a reader asks for them after the next heartbeat, see WriterQos).
      qos.history().depth = kControlDepth;
      Limit(qos, kMaxEnvsPerDomain, kControlDepth);
      break;
    case Purpose::kBatch:
      qos.history().depth = kBatchDepth;
      Limit(qos, 1, kBatchDepth);
      break;
    case Purpose::kRouted:
      // Transient-local over a short history: the only late joiner of a routed topic is a
      // restarted receiver, which is handed at most kBatchDepth batches it then finds stale.
      qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().depth = kBatchDepth;
      Limit(qos, 1, kBatchDepth);
      break;
    case Purpose::kExperience:
      qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
      qos.resource_limits().max_samples = 8192;
      qos.resource_limits().max_instances = 4;
      qos.resource_limits().max_samples_per_instance = 2048;
      break;
    case Purpose::kLatched:
      qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().depth = 1;
      Limit(qos, kMaxClientsPerService, 1);
      break;
    case Purpose::kHeartbeat:
      // Volatile: a latched "running" of a process killed with SIGKILL was replayed to every
      // directory created until its participant's lease ran out, so a fresh coordinator counted a
      // dead learner as live. Heartbeats come every kHeartbeatPeriodS, so a late joiner waits
      // no longer than that.
      qos.history().depth = 1;
      Limit(qos, kMaxServicesPerDomain, 1);
      qos.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
      qos.liveliness().lease_duration = DdsDuration(kLivelinessLeaseS);
      qos.liveliness().announcement_period = DdsDuration(kLivelinessLeaseS / 4.0);
      qos.deadline().period = DdsDuration(4.0 * kHeartbeatPeriodS);
      break;
    case Purpose::kRequest:
      qos.history().depth = 32;
      Limit(qos, kMaxClientsPerService, 32);
      break;
  }
}
}  // namespace

dds::DataWriterQos WriterQos(Purpose purpose) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  Apply(purpose, qos);
  if (purpose == Purpose::kControl || purpose == Purpose::kBatch || purpose == Purpose::kRouted) {
    // Fast DDS repairs a lost reliable sample only after the writer's next heartbeat (default
    // every 3 s): under load a dropped Observation stalled its episode until the lease expired.
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50000000);
    // A sample sent to a reader stays "underway" for the nack suppression time, then waits for
    // its acknowledgment. Fast DDS's default of 0 turns it over at once, on the participant's
    // event thread: a wake-up of that thread for every sample written. On the hot path that was
    // 5,200 wake-ups per second in the learner alone, and 10 ms cut the head's 2 x 2 overhead per
    // step from 85-94 to 58-66 us (docs/results/pipeline.md). A sample lost on the way is still
    // repaired at the reader's next NACK, which answers a heartbeat (every 50 ms at most).
    qos.reliable_writer_qos().times.nackSupressionDuration = DdsDuration(kNackSuppressionS);
  }
  if (purpose == Purpose::kExperience) {
    // Keep-all samples stay in the writer until every reader acknowledged them, and readers
    // acknowledge after a heartbeat (Fast DDS default: every 3 s). Streaming PPO experience
    // publishes hundreds of small samples per second, which filled the history between two
    // heartbeats and made write() time out after 100 ms: transitions were lost. Heartbeats every
    // 50 ms free the history promptly, and a full history blocks the writer up to 2 s (the
    // caller retries, see Writer::WriteReliably), so experience is back-pressured, never dropped.
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50000000);
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(2, 0);
  }
  return qos;
}

dds::DataReaderQos ReaderQos(Purpose purpose) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  Apply(purpose, qos);
  if (purpose == Purpose::kExperience) {
    // Each of a reader's history slots keeps the largest payload it ever held (Fast DDS's
    // default memory policy), and a keep-all experience reader has up to 8,192 of them: a peer
    // flooding 2.4 MB experience samples grew the learner by 800 MiB on a machine fast enough to
    // send 416 of them in 15 s (CI, 2026-12-24). Payloads allocated on arrival and freed once
    // taken bound it by the samples in flight. The hot path's readers keep the default: a
    // malloc per batch there is not free, and 64 slots bound them already.
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  }
  return qos;
}

}  // namespace pursuit::transport
