// The BHA's synthetic IMU stream: samples at a fixed rate, packed `samples_per_packet` to a
// radio packet (relay/imu_packet.hpp: stream id, 32-bit sequence, CRC-32). Sample values are a
// deterministic function of the sample index (a capsule spinning at the R-IDA rate in a
// tilted hole), so any party that knows the stream parameters can regenerate packet `seq`
// byte for byte: the surface uses that to prove that nothing corrupted passed the CRC.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "relay/imu_packet.hpp"
#include "relay/phy_constants.hpp"
#include "relay/scenario.hpp"

namespace ridanet::relay {

struct SyntheticStreamParams {
  std::uint8_t stream_id = 1;
  double sample_rate_hz = 5.0;
  PacketFormat format;
  std::size_t samples_per_packet = 0;    // 0: as many as fit max_payload_octets
  std::size_t max_payload_octets = 100;  // XBee RF payload limit (radio preset)
  TimeNs epoch_ns = 0;                   // model time of sample 0
};

// The stream a scenario's BHA sends: its sample rate, packing and the radio's payload limit.
SyntheticStreamParams synthetic_stream_for(const Scenario& s);

struct SourcePacket {
  std::uint32_t sequence = 0;
  TimeNs ready_ns = 0;  // time of its last sample: the packet cannot leave before
  std::vector<std::uint8_t> bytes;
};

class SyntheticSource {
 public:
  explicit SyntheticSource(SyntheticStreamParams params);

  // Model time at which sample `index` is taken.
  [[nodiscard]] TimeNs sample_time_ns(std::uint64_t index) const;
  // Model time at which packet `sequence` is complete.
  [[nodiscard]] TimeNs ready_ns(std::uint32_t sequence) const;
  // The packet `sequence`, byte for byte (pure function of the parameters).
  [[nodiscard]] std::vector<std::uint8_t> packet_bytes(std::uint32_t sequence) const;
  // The next packet not yet taken, if it is ready at `now_ns`.
  std::optional<SourcePacket> poll(TimeNs now_ns);
  // The next packet not yet taken, whatever the time (saturating source: as fast as taken).
  SourcePacket take();
  [[nodiscard]] TimeNs next_ready_ns() const { return ready_ns(next_sequence_); }
  [[nodiscard]] std::uint32_t next_sequence() const { return next_sequence_; }
  [[nodiscard]] std::size_t samples_per_packet() const { return per_packet_; }
  [[nodiscard]] std::size_t packet_octets() const;
  [[nodiscard]] const SyntheticStreamParams& params() const { return params_; }

 private:
  SyntheticStreamParams params_;
  std::size_t per_packet_ = 1;
  std::uint32_t next_sequence_ = 0;
};

// The synthetic sample at `index` (SI units).
PackedImuSample synthetic_sample(std::uint64_t index, double sample_rate_hz);

}  // namespace ridanet::relay
