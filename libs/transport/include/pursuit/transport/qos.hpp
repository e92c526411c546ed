#pragma once
// QoS is chosen by purpose, here and nowhere else (DESIGN.md §4).

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace pursuit::transport {

enum class Purpose {
  kControl,     // per-env control streams: reliable, volatile, a few samples per instance
  kBatch,       // the hot path's batches, one topic for all writers: reliable, volatile, unkeyed
  kRouted,      // hot-path batches on a topic of one receiver (an actor's observations, a
                // simulator's actions): as kBatch, but transient-local, so that a writer created
                // when its receiver first shows up loses nothing to matching (DESIGN.md §4)
  kExperience,  // pooled transitions: reliable, keep-all with bounded resources; readers free
                // each payload once taken (ReaderQos)
  kLatched,     // state a late joiner needs (snapshots, run config): transient-local keep-last-1
  kHeartbeat,   // service status: volatile keep-last-1, with a deadline and automatic liveliness
  kRequest,     // request/reply traffic: reliable, volatile
};

eprosima::fastdds::dds::DataWriterQos WriterQos(Purpose purpose);
eprosima::fastdds::dds::DataReaderQos ReaderQos(Purpose purpose);

// Seconds as a DDS duration (leases, deadlines, heartbeat periods).
eprosima::fastrtps::Duration_t DdsDuration(double seconds);

// Resource limits, set on purpose: Fast DDS's defaults allow 10 instances (keys) per topic, so
// the 11th env's control samples (keyed by env id) and the 11th service's heartbeats (keyed by
// service id) were rejected, and their episodes stalled until their leases ran out.
inline constexpr int kMaxEnvsPerDomain = 512;      // instances of each control topic
inline constexpr int kMaxServicesPerDomain = 256;  // instances of the status topic
inline constexpr int kMaxClientsPerService = 64;   // instances of a request or latched topic
inline constexpr int kControlDepth = 32;           // samples kept per env and control topic
// Batches kept per writer of a batch topic: one per simulator and step is in flight in lock-step,
// so the depth only covers repairs of batches lost under load.
inline constexpr int kBatchDepth = 64;
// How long a hot-path sample sent to a reader counts as on its way before a NACK for it is
// answered (WriterQos: Fast DDS's default, 0, costs a wake-up of its event thread per sample).
inline constexpr double kNackSuppressionS = 0.01;

// Liveliness lease and status period of heartbeats, in seconds. A peer that misses its lease is
// considered gone.
inline constexpr double kHeartbeatPeriodS = 0.25;
inline constexpr double kLivelinessLeaseS = 1.0;

}  // namespace pursuit::transport
