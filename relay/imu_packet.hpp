// End-to-end radio packet carrying IMU (and optionally encoder) samples inside one XBee RF
// payload (<= 100 bytes). Layout, little-endian:
//   0  format   bits 0-3 encoding, bit 4 encoder field present, bits 5-7 version (2)
//   1  stream id
//   2  sample count
//   3  flags    bit 0 re-sent from the capsule's log (backfill), bit 1 increment form,
//               bit 2 the time block follows
//   4  sequence (uint32, per stream, +1 per packet; backfill packets have their own count)
//   8  sequence number of the first sample (uint32; the others follow it, +1 each)
//  [12 sample time of the first sample (uint64 ns, model time)
//   20 sample interval (uint32 ns): sample i is at first time + i * interval]  time block
//  12 or 24  samples
//  end CRC-32 (ISO-HDLC) over everything before it
// The time block lets the surface publish what the packet says alone (the capsule's stream
// carries it); the radio-only synthetic load leaves it out, since its receiver regenerates the
// schedule, and keeps the 12-octet header of version 1.
// Encodings: the ADIS16488A's own output registers - 16-bit *_OUT (gyro 0.02 deg/s, accel
// 0.8 mg, magnetometer 0.1 mgauss per LSB; datasheet Rev. E, Tables 11/15/19) or 32-bit
// *_OUT:*_LOW pairs (LSB/65536; the magnetometer has no LOW register and is widened), as the
// thesis counts 9 x 32 bits = 288 bits per sample - or IEEE-754 float32 in SI units.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace ridanet::relay {

// A sample as the packer takes it (SI units, DDS-free).
struct PackedImuSample {
  std::array<double, 3> gyro_radps{};
  std::array<double, 3> accel_mps2{};
  std::array<double, 3> mag_gauss{};
  std::int32_t encoder_counts = 0;
};

enum class SampleEncoding : std::uint8_t { adis16488a_16 = 1, adis16488a_32 = 2, float32 = 3 };
std::optional<SampleEncoding> parse_sample_encoding(std::string_view name);
std::string_view sample_encoding_name(SampleEncoding e);

inline constexpr std::size_t kImuPacketHeaderOctets = 12;
inline constexpr std::size_t kImuPacketTimeOctets = 12;  // the optional time block
inline constexpr std::size_t kImuPacketCrcOctets = 4;
inline constexpr std::uint8_t kImuPacketVersion = 2;

struct PacketFormat {
  SampleEncoding encoding = SampleEncoding::adis16488a_32;
  bool encoder = false;
  bool timed = false;  // carries the time block
  [[nodiscard]] std::size_t sample_octets() const;
  [[nodiscard]] std::size_t header_octets() const {
    return kImuPacketHeaderOctets + (timed ? kImuPacketTimeOctets : 0);
  }
};

// Most samples that fit `max_payload_octets` (0 when not even one fits).
std::size_t samples_per_packet(const PacketFormat& format, std::size_t max_payload_octets);

struct ImuPacket {
  PacketFormat format;
  std::uint8_t stream_id = 0;
  bool backfill = false;
  bool increment_form = false;
  std::uint32_t sequence = 0;
  std::uint32_t first_sample_index = 0;
  std::uint64_t first_sample_time_ns = 0;  // with format.timed
  std::uint32_t interval_ns = 0;           // with format.timed
  std::vector<PackedImuSample> samples;
  [[nodiscard]] std::uint64_t sample_time_ns(std::size_t i) const {
    return first_sample_time_ns + static_cast<std::uint64_t>(i) * interval_ns;
  }
};

std::vector<std::uint8_t> encode_imu_packet(const ImuPacket& packet);

enum class PacketDecodeError { none, too_short, bad_crc, bad_format, length_mismatch };
std::string_view to_string(PacketDecodeError e);
struct PacketDecodeResult {
  PacketDecodeError error = PacketDecodeError::none;
  ImuPacket packet;
  [[nodiscard]] bool ok() const { return error == PacketDecodeError::none; }
};
PacketDecodeResult decode_imu_packet(std::span<const std::uint8_t> bytes);

// The sample as the packet carries it: encode then decode. A source that publishes samples
// already quantised like this crosses the radio bit for bit (ridanet verify relies on it).
PackedImuSample quantised(const PackedImuSample& s, const PacketFormat& format);

// One LSB of each quantity in the encoding (SI), to state quantisation error.
struct QuantisationStep {
  double gyro_radps = 0.0;
  double accel_mps2 = 0.0;
  double mag_gauss = 0.0;
};
QuantisationStep quantisation_step(SampleEncoding e);

}  // namespace ridanet::relay
