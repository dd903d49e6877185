#include "services/relay_station/control_packets.hpp"

#include <cstring>

#include "relay/crc.hpp"

namespace ridanet::station {
namespace {

// Little-endian on the wire; the host is little-endian (x86-64, as the XBee MCU side).
class Out {
 public:
  explicit Out(uint8_t stream) { b_ = {stream, kControlPacketVersion}; }
  template <class T>
  Out& put(T v) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    b_.insert(b_.end(), raw, raw + sizeof(T));
    return *this;
  }
  std::vector<uint8_t> finish() {
    put<uint32_t>(relay::crc32(b_));
    return std::move(b_);
  }

 private:
  std::vector<uint8_t> b_;
};

class In {
 public:
  // Valid when the stream id, version, length and CRC all check.
  In(std::span<const uint8_t> b, uint8_t stream, std::size_t body_octets) : b_(b) {
    const std::size_t total = 2 + body_octets + 4;
    if (b.size() != total || b[0] != stream || b[1] != kControlPacketVersion) return;
    uint32_t crc = 0;
    std::memcpy(&crc, b.data() + total - 4, 4);
    ok_ = crc == relay::crc32(b.first(total - 4));
  }
  bool ok() const { return ok_; }
  template <class T>
  T get() {
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }

 private:
  std::span<const uint8_t> b_;
  std::size_t at_ = 2;
  bool ok_ = false;
};

constexpr std::size_t kCommandBody = 4 + 4 + 1 + 8 * 4 + 8 + 8;
constexpr std::size_t kStatusBody = 4 + 8 + 4 + 1 + 1 + 8 + 8 + 4 * 4;
constexpr std::size_t kBackfillBody = 4 + 4 + 4 + 4;

}  // namespace

std::vector<uint8_t> encode_motor_command(const MotorCommand& c) {
  return Out(kMotorCommandStreamId)
      .put<uint32_t>(c.command_id)
      .put<uint32_t>(c.motor_id)
      .put<uint8_t>(static_cast<uint8_t>(c.mode))
      .put<double>(c.rate_radps)
      .put<double>(c.amplitude_rad)
      .put<double>(c.step_rad)
      .put<double>(c.duration_s)
      .put<uint64_t>(c.issued_time_ns)
      .put<uint64_t>(c.auth_tag)
      .finish();
}

std::optional<MotorCommand> decode_motor_command(std::span<const uint8_t> bytes) {
  In in(bytes, kMotorCommandStreamId, kCommandBody);
  if (!in.ok()) return std::nullopt;
  MotorCommand c;
  c.command_id = in.get<uint32_t>();
  c.motor_id = in.get<uint32_t>();
  const auto mode = in.get<uint8_t>();
  if (mode > static_cast<uint8_t>(MotorMode::MOTOR_STEP)) return std::nullopt;
  c.mode = static_cast<MotorMode>(mode);
  c.rate_radps = in.get<double>();
  c.amplitude_rad = in.get<double>();
  c.step_rad = in.get<double>();
  c.duration_s = in.get<double>();
  c.issued_time_ns = in.get<uint64_t>();
  c.auth_tag = in.get<uint64_t>();
  return c;
}

std::vector<uint8_t> encode_motor_status(const MotorStatus& s) {
  return Out(kMotorStatusStreamId)
      .put<uint32_t>(s.motor_id)
      .put<uint64_t>(s.time_ns)
      .put<uint32_t>(s.last_command_id)
      .put<uint8_t>(static_cast<uint8_t>(s.last_verdict))
      .put<uint8_t>(static_cast<uint8_t>(s.mode))
      .put<double>(s.angle_rad)
      .put<double>(s.rate_radps)
      .put<uint32_t>(s.accepted)
      .put<uint32_t>(s.rejected_auth)
      .put<uint32_t>(s.rejected_replay)
      .put<uint32_t>(s.rejected_range)
      .finish();
}

std::optional<MotorStatus> decode_motor_status(std::span<const uint8_t> bytes) {
  In in(bytes, kMotorStatusStreamId, kStatusBody);
  if (!in.ok()) return std::nullopt;
  MotorStatus s;
  s.motor_id = in.get<uint32_t>();
  s.time_ns = in.get<uint64_t>();
  s.last_command_id = in.get<uint32_t>();
  const auto verdict = in.get<uint8_t>();
  const auto mode = in.get<uint8_t>();
  if (verdict > static_cast<uint8_t>(MotorVerdict::VERDICT_REJECTED_RANGE) ||
      mode > static_cast<uint8_t>(MotorMode::MOTOR_STEP))
    return std::nullopt;
  s.last_verdict = static_cast<MotorVerdict>(verdict);
  s.mode = static_cast<MotorMode>(mode);
  s.angle_rad = in.get<double>();
  s.rate_radps = in.get<double>();
  s.accepted = in.get<uint32_t>();
  s.rejected_auth = in.get<uint32_t>();
  s.rejected_replay = in.get<uint32_t>();
  s.rejected_range = in.get<uint32_t>();
  return s;
}

std::vector<uint8_t> encode_backfill_request(const BackfillRequest& r) {
  return Out(kBackfillStreamId)
      .put<uint32_t>(r.capsule_id)
      .put<uint32_t>(r.request_id)
      .put<uint32_t>(r.first_sequence)
      .put<uint32_t>(r.last_sequence)
      .finish();
}

std::optional<BackfillRequest> decode_backfill_request(std::span<const uint8_t> bytes) {
  In in(bytes, kBackfillStreamId, kBackfillBody);
  if (!in.ok()) return std::nullopt;
  BackfillRequest r;
  r.capsule_id = in.get<uint32_t>();
  r.request_id = in.get<uint32_t>();
  r.first_sequence = in.get<uint32_t>();
  r.last_sequence = in.get<uint32_t>();
  if (r.last_sequence < r.first_sequence) return std::nullopt;
  return r;
}

std::optional<uint8_t> control_stream_of(std::span<const uint8_t> bytes) {
  if (bytes.size() < 2 || bytes[1] != kControlPacketVersion) return std::nullopt;
  if (bytes[0] < kMotorCommandStreamId || bytes[0] > kBackfillStreamId) return std::nullopt;
  return bytes[0];
}

}  // namespace ridanet::station
