// What a station does at its end of the string, apart from the radio: the BHA bridge (topics
// in, packets up), the surface bridge (packets in, topics out), or the radio-only synthetic
// load. The host's loop drives it between engine steps; DDS input reaches it on DDS threads,
// which queue under the app's own lock and ring the host's doorbell.
#pragma once

#include <cstdint>
#include <span>

#include "relay/station.hpp"

namespace ridanet::station {

// How an app hands the radio payloads, for the station's promise (relay/promise.hpp):
// - none: never (the synthetic surface only counts);
// - scheduled: exactly at next_due_ns(), known ahead (the synthetic BHA);
// - asynchronous: whenever DDS input arrives (the bridges); the host then polls it on a grid
//   of model time (HostOptions::async_hold_s) and promises nothing before the next grid point,
//   so input waits up to one step of that grid.
enum class Submits { none, scheduled, asynchronous };

class RoleApp {
 public:
  virtual ~RoleApp() = default;
  [[nodiscard]] virtual Submits submits() const { return Submits::none; }
  [[nodiscard]] virtual relay::Direction submit_direction() const {
    return relay::Direction::uplink;
  }
  // The run starts at model time `now_ns` (the engine exists from here on).
  virtual void start(relay::TimeNs now_ns) = 0;
  // Once the engine exists (after start): an app may hand it a saturating source
  // (relay::Station::set_uplink_feed) that takes payloads until model time `end_ns`.
  virtual void attach(relay::Station& /*engine*/, relay::TimeNs /*now_ns*/,
                      relay::TimeNs /*end_ns*/) {}
  // Hands the engine what is due at `now_ns` (packets ready, commands received).
  virtual void poll(relay::TimeNs now_ns, relay::Station& engine) = 0;
  // The earliest model time poll() has work without new input (relay::kNever: none).
  [[nodiscard]] virtual relay::TimeNs next_due_ns() const = 0;
  // The fewest payload octets its next submission has (0: unknown; relay::Submitter).
  [[nodiscard]] virtual std::size_t next_min_payload_octets() const { return 0; }
  // A payload the engine delivered at this end of the string.
  virtual void deliver(relay::Direction d, std::span<const uint8_t> payload,
                       relay::TimeNs arrival_ns) = 0;
  virtual void on_route_change() {}
  // The stats cadence (also called while waiting for the start, with now 0, and after the stop).
  virtual void publish(relay::TimeNs /*now_ns*/) {}
  // One line or a few for the run folder's log, after the stop.
  virtual void log_final(relay::TimeNs /*now_ns*/) {}
};

}  // namespace ridanet::station
