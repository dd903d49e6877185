// The surface radio as a bridge (--source capsule): it unpacks what the packets say alone into
// surface/imu and surface/encoder (each sample with its own time, its arrival and its
// integrity status), relays the motor's status to surface/motor_status, accounts for every
// sample sequence (relay/sample_ledger.hpp) and asks the capsule, down the string, for the
// ranges still missing after a while (backfill). Commands from surface/motor_cmd and requests
// from surface/backfill_request go down as control packets.
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <mutex>

#include "relay/backfill_asker.hpp"
#include "relay/sample_ledger.hpp"
#include "ridanet/types.hpp"
#include "services/bus/participant.hpp"
#include "services/relay_station/doorbell.hpp"
#include "services/relay_station/role_app.hpp"

namespace ridanet::station {

struct SurfaceParams {
  uint32_t capsule_id = 1;
  uint32_t motor_id = 1;
  // A gap is asked for once the samples after it are this old (model s): later than the
  // string's latency, so what is merely on its way (re-routed, retried) is not asked for.
  double backfill_after_s = 5.0;
  double backfill_period_s = 2.0;  // how often the ledger is searched for new gaps
  // A range still missing is asked for again after the string's measured round trip
  // (relay/backfill_asker.hpp); before the first measurement, `hops` hops both ways at
  // `per_hop_s` each (the launcher's loss budget per hop), at least 1 s.
  std::size_t hops = 1;
  double per_hop_s = 0.05;
  std::size_t backfill_max_ranges = 4;
  double offered_bps = 0.0;  // the source's nominal rate, for the report
};

class SurfaceBridge final : public RoleApp {
 public:
  // `on_delivered` sees every sample the surface publishes (the run folder's delivered log).
  SurfaceBridge(bus::Participant& p, SurfaceParams params, Doorbell& bell,
                std::function<void(const DeliveredImu&)> on_delivered = {});
  void start(relay::TimeNs now_ns) override;
  [[nodiscard]] Submits submits() const override { return Submits::asynchronous; }
  [[nodiscard]] relay::Direction submit_direction() const override {
    return relay::Direction::downlink;
  }
  void poll(relay::TimeNs now_ns, relay::Station& engine) override;
  [[nodiscard]] relay::TimeNs next_due_ns() const override;
  void deliver(relay::Direction d, std::span<const uint8_t> payload,
               relay::TimeNs arrival_ns) override;
  void on_route_change() override { ++route_changes_; }
  void publish(relay::TimeNs now_ns) override;
  void log_final(relay::TimeNs now_ns) override;

 private:
  void ask_backfill(relay::TimeNs now_ns, relay::Station& engine);

  SurfaceParams params_;
  std::function<void(const DeliveredImu&)> on_delivered_;
  bus::Writer<DeliveredImu> imu_out_;
  bus::Writer<DeliveredEncoder> encoder_out_;
  bus::Writer<MotorStatus> status_out_;
  bus::Writer<ridanet::StreamStats> stats_out_;
  bus::Reader<MotorCommand> cmd_in_;
  bus::Reader<BackfillRequest> backfill_in_;

  std::mutex mu_;  // DDS threads fill this
  std::deque<std::vector<uint8_t>> downlink_;

  bool started_ = false;
  relay::SampleLedger ledger_;
  relay::BackfillAsker asker_;
  relay::TimeNs next_backfill_check_ns_ = 0;
  uint32_t next_request_id_ = 1;
  uint64_t packets_ok_ = 0, packets_bad_crc_ = 0, delivered_octets_ = 0, statuses_ = 0;
  uint64_t backfill_requests_ = 0, route_changes_ = 0;
  relay::TimeNs first_arrival_ns_ = -1;
};

}  // namespace ridanet::station
