// What a payload on the radio is, in words, for the relay's log lines: a specialist reading
// "dropped a payload" wants to know whether it was IMU data going up or a motor command or a
// backfill request going down (the fault campaign traces the navigator's commands by it).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "relay/station.hpp"

namespace ridanet::station {

// E.g. "uplink, IMU packet 412", "downlink, motor command 4173", "downlink, backfill request 7
// (samples 51-51)", "uplink, 37 octets (not a known packet)".
std::string describe_payload(relay::Direction direction, std::span<const std::uint8_t> payload);

}  // namespace ridanet::station
