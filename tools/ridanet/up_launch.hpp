// Which processes a drill string is: the relay processes (one per station, or several stations
// per process for long strings) and, with the capsule source, the BHA and surface services
// (ridanet-motor, ridanet-capsule, ridanet-navigator). Pure: argument vectors from the options,
// so the launch plan is testable and written to processes.json as it is.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "relay/scenario.hpp"
#include "services/relay_station/pace_step.hpp"
#include "tools/ridanet/hosts_file.hpp"
#include "tools/ridanet/process_group.hpp"

namespace ridanet::cli {

struct LaunchOptions {
  std::string bin_dir;  // where ridanet-relay and the services are
  std::string run_dir;
  std::string scenario_file;
  std::string dds = "cyclonedds";  // cyclonedds | fastdds | mixed
  std::string source = "capsule";  // capsule | synthetic | none
  int32_t domain = 0;
  uint32_t run_id = 1;
  int stations_per_process = 1;
  std::string participant = "station";
  uint64_t seed = 1;
  std::size_t queue = 32;
  bool fixed_routes = false;
  std::string firmware = "802.15.4";  // 802.15.4 | digimesh: the same for every station
  int api_mode = 1;                   // XBee AP at the ends: 0 | 1 | 2
  bool host_waits_tx_status = false;  // MCUs wait for each TX status before the next request
  uint64_t saturate_packets = 0;      // synthetic: the throughput test's packets (0: schedule)
  double time_scale = 1.0;
  std::string pace = "real";  // real | max (docs/station.md, "Conservative synchronisation")
  double pace_step_ms = station::kDefaultPaceStep_ms;  // pace real: decisions in such steps
  // Capsule source.
  std::string imu = "memsense";
  double sample_rate_hz = 5.0;
  std::string encoding = "adis16488a-32";
  double alignment_s = 30.0;
  double rida_after_s = 40.0;
  double rida_duration_s = 60.0;
  bool no_rotation = false;
  std::string nav_aiding = "rida";  // rida | rida+mag (the navigator's --aiding)
  std::string mag_reference = "wmm";
  std::string key_file;
  std::string imu_record;  // the capsule replays this file instead of its sensor model
  // The capsule's truth motion: static (the motor only) or drilling (string rotation and
  // vibration, nav/drilling_motion.hpp), and its parameters.
  std::string motion = "static";
  double rpm = 60.0;
  std::string vibration = "mild";
  double drill_start_s = 0.0;
  double drill_stop_s = 0.0;  // 0: the capsule's default
  // --hosts: where each process runs and the network profile it uses (empty: all here, on
  // loopback). `ip_path` is the `ip` binary that starts processes in a host's namespace.
  std::optional<HostsFile> hosts;
  std::string ip_path = "ip";
  // --secure: the run's DDS Security folder; every process gets the identity of its name.
  std::string security_dir;
  // Drilling a well: the plan's flags (kit/drilling_plan_options.hpp) for the capsule and the
  // navigator, and the string's rotation and vibration for the capsule.
  std::vector<std::string> plan_args;
  std::vector<std::string> string_args;
};

// The vendor of the process with this index: alternating for mixed.
std::string vendor_of(const std::string& dds, std::size_t process_index);
// Relays first (station order, host by host), then motor, capsule (on station 0's host) and
// navigator (on the surface's host).
std::vector<ChildSpec> launch_plan(const LaunchOptions& o, const relay::Scenario& s);

}  // namespace ridanet::cli
