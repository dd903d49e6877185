// The relay's words for a dropped payload (services/relay_station/payload_description.hpp):
// each kind of packet the string carries is named with the number a reader would look for in
// the other processes' logs (the navigator's command id, the surface's request id and range,
// the capsule's packet sequence), and anything else is said to be unknown, not guessed.
#include <gtest/gtest.h>

#include "relay/imu_packet.hpp"
#include "services/relay_station/control_packets.hpp"
#include "services/relay_station/payload_description.hpp"

using namespace ridanet;
using namespace ridanet::station;

TEST(PayloadDescription, NamesEachKindWithItsNumber) {
  MotorCommand c;
  c.motor_id = 1;
  c.command_id = 4173;
  EXPECT_EQ(describe_payload(relay::Direction::downlink, encode_motor_command(c)),
            "downlink, motor command 4173");
  EXPECT_EQ(describe_payload(relay::Direction::downlink, encode_backfill_request({1, 7, 51, 64})),
            "downlink, backfill request 7 (samples 51-64)");
  MotorStatus s;
  s.last_command_id = 4173;
  EXPECT_EQ(describe_payload(relay::Direction::uplink, encode_motor_status(s)),
            "uplink, motor status of command 4173");

  relay::ImuPacket p;
  p.format = {relay::SampleEncoding::adis16488a_32, true, true};
  p.stream_id = 1;
  p.sequence = 412;
  p.samples.resize(1);
  EXPECT_EQ(describe_payload(relay::Direction::uplink, relay::encode_imu_packet(p)),
            "uplink, IMU packet 412");
  p.backfill = true;
  EXPECT_EQ(describe_payload(relay::Direction::uplink, relay::encode_imu_packet(p)),
            "uplink, IMU backfill packet 412");
}

TEST(PayloadDescription, SaysWhenItDoesNotKnowThePayload) {
  // A command with a flipped bit fails its CRC: it is not reported as a command.
  MotorCommand c;
  c.command_id = 9;
  auto bytes = encode_motor_command(c);
  bytes[5] ^= 0x01;
  EXPECT_EQ(describe_payload(relay::Direction::downlink, bytes),
            "downlink, " + std::to_string(bytes.size()) + " octets (not a known packet)");
  EXPECT_EQ(describe_payload(relay::Direction::uplink, {}),
            "uplink, 0 octets (not a known packet)");
}
