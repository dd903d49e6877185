// ridanet measure: attaches to a running virtual drill string (domain, vendor) and shows the
// per-hop table and end-to-end line about once a second, from surface/stream_stats and
// sim/station_stats. `--json FILE` writes the summary (keys of `ridanet up --summary`) at the
// end, also on Ctrl-C. Exit 1 when the accounting invariants are violated or nothing was heard.
#ifdef RIDANET_WITH_BUS

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "services/bus/participant.hpp"
#include "services/kit/latest_by_key.hpp"
#include "services/topics.hpp"
#include "tools/ridanet/commands.hpp"
#include "tools/ridanet/measure_view.hpp"
#include "tools/ridanet/monitor_service.hpp"
#include "tools/ridanet/monitor_terminal.hpp"

namespace ridanet::cli {
namespace {

using SteadyClock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) {
  g_stop = 1;
}

struct MeasureOptions {
  std::string dds = "cyclonedds";
  int32_t domain = 0;
  bool once = false;
  std::string json_path;
  double duration_s = 0.0;  // 0: until Ctrl-C
  uint32_t stations = 0;    // 0: not known, settle on "no new station for a while"
  double wait_s = 30.0;     // --once gives up after this
};

// Without --stations, the picture counts as complete once no new station has appeared for this
// long (stations report about once a second, so every live one is heard well within it).
constexpr double kStationSettle_s = 2.5;

// The latest of each stream and station, on the kit's view (the same silence rule as
// `ridanet up` and the monitor).
class Latest {
 public:
  void stream(const StreamStats& s) { streams_.put(s); }
  void station(const StationStats& s) { stations_.put(s); }
  struct Snapshot {
    std::vector<StreamStats> streams;
    std::vector<StationView> stations;
    double since_new_station_s = 0.0;
  };
  Snapshot snapshot() const {
    Snapshot out;
    out.streams = streams_.samples();
    for (const auto& e : stations_.snapshot())
      out.stations.push_back({e.sample, e.age_s, e.arrivals.silent_after()});
    out.since_new_station_s = stations_.since_new_key_s();
    return out;
  }

 private:
  kit::LatestByKey<StreamStats> streams_{[](const StreamStats& s) { return s.stream_id; }};
  kit::LatestByKey<StationStats> stations_{[](const StationStats& s) { return s.station_id; }};
};

bool complete(const Latest::Snapshot& s, const MeasureOptions& o) {
  if (s.streams.empty() || s.stations.empty()) return false;
  if (o.stations > 0) return s.stations.size() >= o.stations;
  return s.since_new_station_s >= kStationSettle_s;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) {
    std::fprintf(stderr,
                 "ridanet measure: cannot write the summary to %s (check the folder "
                 "exists and is writable)\n",
                 path.c_str());
    throw Exit{1};
  }
  f << j.dump(2) << "\n";
}

