#include "relay/imu_packet.hpp"

#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "relay/crc.hpp"

namespace ridanet::relay {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kStandardGravity_mps2 = 9.80665;
// ADIS16488A 16-bit output register scales (datasheet Rev. E).
constexpr double kGyroLsb16_radps = 0.02 * kDegToRad;
constexpr double kAccelLsb16_mps2 = 0.8e-3 * kStandardGravity_mps2;
constexpr double kMagLsb_gauss = 0.1e-3;
constexpr double kLowWordScale = 65536.0;

template <typename Int>
Int quantise(double value, double lsb) {
  const double q = std::round(value / lsb);
  const double lo = static_cast<double>(std::numeric_limits<Int>::min());
  const double hi = static_cast<double>(std::numeric_limits<Int>::max());
  if (!(q == q)) return 0;  // NaN
  return static_cast<Int>(std::fmin(std::fmax(q, lo), hi));
}

void put_u16(std::vector<std::uint8_t>& o, std::uint16_t v) {
  o.push_back(static_cast<std::uint8_t>(v));
  o.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_u32(std::vector<std::uint8_t>& o, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) o.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u64(std::vector<std::uint8_t>& o, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) o.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint16_t get_u16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}
std::uint32_t get_u32(std::span<const std::uint8_t> b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[at + i]) << (8 * i);
  return v;
}
std::uint64_t get_u64(std::span<const std::uint8_t> b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}
constexpr std::uint8_t kFlagBackfill = 0x01;
constexpr std::uint8_t kFlagIncrement = 0x02;
constexpr std::uint8_t kFlagTimed = 0x04;
constexpr std::uint8_t kKnownFlags = kFlagBackfill | kFlagIncrement | kFlagTimed;

void put_value(std::vector<std::uint8_t>& o, SampleEncoding e, double v, double lsb16) {
  switch (e) {
    case SampleEncoding::adis16488a_16:
      put_u16(o, static_cast<std::uint16_t>(quantise<std::int16_t>(v, lsb16)));
      break;
    case SampleEncoding::adis16488a_32:
      put_u32(o, static_cast<std::uint32_t>(quantise<std::int32_t>(v, lsb16 / kLowWordScale)));
      break;
    case SampleEncoding::float32:
      put_u32(o, std::bit_cast<std::uint32_t>(static_cast<float>(v)));
      break;
  }
}

double get_value(std::span<const std::uint8_t> b, std::size_t& at, SampleEncoding e, double lsb16) {
  switch (e) {
    case SampleEncoding::adis16488a_16: {
      const auto raw = static_cast<std::int16_t>(get_u16(b, at));
      at += 2;
      return raw * lsb16;
    }
    case SampleEncoding::adis16488a_32: {
      const auto raw = static_cast<std::int32_t>(get_u32(b, at));
      at += 4;
      return raw * (lsb16 / kLowWordScale);
    }
    case SampleEncoding::float32: {
      const float f = std::bit_cast<float>(get_u32(b, at));
      at += 4;
      return static_cast<double>(f);
    }
  }
  return 0.0;
}
}  // namespace

std::optional<SampleEncoding> parse_sample_encoding(std::string_view name) {
  if (name == "adis16488a-16") return SampleEncoding::adis16488a_16;
  if (name == "adis16488a-32") return SampleEncoding::adis16488a_32;
  if (name == "float32") return SampleEncoding::float32;
  return std::nullopt;
}

std::string_view sample_encoding_name(SampleEncoding e) {
  switch (e) {
    case SampleEncoding::adis16488a_16:
      return "adis16488a-16";
    case SampleEncoding::adis16488a_32:
      return "adis16488a-32";
    case SampleEncoding::float32:
      return "float32";
  }
  return "?";
}

std::size_t PacketFormat::sample_octets() const {
  const std::size_t per_value = encoding == SampleEncoding::adis16488a_16 ? 2 : 4;
  return 9 * per_value + (encoder ? 4 : 0);
}

std::size_t samples_per_packet(const PacketFormat& format, std::size_t max_payload_octets) {
  const std::size_t fixed = format.header_octets() + kImuPacketCrcOctets;
  if (max_payload_octets <= fixed) return 0;
  return std::min<std::size_t>(255, (max_payload_octets - fixed) / format.sample_octets());
}

QuantisationStep quantisation_step(SampleEncoding e) {
  switch (e) {
    case SampleEncoding::adis16488a_16:
      return {kGyroLsb16_radps, kAccelLsb16_mps2, kMagLsb_gauss};
    case SampleEncoding::adis16488a_32:
      // The magnetometer keeps its 16-bit resolution (no LOW register).
      return {kGyroLsb16_radps / kLowWordScale, kAccelLsb16_mps2 / kLowWordScale, kMagLsb_gauss};
    case SampleEncoding::float32:
      break;
  }
  return {0.0, 0.0, 0.0};
}

