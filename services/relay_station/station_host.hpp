// The stations one ridanet-relay process hosts, each its own DDS participant (or, with
// HostOptions::shared_participant, all on one participant of the process), driven by one
// real-time loop. Per station: its share of the air (station_air.hpp), the DDS-free engine
// (relay/station.hpp) and, at the ends of the string, a role app (role_app.hpp): the BHA and
// surface bridges between topics and radio packets, or the radio-only synthetic load. The
// process follows the launcher's run control once (services/kit/run_follower.hpp).
// Frames are stamped in model time; a station decides about model time t once every neighbour
// has promised no frame before t (conservative synchronisation: relay/conservative_station.hpp,
// docs/station.md). The wall clock only paces (Pace::real) or does not (Pace::max).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "relay/scenario.hpp"
#include "relay/station_config.hpp"
#include "relay/synthetic_source.hpp"
#include "services/bus/network_profile.hpp"
#include "services/bus/vendor.hpp"
#include "services/relay_station/bha_bridge.hpp"
#include "services/relay_station/pace_step.hpp"
#include "services/relay_station/surface_bridge.hpp"

namespace ridanet::station {

enum class Pace {
  real,  // never ahead of the wall clock x time scale (live runs, the monitor)
  max,   // as fast as the promises allow
};

// What the ends of the string carry.
enum class Source {
  capsule,    // bridges: bha/imu, bha/encoder, motor status up; commands, backfill down
  synthetic,  // radio-only load generator and its accounting (not an IMU)
  none,       // the radio alone
};

struct HostOptions {
  bus::Vendor vendor = bus::Vendor::cyclonedds;
  int32_t domain = 0;
  // Where its DDS traffic goes (loopback unless a network profile says otherwise).
  bus::NetworkProfile profile = bus::NetworkProfile::loopback();
  // Every hosted station's endpoints on one participant of the process instead of one
  // participant per station. Each station keeps its own writers and readers, partitions and
  // writer liveliness (manual by topic: per writer), so neighbours are named and a station
  // that stops writing is noticed as before; what is shared is the participant's discovery,
  // which grows with participants^2 across processes. Measured on 2 cores, 400 stations in 2
  // processes: with a participant each, all matched after 25 s on an idle machine, after 208 s
  // and 215 s, or not within 240 s (384/400) with other load; shared, after 0.4 s.
  bool shared_participant = false;
  uint32_t run_id = 1;
  Pace pace = Pace::real;
  // Pace real: decisions advance in steps of this much wall time (pace_step.hpp), up to one
  // step behind the wall clock; 0: continuously. Stations with a bridge (an asynchronous app)
  // keep the continuous pace, so DDS input is not stamped a step before it came. Measured at
  // 100 stations, one participant each, Cyclone: 192 % of a core continuously, 89 % in steps of
  // 100 ms with the ask delay below, the same result (BENCHMARKS.md 5g).
  double pace_step_s = kDefaultPaceStep_ms * 1e-3;
  // In steps: a station asks its neighbours for a decision of the step just begun only this
  // much wall time after the step began (their own sweep's news usually comes first).
  double step_ask_delay_s = 0.005;
  // Bridges (asynchronous apps): DDS input enters the radio on this grid of model time, and
  // the station promises no submission before the next grid point. Longer: fewer promises,
  // more latency (at most this much per sample).
  double async_hold_s = 0.02;
  // Wall time a station may wait on one neighbour's promise before it names it on stderr.
  double watchdog_s = 2.0;
  double stats_period_s = 0.5;
  Source source = Source::synthetic;
  relay::SyntheticStreamParams stream;  // synthetic
  // Synthetic: Digi's throughput test instead of the stream's schedule (this many packets
  // into the BHA's UART as fast as flow control allows; SyntheticLoadBha).
  std::optional<uint64_t> saturate_packets;
  BridgeParams bridge;    // capsule, BHA end
  SurfaceParams surface;  // capsule, surface end
  // The surface's log of every sample it delivered (capsule source; empty: none). `ridanet
  // verify` compares it with the capsule's own log.
  std::string delivered_log_path;
  // Model seconds before an undelivered sequence counts missing (unless a later one arrived
  // first). At least 50 ms per hop of the string: a packet's latency grows with the hops
  // (measured 15 ms per hop at 200 stations, 20.5 ms at 400, UART included), and a timeout
  // under the latency counts the packets still on their way at the end of a run as missing
  // (400 stations, 8.2 s latency: 8 of 50 "missing", none dropped).
  double loss_timeout_s = 5.0;
  double loss_timeout_per_hop_s = 0.05;
  // Start without a launcher: epoch = now + this (seconds); negative = wait for sim/run_control.
  double autostart_after_s = -1.0;
  double time_scale = 1.0;  // with autostart only; otherwise from run control
  double duration_s = 0.0;  // with autostart only; 0 = until stopped
};

class StationHost {
 public:
  StationHost(const relay::Scenario& scenario, std::vector<relay::StationConfig> hosted,
              HostOptions options);
  ~StationHost();
  StationHost(const StationHost&) = delete;
  StationHost& operator=(const StationHost&) = delete;

  // Blocks until request_stop(), the run's duration has passed or run control says stop.
  // Returns the process exit code.
  int run();
  // Thread-safe (call it from a signal-waiting thread, not a signal handler).
  void request_stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ridanet::station
