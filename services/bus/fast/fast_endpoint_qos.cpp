#include "services/bus/fast/fast_endpoint_qos.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>

namespace ridanet::bus::fast {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

// Keep-all writers hold unacknowledged samples per instance up to this many, then write()
// blocks for kMaxBlocking and fails: a bound on memory when a reliable reader stalls. 16384
// samples are ~160 s of the 100 Hz IMU stream, far beyond any participant lease.
constexpr int32_t kKeepAllSamplesPerInstance = 16384;
// Instances (keys) per topic and endpoint: above the 4000 participants a network profile allows
// per host (network_profile.cpp), so every station of a string fits.
constexpr int32_t kMaxInstances = 4096;
// How long a reliable write() may block on a full history before it reports RETCODE_TIMEOUT
// (Fast's default is 100 ms, too short for a cross-process burst on 2 shared cores).
constexpr std::chrono::milliseconds kMaxBlocking{1000};
// Reliable writers' heartbeat period: Cyclone DDS 0.10's default (Internal/HeartbeatInterval).
constexpr std::chrono::milliseconds kHeartbeatPeriod{100};
// Delay of a reliable writer's first heartbeat to a newly matched reader (Fast's default 12 ms).
constexpr std::chrono::nanoseconds kInitialHeartbeatDelay{0};
// Automatic liveliness is asserted this many times per lease (the brief: about lease/3).
constexpr int64_t kLivelinessAssertsPerLease = 3;

Duration_t duration(std::chrono::nanoseconds ns) {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(ns);
  return Duration_t(static_cast<int32_t>(s.count()), static_cast<uint32_t>((ns - s).count()));
}

template <class FastQos>
void set_common(FastQos& q, const Qos& qos) {
  q.reliability().kind = qos.reliability == Reliability::reliable
                             ? dds::RELIABLE_RELIABILITY_QOS
                             : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = duration(kMaxBlocking);
  q.durability().kind = qos.durability == Durability::transient_local
                            ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : dds::VOLATILE_DURABILITY_QOS;
  if (qos.history == History::keep_all) {
    q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    q.history().depth = 1;  // ignored for keep-all
    q.resource_limits().max_samples_per_instance = kKeepAllSamplesPerInstance;
  } else {
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = qos.depth;
    q.resource_limits().max_samples_per_instance = qos.depth;
  }
  // Keys are capsule/station ids: hundreds of instances per topic. Fast's default of 10
  // instances would make write() fail on the 11th station. The limits stay finite: Fast 2.9
  // sizes a keyed keep-last history as depth * max_instances, so LENGTH_UNLIMITED (-1) there
  // gives a negative history size (measured: every write() then fails with RETCODE_TIMEOUT).
  q.resource_limits().max_instances = kMaxInstances;
  const int64_t total = int64_t{kMaxInstances} * q.resource_limits().max_samples_per_instance;
  q.resource_limits().max_samples =
      static_cast<int32_t>(std::min<int64_t>(total, std::numeric_limits<int32_t>::max()));

  q.liveliness().kind = qos.liveliness == Liveliness::manual_by_topic
                            ? dds::MANUAL_BY_TOPIC_LIVELINESS_QOS
                            : dds::AUTOMATIC_LIVELINESS_QOS;
  if (qos.liveliness_lease) q.liveliness().lease_duration = duration(*qos.liveliness_lease);
  if (qos.deadline) q.deadline().period = duration(*qos.deadline);

  // Same-host data sharing would move samples through /dev/shm instead of the bus's UDP
  // transport (and leave files behind when a process is killed: DDS-NOTES).
  q.data_sharing().off();
}

}  // namespace

dds::DataWriterQos writer_qos(const Qos& qos) {
  dds::DataWriterQos q;
  set_common(q, qos);
  if (qos.liveliness_lease)
    q.liveliness().announcement_period =
        duration(*qos.liveliness_lease / kLivelinessAssertsPerLease);
  // Heartbeats while samples are unacknowledged. Fast's default period is 3 s: a Cyclone reader
  // that matches after the Fast writer's first samples waits for the next heartbeat before it
  // accepts any data (measured: nothing arrived in 2.4 s of writes). Cyclone's own period.
  q.reliable_writer_qos().times.heartbeatPeriod = duration(kHeartbeatPeriod);
  // A Cyclone reader accepts no data from a reliable writer before that writer's first
  // heartbeat, and a volatile one then starts after the heartbeat's last sequence number: a
  // sample written between the match and Fast's first heartbeat (default 12 ms later) is
  // never delivered. Heartbeat at once on every new match.
  q.reliable_writer_qos().times.initialHeartbeatDelay = duration(kInitialHeartbeatDelay);
  // XCDR1 (Fast 2.9's default, set explicitly): with XCDR2 Cyclone 0.10 does not match or
  // drops samples (DDS-NOTES, "Interop").
  q.representation().m_value.clear();
  q.representation().m_value.push_back(dds::XCDR_DATA_REPRESENTATION);
  return q;
}

dds::DataReaderQos reader_qos(const Qos& qos) {
  dds::DataReaderQos q;
  set_common(q, qos);
  q.type_consistency().representation.m_value.clear();
  q.type_consistency().representation.m_value.push_back(dds::XCDR_DATA_REPRESENTATION);
  return q;
}

dds::PublisherQos publisher_qos(const std::vector<std::string>& partitions) {
  dds::PublisherQos q;
  q.partition().clear();
  for (const auto& p : partitions) q.partition().push_back(p.c_str());
  return q;
}

dds::SubscriberQos subscriber_qos(const std::vector<std::string>& partitions) {
  dds::SubscriberQos q;
  q.partition().clear();
  for (const auto& p : partitions) q.partition().push_back(p.c_str());
  return q;
}

std::vector<std::string> partition_key(std::vector<std::string> partitions) {
  std::sort(partitions.begin(), partitions.end());
  partitions.erase(std::unique(partitions.begin(), partitions.end()), partitions.end());
  return partitions;
}

}  // namespace ridanet::bus::fast