std::vector<std::uint8_t> encode_imu_packet(const ImuPacket& p) {
  if (p.samples.size() > 255) throw std::length_error("IMU packet holds at most 255 samples");
  std::vector<std::uint8_t> o;
  o.reserve(p.format.header_octets() + p.samples.size() * p.format.sample_octets() +
            kImuPacketCrcOctets);
  o.push_back(static_cast<std::uint8_t>((static_cast<unsigned>(p.format.encoding) & 0xFu) |
                                        (p.format.encoder ? 0x10u : 0u) |
                                        (kImuPacketVersion << 5)));
  o.push_back(p.stream_id);
  o.push_back(static_cast<std::uint8_t>(p.samples.size()));
  o.push_back(static_cast<std::uint8_t>((p.backfill ? kFlagBackfill : 0) |
                                        (p.increment_form ? kFlagIncrement : 0) |
                                        (p.format.timed ? kFlagTimed : 0)));
  put_u32(o, p.sequence);
  put_u32(o, p.first_sample_index);
  if (p.format.timed) {
    put_u64(o, p.first_sample_time_ns);
    put_u32(o, p.interval_ns);
  }
  // The 32-bit magnetometer is the 16-bit register widened (no MAGN LOW register).
  const double mag_lsb = p.format.encoding == SampleEncoding::adis16488a_32
                             ? kMagLsb_gauss * kLowWordScale
                             : kMagLsb_gauss;
  for (const auto& s : p.samples) {
    for (double v : s.gyro_radps) put_value(o, p.format.encoding, v, kGyroLsb16_radps);
    for (double v : s.accel_mps2) put_value(o, p.format.encoding, v, kAccelLsb16_mps2);
    for (double v : s.mag_gauss) {
      if (p.format.encoding == SampleEncoding::adis16488a_32) {
        put_u32(o, static_cast<std::uint32_t>(
                       static_cast<std::int32_t>(quantise<std::int16_t>(v, kMagLsb_gauss))));
      } else {
        put_value(o, p.format.encoding, v, mag_lsb);
      }
    }
    if (p.format.encoder) put_u32(o, static_cast<std::uint32_t>(s.encoder_counts));
  }
  put_u32(o, crc32(o));
  return o;
}

PackedImuSample quantised(const PackedImuSample& s, const PacketFormat& format) {
  ImuPacket p;
  p.format = format;
  p.samples.push_back(s);
  return decode_imu_packet(encode_imu_packet(p)).packet.samples.at(0);
}

std::string_view to_string(PacketDecodeError e) {
  switch (e) {
    case PacketDecodeError::none:
      return "ok";
    case PacketDecodeError::too_short:
      return "too short";
    case PacketDecodeError::bad_crc:
      return "bad CRC-32";
    case PacketDecodeError::bad_format:
      return "unknown format";
    case PacketDecodeError::length_mismatch:
      return "length does not match sample count";
  }
  return "?";
}

PacketDecodeResult decode_imu_packet(std::span<const std::uint8_t> b) {
  PacketDecodeResult r;
  if (b.size() < kImuPacketHeaderOctets + kImuPacketCrcOctets) {
    r.error = PacketDecodeError::too_short;
    return r;
  }
  const std::size_t body = b.size() - kImuPacketCrcOctets;
  if (crc32(b.first(body)) != get_u32(b, body)) {
    r.error = PacketDecodeError::bad_crc;
    return r;
  }
  const unsigned enc = b[0] & 0xFu;
  if ((b[0] >> 5) != kImuPacketVersion || enc < 1 || enc > 3) {
    r.error = PacketDecodeError::bad_format;
    return r;
  }
  ImuPacket& p = r.packet;
  p.format.encoding = static_cast<SampleEncoding>(enc);
  p.format.encoder = (b[0] & 0x10u) != 0;
  p.stream_id = b[1];
  const std::size_t count = b[2];
  if ((b[3] & ~kKnownFlags) != 0) {
    r.error = PacketDecodeError::bad_format;
    return r;
  }
  p.backfill = (b[3] & kFlagBackfill) != 0;
  p.increment_form = (b[3] & kFlagIncrement) != 0;
  p.format.timed = (b[3] & kFlagTimed) != 0;
  p.sequence = get_u32(b, 4);
  p.first_sample_index = get_u32(b, 8);
  if (p.format.timed) {
    if (body < p.format.header_octets()) {
      r.error = PacketDecodeError::too_short;
      return r;
    }
    p.first_sample_time_ns = get_u64(b, 12);
    p.interval_ns = get_u32(b, 20);
  }
  if (p.format.header_octets() + count * p.format.sample_octets() != body) {
    r.error = PacketDecodeError::length_mismatch;
    return r;
  }
  std::size_t at = p.format.header_octets();
  p.samples.resize(count);
  for (auto& s : p.samples) {
    for (double& v : s.gyro_radps) v = get_value(b, at, p.format.encoding, kGyroLsb16_radps);
    for (double& v : s.accel_mps2) v = get_value(b, at, p.format.encoding, kAccelLsb16_mps2);
    for (double& v : s.mag_gauss) {
      if (p.format.encoding == SampleEncoding::adis16488a_32) {
        v = static_cast<std::int32_t>(get_u32(b, at)) * kMagLsb_gauss;
        at += 4;
      } else {
        v = get_value(b, at, p.format.encoding, kMagLsb_gauss);
      }
    }
    if (p.format.encoder) {
      s.encoder_counts = static_cast<std::int32_t>(get_u32(b, at));
      at += 4;
    }
  }
  return r;
}

}  // namespace ridanet::relay
