// Radio-only load (--source synthetic): the BHA sends the deterministic synthetic stream of
// relay/synthetic_source.hpp; the surface accounts for it against a replica of that stream,
// so a CRC-valid packet whose bytes differ from what was sent is counted as undetected
// corruption. It measures the radio chain; it is not an IMU (the capsule process is).
#pragma once

#include <memory>
#include <optional>

#include "relay/station_config.hpp"
#include "relay/stream_accounting.hpp"
#include "relay/synthetic_source.hpp"
#include "services/bus/participant.hpp"
#include "services/relay_station/role_app.hpp"

namespace ridanet::station {

// `saturate_packets` set: Digi's throughput test instead of the stream's schedule: that many
// packets, handed to the radio whenever its MCU queue has room (relay::Station's uplink feed,
// as the virtual air's saturating source does).
class SyntheticLoadBha final : public RoleApp {
 public:
  SyntheticLoadBha(relay::SyntheticStreamParams params, std::optional<uint64_t> saturate_packets)
      : params_(params), saturate_packets_(saturate_packets) {}
  void start(relay::TimeNs now_ns) override;
  void attach(relay::Station& engine, relay::TimeNs now_ns, relay::TimeNs end_ns) override;
  [[nodiscard]] Submits submits() const override {
    return saturate_packets_ ? Submits::none : Submits::scheduled;
  }
  [[nodiscard]] relay::Direction submit_direction() const override {
    return relay::Direction::uplink;
  }
  void poll(relay::TimeNs now_ns, relay::Station& engine) override;
  [[nodiscard]] relay::TimeNs next_due_ns() const override;
  [[nodiscard]] std::size_t next_min_payload_octets() const override {
    return source_ ? source_->packet_octets() : 0;
  }
  void deliver(relay::Direction, std::span<const uint8_t>, relay::TimeNs) override {}

 private:
  relay::SyntheticStreamParams params_;
  std::optional<uint64_t> saturate_packets_;
  std::unique_ptr<relay::SyntheticSource> source_;
};

class SyntheticLoadSurface final : public RoleApp {
 public:
  // Loss timeout: model seconds before an undelivered sequence counts missing.
  // `saturate_packets`: the BHA runs the throughput test (all of them count as sent at the
  // start; nothing is missing for lack of time, only behind a later delivery).
  SyntheticLoadSurface(bus::Participant& p, relay::SyntheticStreamParams params,
                       double loss_timeout_s, std::optional<uint64_t> saturate_packets);
  void start(relay::TimeNs now_ns) override;
  void poll(relay::TimeNs now_ns, relay::Station& engine) override;
  [[nodiscard]] relay::TimeNs next_due_ns() const override;
  void deliver(relay::Direction d, std::span<const uint8_t> payload,
               relay::TimeNs arrival_ns) override;
  void on_route_change() override { ++route_changes_; }
  void publish(relay::TimeNs now_ns) override;
  void log_final(relay::TimeNs now_ns) override;

 private:
  relay::SyntheticStreamParams params_;
  double loss_timeout_s_;
  std::unique_ptr<relay::SyntheticSource> replica_;
  std::unique_ptr<relay::StreamAccounting> accounting_;
  bus::Writer<ridanet::StreamStats> stats_;
  uint64_t route_changes_ = 0;
  std::optional<uint64_t> saturate_packets_;
  relay::TimeNs last_delivery_ns_ = 0;
};

}  // namespace ridanet::station
