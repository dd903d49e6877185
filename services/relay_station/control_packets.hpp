// The control packets that ride the radio next to the IMU stream (relay/imu_packet.hpp):
// motor commands and backfill requests down the string, motor status up. Same integrity rule as
// the IMU packets: a stream id that no IMU stream uses, a version, the fields, CRC-32 over
// everything before it. A motor command carries every field its authentication tag covers,
// exactly (doubles as doubles), so the BHA checks the tag over the very values the surface
// signed. All are well under the XBee's 100-octet RF payload.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ridanet/types.hpp"

namespace ridanet::station {

// IMU streams use ids below 0x80 (relay/imu_packet.hpp byte 1); control packets put their id in
// byte 0, where an IMU packet has its format byte (version bits 5-7 = 2, never 0x80-0x82).
inline constexpr uint8_t kMotorCommandStreamId = 0x80;  // downlink
inline constexpr uint8_t kMotorStatusStreamId = 0x81;   // uplink
inline constexpr uint8_t kBackfillStreamId = 0x82;      // downlink
inline constexpr uint8_t kControlPacketVersion = 2;

std::vector<uint8_t> encode_motor_command(const MotorCommand& c);
// nullopt when the bytes are not a motor-command packet or its CRC fails.
std::optional<MotorCommand> decode_motor_command(std::span<const uint8_t> bytes);

std::vector<uint8_t> encode_motor_status(const MotorStatus& s);
std::optional<MotorStatus> decode_motor_status(std::span<const uint8_t> bytes);

std::vector<uint8_t> encode_backfill_request(const BackfillRequest& r);
std::optional<BackfillRequest> decode_backfill_request(std::span<const uint8_t> bytes);

// The control stream id of a payload (byte 0), or nullopt for anything else (an IMU packet).
std::optional<uint8_t> control_stream_of(std::span<const uint8_t> bytes);

}  // namespace ridanet::station
