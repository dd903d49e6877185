// The control packets on the radio (services/relay_station/control_packets.hpp): every field
// round-trips exactly — a motor command's doubles bit for bit, since its authentication tag
// covers them — a flipped bit anywhere is refused, and no control packet is taken for an IMU
// packet (relay/imu_packet.hpp) or the other way round.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "relay/imu_packet.hpp"
#include "services/relay_station/control_packets.hpp"

using namespace ridanet;
using namespace ridanet::station;

namespace {

MotorCommand command() {
  MotorCommand c;
  c.motor_id = 7;
  c.command_id = 123456;
  c.mode = MotorMode::MOTOR_CONSTANT_RATE;
  c.rate_radps = 281.25 * std::acos(-1.0) / 180.0;  // not exact in float: must survive exactly
  c.amplitude_rad = 0.1;
  c.step_rad = -0.0;
  c.duration_s = 120.0;
  c.issued_time_ns = 0xFEDCBA9876543210ull;
  c.auth_tag = 0x0123456789ABCDEFull;
  return c;
}

template <class Decode>
void every_bit_flip_refused(const std::vector<uint8_t>& bytes, Decode decode) {
  for (std::size_t i = 0; i < bytes.size() * 8; ++i) {
    auto b = bytes;
    b[i / 8] ^= static_cast<uint8_t>(1u << (i % 8));
    EXPECT_FALSE(decode(b).has_value()) << "bit " << i;
  }
}

}  // namespace

TEST(ControlPackets, MotorCommandRoundTripsBitForBit) {
  const auto c = command();
  const auto bytes = encode_motor_command(c);
  EXPECT_LE(bytes.size(), 100u);  // XBee RF payload
  const auto d = decode_motor_command(bytes);
  ASSERT_TRUE(d.has_value());
  EXPECT_TRUE(*d == c);
  EXPECT_EQ(std::bit_cast<uint64_t>(d->rate_radps), std::bit_cast<uint64_t>(c.rate_radps));
  EXPECT_TRUE(std::signbit(d->step_rad));
  every_bit_flip_refused(bytes, [](const auto& b) { return decode_motor_command(b); });
}

TEST(ControlPackets, MotorStatusAndBackfillRoundTrip) {
  MotorStatus s;
  s.motor_id = 1;
  s.time_ns = 99;
  s.last_command_id = 5;
  s.last_verdict = MotorVerdict::VERDICT_REJECTED_REPLAY;
  s.mode = MotorMode::MOTOR_STEP;
  s.angle_rad = 12.5;
  s.rate_radps = -1.25;
  s.accepted = 4;
  s.rejected_auth = 3;
  s.rejected_replay = 2;
  s.rejected_range = 1;
  const auto sb = encode_motor_status(s);
  ASSERT_TRUE(decode_motor_status(sb).has_value());
  EXPECT_TRUE(*decode_motor_status(sb) == s);
  every_bit_flip_refused(sb, [](const auto& b) { return decode_motor_status(b); });
  BackfillRequest r{1, 42, 100, 250};
  const auto rb = encode_backfill_request(r);
  ASSERT_TRUE(decode_backfill_request(rb).has_value());
  EXPECT_TRUE(*decode_backfill_request(rb) == r);
  every_bit_flip_refused(rb, [](const auto& b) { return decode_backfill_request(b); });
  // A range that ends before it starts is not a request.
  EXPECT_FALSE(decode_backfill_request(encode_backfill_request({1, 43, 9, 8})).has_value());
}

TEST(ControlPackets, NeverMistakenForImuPackets) {
  relay::ImuPacket p;
  p.format = {relay::SampleEncoding::adis16488a_32, true, true};
  p.stream_id = 1;
  p.samples.resize(1);
  const auto imu = relay::encode_imu_packet(p);
  EXPECT_FALSE(control_stream_of(imu).has_value());
  EXPECT_FALSE(decode_motor_status(imu).has_value());
  const auto cmd = encode_motor_command(command());
  EXPECT_EQ(control_stream_of(cmd), kMotorCommandStreamId);
  EXPECT_FALSE(relay::decode_imu_packet(cmd).ok());
  EXPECT_FALSE(decode_motor_status(cmd).has_value());
  EXPECT_FALSE(decode_backfill_request(cmd).has_value());
}
