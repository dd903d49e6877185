// ridanet-relay: one or more relay stations of a virtual drill string, each a DDS participant.
// Roles follow the station index: 0 is the BHA radio, the last is the surface receiver, the
// others relay. Usually launched by `ridanet up`, which writes the scenario and starts the run.
#include <sys/prctl.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "relay/scenario.hpp"
#include "relay/station_config.hpp"
#include "services/kit/network_options.hpp"
#include "services/kit/stop_signals.hpp"
#include "services/relay_station/station_host.hpp"

using namespace ridanet;

namespace {

// "3" or "3-7" -> [first, last].
bool parse_range(const std::string& s, int& first, int& last) {
  const auto dash = s.find('-');
  try {
    first = std::stoi(s.substr(0, dash));
    last = dash == std::string::npos ? first : std::stoi(s.substr(dash + 1));
  } catch (const std::exception&) {
    return false;
  }
  return first >= 0 && last >= first;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ridanet-relay: relay stations of a virtual drill string (802.15.4 over DDS)"};
  std::string scenario_path, stations_arg, vendor_name = "cyclonedds", role_check,
                                           source = "synthetic";
  station::HostOptions opt;
  double rate_hz = 0.0;
  uint64_t seed = 1;
  std::size_t queue = 32;
  bool fixed_routes = false;
  std::string pace = "real";
  double async_hold_ms = opt.async_hold_s * 1e3;
  double pace_step_ms = opt.pace_step_s * 1e3;
  double step_ask_delay_ms = opt.step_ask_delay_s * 1e3;
  app.add_option("--scenario", scenario_path, "Scenario TOML (as `ridanet up` writes it)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--station,--stations", stations_arg,
                 "Station index K, or a range A-B to host several")
      ->required();
  app.add_option("--role", role_check, "bha|relay|surface: checked against the station index");
  app.add_option("--dds", vendor_name, "cyclonedds|fastdds")->capture_default_str();
  app.add_option("--domain", opt.domain, "DDS domain id")->capture_default_str();
  kit::NetworkOptions network;
  kit::add_network_options(app, network);
  std::string participant = "station";
  app.add_option("--participant", participant,
                 "station: one DDS participant per station; process: one for all the stations "
                 "this process hosts")
      ->check(CLI::IsMember({"station", "process"}))
      ->capture_default_str();
  app.add_option("--run-id", opt.run_id, "Run id to obey in sim/run_control")
      ->capture_default_str();
  app.add_option("--source", source,
                 "What the ends carry: capsule (bridge bha/imu, bha/encoder and motor status "
                 "up; commands and backfill requests down), synthetic (a radio-only load, not "
                 "an IMU), none")
      ->check(CLI::IsMember({"capsule", "synthetic", "none"}))
      ->capture_default_str();
  std::string run_dir;
  app.add_option("--run-dir", run_dir,
                 "Run folder: the surface writes its delivered-sample log there (capsule source)");
  app.add_option("--capsule-id", opt.bridge.capsule_id, "Capsule (IMU stream) id")
      ->capture_default_str();
  app.add_option("--backfill-after-s", opt.surface.backfill_after_s,
                 "Surface: ask for a gap once the samples after it are this old (model s)")
      ->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "Synthetic sample rate (default: the scenario's)");
  app.add_option("--seed", seed, "RNG seed (station k uses seed + k)")->capture_default_str();
  std::string firmware = "802.15.4";
  app.add_option("--firmware", firmware,
                 "XBee firmware of every station of the string: 802.15.4 (an MCU at each relay "
                 "reads RX frames and writes TX requests) or digimesh (the module routes by "
                 "itself: network ACKs, route discovery, 73-octet payloads; relay/digimesh.hpp)")
      ->check(CLI::IsMember({"802.15.4", "digimesh"}))
      ->capture_default_str();
  int api_mode = 1;
  app.add_option("--api-mode", api_mode, "XBee AP at the ends: 0 Transparent, 1 API, 2 API escaped")
      ->check(CLI::IsMember({0, 1, 2}))
      ->capture_default_str();
  bool host_waits = false;
  app.add_flag("--host-waits-tx-status", host_waits,
               "Every MCU writes its next TX request only once the previous TX status is back");
  uint64_t saturate_packets = 0;
  app.add_option("--saturate-packets", saturate_packets,
                 "Synthetic source: Digi's throughput test instead of the stream's schedule: "
                 "this many packets into the BHA's UART as fast as flow control allows "
                 "(0: the schedule)")
      ->capture_default_str();
  app.add_flag("--fixed-routes", fixed_routes,
               "Never route around a silent next hop (XBee 802.15.4 firmware: fixed DH/DL)");
  app.add_option("--queue", queue, "Store-and-forward queue capacity")->capture_default_str();
  app.add_option("--pace", pace,
                 "real: never ahead of the wall clock x time scale; max: as fast as the "
                 "neighbours' promises allow (synthetic or no source only)")
      ->check(CLI::IsMember({"real", "max"}))
      ->capture_default_str();
  app.add_option("--pace-step-ms", pace_step_ms,
                 "Pace real: decide in steps of this much wall time (0: continuously; bridges "
                 "always continuously)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--step-ask-delay-ms", step_ask_delay_ms,
                 "Pace real in steps: ask neighbours for a decision of a new step only this long "
                 "after it began")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--async-hold-ms", async_hold_ms,
                 "Bridges (capsule source): model-time grid on which DDS input enters the radio")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--stats-period-s", opt.stats_period_s)->capture_default_str();
  app.add_option("--autostart-after-s", opt.autostart_after_s,
                 "Start without a launcher after this many seconds");
  app.add_option("--time-scale", opt.time_scale,
                 "Model/real time ratio (the launcher's run control decides when it runs)");
  app.add_option("--duration", opt.duration_s, "With --autostart-after-s: run length (model s)");
  CLI11_PARSE(app, argc, argv);

  // Wake-ups at the pace of the wall clock: keep the kernel's timer slack out of them.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  // Signals are taken by a thread of ours, so block them before DDS starts threads.
  kit::StopSignals signals;

  try {
    const auto vendor = bus::parse_vendor(vendor_name);
    if (!vendor) {
      std::fprintf(stderr, "ridanet-relay: --dds '%s': use cyclonedds or fastdds\n",
                   vendor_name.c_str());
      return 2;
    }
    opt.vendor = *vendor;
    opt.profile = kit::load_network_profile(network);
    opt.shared_participant = participant == "process";
    opt.pace = pace == "max" ? station::Pace::max : station::Pace::real;
    opt.async_hold_s = async_hold_ms * 1e-3;
    opt.pace_step_s = pace_step_ms * 1e-3;
    opt.step_ask_delay_s = step_ask_delay_ms * 1e-3;
    if (opt.pace == station::Pace::max && source == "capsule") {
      std::fprintf(stderr,
                   "ridanet-relay: --pace max with --source capsule: the capsule, motor and "
                   "navigator run on the wall clock; use --pace real, or --source synthetic\n");
      return 2;
    }
    auto scenario = relay::load_scenario_file(scenario_path);
    relay::StationConfigOptions copt;
    copt.seed = seed;
    copt.queue_capacity = queue;
    copt.firmware = *relay::parse_firmware(firmware);
    relay::set_xbee_ap(copt.serial, api_mode);
    copt.serial.host_waits_tx_status = host_waits;
    relay::fit_scenario_to_firmware(scenario, copt.firmware);
    if (fixed_routes) copt.route = relay::RoutePolicy::fixed();
    if (saturate_packets > 0) {
      if (source != "synthetic") {
        std::fprintf(stderr, "ridanet-relay: --saturate-packets needs --source synthetic\n");
        return 2;
      }
      opt.saturate_packets = saturate_packets;
    }
    auto configs = relay::derive_station_configs(scenario, copt);
    int first = 0, last = 0;
    if (!parse_range(stations_arg, first, last) || last >= static_cast<int>(configs.size())) {
      std::fprintf(stderr, "ridanet-relay: --station '%s': expected K or A-B within 0..%zu\n",
                   stations_arg.c_str(), configs.size() - 1);
      return 2;
    }
    std::vector<relay::StationConfig> hosted(configs.begin() + first, configs.begin() + last + 1);
    if (!role_check.empty()) {
      const auto r = relay::parse_station_role(role_check);
      if (!r || first != last || hosted.front().role != *r) {
        std::fprintf(stderr, "ridanet-relay: --role %s does not match station %d (%s)\n",
                     role_check.c_str(), first,
                     std::string(relay::station_role_name(hosted.front().role)).c_str());
        return 2;
      }
    }
    opt.source = source == "capsule"     ? station::Source::capsule
                 : source == "synthetic" ? station::Source::synthetic
                                         : station::Source::none;
    opt.stream = relay::synthetic_stream_for(scenario);
    if (rate_hz > 0) opt.stream.sample_rate_hz = rate_hz;
    opt.bridge.format = scenario.packing;
    opt.bridge.max_payload_octets = static_cast<std::size_t>(scenario.radio.max_rf_payload_bytes);
    opt.surface.capsule_id = opt.bridge.capsule_id;
    {
      // The capsule's nominal stream: one timed packet per as many samples as fit, at the
      // scenario's sample rate (the bridge's packing, bha_bridge.cpp).
      auto f = opt.bridge.format;
      f.encoder = f.timed = true;
      const auto per =
          std::max<std::size_t>(1, relay::samples_per_packet(f, opt.bridge.max_payload_octets));
      const double octets = static_cast<double>(f.header_octets() + per * f.sample_octets() +
                                                relay::kImuPacketCrcOctets);
      opt.surface.offered_bps = octets * 8.0 * opt.stream.sample_rate_hz / static_cast<double>(per);
    }
    opt.surface.backfill_after_s =
        std::max(opt.surface.backfill_after_s,
                 opt.loss_timeout_per_hop_s * static_cast<double>(configs.size()));
    opt.surface.hops = configs.size() > 1 ? configs.size() - 1 : 1;
    opt.surface.per_hop_s = opt.loss_timeout_per_hop_s;
    if (!run_dir.empty()) opt.delivered_log_path = run_dir + "/surface.sdlog";
    station::StationHost host(scenario, std::move(hosted), opt);
    signals.on_stop([&](int) { host.request_stop(); });
    return host.run();
  } catch (const relay::ScenarioError& e) {
    std::fprintf(stderr, "ridanet-relay: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ridanet-relay: error: %s\n", e.what());
    return 1;
  }
}
