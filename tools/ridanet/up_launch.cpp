#include "tools/ridanet/up_launch.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace ridanet::cli {

std::string vendor_of(const std::string& dds, std::size_t process_index) {
  if (dds == "mixed") return process_index % 2 == 0 ? "cyclonedds" : "fastdds";
  return dds;
}

std::vector<ChildSpec> launch_plan(const LaunchOptions& o, const relay::Scenario& s) {
  std::vector<ChildSpec> out;
  const auto n = static_cast<std::size_t>(s.stations);
  const auto per = static_cast<std::size_t>(std::max(1, o.stations_per_process));
  const auto log = [&](const std::string& name) { return o.run_dir + "/logs/" + name + ".log"; };
  // Which host a process runs on, its network profile, its identity on a secured bus.
  const auto place = [&](ChildSpec& c, std::size_t host) {
    if (o.hosts) {
      const auto& h = o.hosts->hosts[host];
      c.host = h.name;
      c.argv.insert(c.argv.end(), {"--profile", h.profile});
      // Which host it is on: the run control's epoch shift for that host applies to it
      // (services/kit/run_follower.hpp).
      c.argv.insert(c.argv.begin(), {"/usr/bin/env", "RIDANET_HOST_INDEX=" + std::to_string(host)});
      c.argv.insert(c.argv.begin(), h.exec_prefix.begin(), h.exec_prefix.end());
      if (h.start == HostStart::netns)
        c.argv.insert(c.argv.begin(), {o.ip_path, "netns", "exec", h.netns});
      c.external = h.start == HostStart::external;
    }
    if (!o.security_dir.empty())
      c.argv.insert(c.argv.end(), {"--security-dir", o.security_dir, "--identity", c.name});
  };
  // What every process of the run is started with: its binary, vendor, domain, run and folder.
  const auto common = [&](const std::string& bin, std::size_t index) {
    return std::vector<std::string>{o.bin_dir + "/" + bin,
                                    "--dds",
                                    vendor_of(o.dds, index),
                                    "--domain",
                                    std::to_string(o.domain),
                                    "--run-id",
                                    std::to_string(o.run_id),
                                    "--run-dir",
                                    o.run_dir};
  };
  std::vector<StationBlock> blocks{{0, static_cast<int>(n) - 1}};
  if (o.hosts) blocks = place_stations(*o.hosts, static_cast<int>(n));
  std::size_t proc = 0;
  for (std::size_t host = 0; host < blocks.size(); ++host)
    for (auto first = static_cast<std::size_t>(blocks[host].first);
         first <= static_cast<std::size_t>(blocks[host].last); first += per, ++proc) {
      const std::size_t last =
          std::min(static_cast<std::size_t>(blocks[host].last), first + per - 1);
      const std::string range =
          first == last ? std::to_string(first) : fmt::format("{}-{}", first, last);
      ChildSpec c;
      c.name = "relay-" + range;
      c.argv = common("ridanet-relay", proc);
      c.argv.insert(c.argv.end(), {"--scenario",       o.scenario_file,
                                   "--stations",       range,
                                   "--source",         o.source,
                                   "--seed",           std::to_string(o.seed),
                                   "--queue",          std::to_string(o.queue),
                                   "--stats-period-s", "0.5",
                                   "--time-scale",     fmt::format("{}", o.time_scale),
                                   "--participant",    o.participant,
                                   "--pace",           o.pace,
                                   "--pace-step-ms",   fmt::format("{}", o.pace_step_ms),
                                   "--firmware",       o.firmware,
                                   "--api-mode",       std::to_string(o.api_mode)});
      if (o.fixed_routes) c.argv.emplace_back("--fixed-routes");
      if (o.host_waits_tx_status) c.argv.emplace_back("--host-waits-tx-status");
      if (o.saturate_packets > 0)
        c.argv.insert(c.argv.end(), {"--saturate-packets", std::to_string(o.saturate_packets)});
      c.log_path = log(c.name);
      place(c, host);
      out.push_back(std::move(c));
    }
  if (o.source != "capsule") return out;
  // Services: the BHA's next to the BHA radio's vendor, crossing vendors in a mixed string.
  ChildSpec motor{"motor", common("ridanet-motor", proc + 0), log("motor"), {}, false};
  motor.argv.insert(motor.argv.end(), {"--key", o.key_file});
  ChildSpec capsule{"capsule", common("ridanet-capsule", proc + 1), log("capsule"), {}, false};
  capsule.argv.insert(capsule.argv.end(),
                      {"--imu", o.imu, "--rate-hz", fmt::format("{}", o.sample_rate_hz),
                       "--encoding", o.encoding, "--seed", std::to_string(o.seed)});
  if (!o.imu_record.empty()) capsule.argv.insert(capsule.argv.end(), {"--record", o.imu_record});
  if (o.motion == "drilling") {
    capsule.argv.insert(capsule.argv.end(),
                        {"--motion", "drilling", "--rpm", fmt::format("{}", o.rpm), "--vibration",
                         o.vibration, "--drill-start-s", fmt::format("{}", o.drill_start_s)});
    if (o.drill_stop_s > 0)
      capsule.argv.insert(capsule.argv.end(),
                          {"--drill-stop-s", fmt::format("{}", o.drill_stop_s)});
  }
  if (!o.plan_args.empty()) {
    capsule.argv.insert(capsule.argv.end(), o.plan_args.begin(), o.plan_args.end());
    capsule.argv.insert(capsule.argv.end(), o.string_args.begin(), o.string_args.end());
  }
  ChildSpec navigator{
      "navigator", common("ridanet-navigator", proc + 2), log("navigator"), {}, false};
  navigator.argv.insert(
      navigator.argv.end(),
      {"--key", o.key_file, "--imu", o.imu, "--alignment-s", fmt::format("{}", o.alignment_s),
       "--rida-after-s", fmt::format("{}", o.rida_after_s), "--rida-duration-s",
       fmt::format("{}", o.rida_duration_s)});
  if (o.no_rotation) navigator.argv.emplace_back("--no-rotation");
  navigator.argv.insert(navigator.argv.end(),
                        {"--aiding", o.nav_aiding, "--mag-reference", o.mag_reference});
  navigator.argv.insert(navigator.argv.end(), o.plan_args.begin(), o.plan_args.end());
  place(motor, 0);
  place(capsule, 0);
  place(navigator, blocks.size() - 1);
  out.push_back(std::move(motor));
  out.push_back(std::move(capsule));
  out.push_back(std::move(navigator));
  return out;
}

}  // namespace ridanet::cli
