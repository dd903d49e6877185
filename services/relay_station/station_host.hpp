// The stations one ridanet-relay process hosts, each its own DDS participant (or, with
// HostOptions::shared_participant, all on one participant of the process), driven by one
// real-time loop. Per station: its share of the air (station_air.hpp), the DDS-free engine
// (relay/station.hpp) and, at the ends of the string, a role app (role_app.hpp): the BHA and
// surface bridges between topics and radio packets, or the radio-only synthetic load. The
// process follows the launcher's run control once (services/kit/run_follower.hpp).
// Frames are stamped in model time; a decision about model time t is taken once the real clock
// has passed t plus a guard that absorbs DDS delivery (../shared/DESIGN.md, "Link model").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "relay/scenario.hpp"
#include "relay/station_config.hpp"
#include "relay/synthetic_source.hpp"
#include "services/bus/vendor.hpp"
#include "services/relay_station/bha_bridge.hpp"
#include "services/relay_station/surface_bridge.hpp"

namespace ridanet::station {

// What the ends of the string carry.
enum class Source {
  capsule,    // bridges: bha/imu, bha/encoder, motor status up; commands, backfill down
  synthetic,  // radio-only load generator and its accounting (not an IMU)
  none,       // the radio alone
};

struct HostOptions {
  bus::Vendor vendor = bus::Vendor::cyclonedds;
  int32_t domain = 0;
  // Every hosted station's endpoints on one participant of the process instead of one
  // participant per station. Each station keeps its own writers and readers, partitions and
  // writer liveliness (manual by topic: per writer), so neighbours are named and a station
  // that stops writing is noticed as before; what is shared is the participant's discovery,
  // which grows with participants^2 across processes. Measured on 2 cores, 400 stations in 2
  // processes: with a participant each, all matched after 25 s on an idle machine, after 208 s
  // and 215 s, or not within 240 s (384/400) with other load; shared, after 0.4 s.
  bool shared_participant = false;
  uint32_t run_id = 1;
  // Real time a decision waits after the model time it concerns. DDS delivery on loopback is
  // ~0.1 ms, but on a loaded 2-core machine (load 30 measured) Fast DDS runs showed ACKs later
  // than 4 ms (retries on 70 dB-margin hops); 20 ms removed them. It delays decisions in real
  // time only; model-time results do not depend on it.
  double guard_real_s = 0.020;
  // Extra real time an ACK-timeout decision waits on top of the guard, so that an ACK from a
  // host that woke late is still seen (without it, real-time runs on this 2-core machine showed
  // spurious retries on 70 dB-margin hops: 23 in 20 s for the main job; 0 with 5 ms). It is
  // not free: the retry the timeout releases starts 320 us after it at the soonest (XBee RN = 0:
  // no backoff, CCA, turnaround), so slack beyond that makes the retry heard late. Negative =
  // automatic: 5 ms at real time or faster; 0 below real time, where the ACK wait itself
  // covers 864 us / time scale of lag and the retry's 320 us are worth as much more.
  double ack_slack_real_s = -1.0;
  double stats_period_s = 0.5;
  Source source = Source::synthetic;
  relay::SyntheticStreamParams stream;  // synthetic
  BridgeParams bridge;                  // capsule, BHA end
  SurfaceParams surface;                // capsule, surface end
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
