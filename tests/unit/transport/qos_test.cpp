#include "pursuit/transport/qos.hpp"

#include <gtest/gtest.h>

namespace pursuit::transport {
namespace {

TEST(Qos, HotPathWritersHoldASentSampleBeforeAnsweringANackForIt) {
  // Fast DDS's default (0) wakes the event thread for every sample written.
  const auto expected = DdsDuration(kNackSuppressionS);
  for (const Purpose p : {Purpose::kControl, Purpose::kBatch, Purpose::kRouted}) {
    const auto q = WriterQos(p);
    EXPECT_EQ(q.reliable_writer_qos().times.nackSupressionDuration, expected);
    EXPECT_EQ(q.reliable_writer_qos().times.heartbeatPeriod, DdsDuration(0.05));
    EXPECT_EQ(q.reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  }
  // Experience keeps Fast DDS's default: it is back-pressured, not latency-bound.
  EXPECT_EQ(WriterQos(Purpose::kExperience).reliable_writer_qos().times.nackSupressionDuration,
            eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT.reliable_writer_qos()
                .times.nackSupressionDuration);
}

TEST(Qos, OnlyExperienceReadersFreeTheirPayloadsOnceTaken) {
  EXPECT_EQ(ReaderQos(Purpose::kExperience).endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE);
  EXPECT_EQ(ReaderQos(Purpose::kBatch).endpoint().history_memory_policy,
            eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT.endpoint().history_memory_policy);
}

}  // namespace
}  // namespace pursuit::transport