void run(const MeasureOptions& o) {
  const auto vendor = bus::parse_vendor(o.dds);
  if (!vendor) {
    std::fprintf(stderr, "ridanet measure: --dds %s: unknown vendor; use cyclonedds or fastdds\n",
                 o.dds.c_str());
    throw Exit{2};
  }
  g_stop = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);

  auto participant = bus::Participant::create(*vendor, o.domain);
  Latest latest;
  auto stream_reader = participant->reader<StreamStats>(topics::kStreamStats, topics::stats_qos());
  auto station_reader =
      participant->reader<StationStats>(topics::kStationStats, topics::stats_qos());
  stream_reader.on_data([&](const StreamStats& s, const bus::SampleInfo&) { latest.stream(s); });
  station_reader.on_data([&](const StationStats& s, const bus::SampleInfo&) { latest.station(s); });
  // The monitor's state, not served: the navigation line and the alerts under the table.
  auto alerts = start_surface_monitor(
      *participant, "", monitor_config_for(relay::default_scenario()), "ridanet measure");
  auto monitor_lines = [&] {
    const auto now = SteadyClock::now();
    alerts->state().tick(now);
    return render_monitor_lines(alerts->state().state_json(now));
  };

  const bool tty = isatty(STDOUT_FILENO) == 1;
  const auto start = SteadyClock::now();
  auto next_draw = start + std::chrono::seconds(1);
  bool was_complete = false;
  std::vector<uint32_t> silent_drawn;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto now = SteadyClock::now();
    const double elapsed_s = std::chrono::duration<double>(now - start).count();
    const auto snap = latest.snapshot();
    was_complete = complete(snap, o);
    const bool time_up = o.duration_s > 0.0 && elapsed_s >= o.duration_s;
    const bool gave_up = o.once && elapsed_s >= o.wait_s;
    if ((o.once && was_complete) || time_up || gave_up || g_stop) break;
    // Redraw at once when a station falls silent or comes back, not only on the second.
    std::vector<uint32_t> silent_now;
    for (const auto& v : snap.stations)
      if (v.silent()) silent_now.push_back(v.stats.station_id);
    const bool silence_changed = silent_now != silent_drawn;
    if (!o.once && (now >= next_draw || silence_changed)) {
      silent_drawn = silent_now;
      if (now >= next_draw) next_draw += std::chrono::seconds(1);
      const auto text = render_view(snap.streams, snap.stations, elapsed_s) + monitor_lines();
      if (tty) std::cout << "\x1b[H\x1b[2J";
      std::cout << text << (tty ? "" : "\n") << std::flush;
    }
  }

  const double elapsed_s = std::chrono::duration<double>(SteadyClock::now() - start).count();
  const auto snap = latest.snapshot();
  if (tty && !o.once) std::cout << "\x1b[H\x1b[2J";
  std::cout << render_view(snap.streams, snap.stations, elapsed_s) << monitor_lines() << std::flush;
  auto j = summary_json(snap.streams, snap.stations, elapsed_s);
  j["complete"] = complete(snap, o);
  j["dds"] = o.dds;
  j["domain"] = o.domain;
  if (!o.json_path.empty()) write_json(o.json_path, j);

  const auto check = check_accounting(snap.streams);
  if (!check.ok()) {
    std::fprintf(stderr, "ridanet measure: ACCOUNTING VIOLATED:\n");
    for (const auto& p : check.problems) std::fprintf(stderr, "  %s\n", p.c_str());
    throw Exit{1};
  }
  if (snap.streams.empty() && snap.stations.empty()) {
    std::fprintf(stderr,
                 "ridanet measure: heard nothing on domain %d via %s in %.1f s: is a string "
                 "running (ridanet up) on this domain, in this network namespace?\n",
                 o.domain, o.dds.c_str(), elapsed_s);
    throw Exit{1};
  }
  if (o.once && !was_complete) {
    std::fprintf(stderr,
                 "ridanet measure: --once: no complete picture within %.0f s (%zu stream(s), %zu "
                 "station(s) heard%s)\n",
                 o.wait_s, snap.streams.size(), snap.stations.size(),
                 o.stations > 0 ? fmt::format(" of {} expected", o.stations).c_str() : "");
    throw Exit{1};
  }
}

}  // namespace

void add_measure_command(CLI::App& app) {
  auto opts = std::make_shared<MeasureOptions>();
  auto* cmd = app.add_subcommand(
      "measure",
      "attach to a running string: live per-hop table and end-to-end throughput, "
      "loss, latency; --json writes the summary");
  cmd->add_option("--dds", opts->dds, "DDS vendor of this participant: cyclonedds|fastdds")
      ->capture_default_str();
  cmd->add_option("--domain", opts->domain, "DDS domain id of the string")->capture_default_str();
  cmd->add_flag("--once", opts->once, "print once, after the first complete picture, and exit");
  cmd->add_option("--json", opts->json_path, "write the summary JSON here at the end");
  cmd->add_option("--duration", opts->duration_s, "stop after S seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--stations", opts->stations,
                  "number of stations (bha, relays, surface) the picture must include to be "
                  "complete (0: whatever reports within 2.5 s)")
      ->capture_default_str();
  cmd->add_option("--wait", opts->wait_s, "with --once, give up after S seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([opts] { run(*opts); });
}

}  // namespace ridanet::cli

#endif  // RIDANET_WITH_BUS
