#include "services/relay_station/payload_description.hpp"

#include <fmt/format.h>

#include "relay/imu_packet.hpp"
#include "services/relay_station/control_packets.hpp"

namespace ridanet::station {

std::string describe_payload(relay::Direction direction, std::span<const std::uint8_t> payload) {
  const char* dir = direction == relay::Direction::uplink ? "uplink" : "downlink";
  if (const auto c = decode_motor_command(payload))
    return fmt::format("{}, motor command {}", dir, c->command_id);
  if (const auto r = decode_backfill_request(payload))
    return fmt::format("{}, backfill request {} (samples {}-{})", dir, r->request_id,
                       r->first_sequence, r->last_sequence);
  if (const auto s = decode_motor_status(payload))
    return fmt::format("{}, motor status of command {}", dir, s->last_command_id);
  if (const auto p = relay::decode_imu_packet(payload); p.ok())
    return fmt::format("{}, IMU {}packet {}", dir, p.packet.backfill ? "backfill " : "",
                       p.packet.sequence);
  return fmt::format("{}, {} octets (not a known packet)", dir, payload.size());
}

}  // namespace ridanet::station
