// ridanet up: launch a virtual drill string and run it. Phases: plan (scenario, link budget, run
// folder, command key), launch (relay processes and, with the capsule source, the motor,
// capsule and navigator services: up_launch.hpp), wait until every station hears its
// neighbours, start (one epoch for all in sim/run_control), watch live (run_watch.hpp), stop,
// collect (every station's frozen report, the services' own files) and summarise. Every child
// is stopped on Ctrl-C, on --duration, and dies with the launcher if the launcher is killed
// (PR_SET_PDEATHSIG).
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "bha/command_auth.hpp"
#include "nav/drilling_plan.hpp"
#include "relay/chain_budget.hpp"
#include "relay/scenario_writer.hpp"
#include "relay/station_config.hpp"
#include "services/bus/participant.hpp"
#include "services/bus/security_material.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/model_clock.hpp"
#include "services/kit/stop_signals.hpp"
#include "tools/ridanet/clock_offsets.hpp"
#include "tools/ridanet/commands.hpp"
#include "tools/ridanet/drilling_scenario.hpp"
#include "tools/ridanet/drilling_summary.hpp"
#include "tools/ridanet/growing_string.hpp"
#include "tools/ridanet/hosts_file.hpp"
#include "tools/ridanet/measure_view.hpp"
#include "tools/ridanet/monitor_service.hpp"
#include "tools/ridanet/monitor_terminal.hpp"
#include "tools/ridanet/nav_view.hpp"
#include "tools/ridanet/process_group.hpp"
#include "tools/ridanet/process_usage.hpp"
#include "tools/ridanet/recorder.hpp"
#include "tools/ridanet/run_summary.hpp"
#include "tools/ridanet/run_watch.hpp"
#include "tools/ridanet/scenario_options.hpp"
#include "tools/ridanet/up_launch.hpp"
#include "tools/ridanet/virtual_run.hpp"

namespace ridanet::cli {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono;
using kit::monotonic_ns;

struct UpOptions {
  ScenarioOptions scenario;
  std::string source = "capsule";
  std::optional<double> rate_hz;
  std::string dds = "cyclonedds";
  std::string air = "dds";  // dds: relay processes on the bus; virtual: the in-process model
  std::optional<double> duration_s;  // default: 120 s with the capsule, 30 s otherwise
  double time_scale = 1.0;
  std::string summary;
  std::string run_dir;
  int32_t domain = 0;
  int stations_per_process = 0;         // 0: automatic (see stations_per_process_for)
  std::string participant = "station";  // station | process (ridanet-relay --participant)
  bool force = false;
  bool quiet = false;
  double match_timeout_s = 0.0;  // 0: 30 s + 0.2 s per station
  uint64_t seed = 1;
  std::size_t queue = 32;
  bool fixed_routes = false;
  std::string firmware = "802.15.4";
  int api_mode = 1;
  uint64_t saturate_packets = 0;
  bool host_waits_tx_status = false;
  std::string pace = "real";
  double pace_step_ms = station::kDefaultPaceStep_ms;
  // Capsule source: the sensor, and the navigator's stop plan.
  std::string imu = "memsense";
  double alignment_s = 30.0;
  double rida_after_s = 40.0;
  double rida_duration_s = 60.0;
  bool no_rotation = false;
  std::string nav_aiding = "rida";
  std::string mag_reference = "wmm";
  std::string imu_record;         // the capsule replays a recorded file instead of its sensor model
  std::string motion = "static";  // the capsule's truth: static or drilling
  double rpm = 60.0;
  std::string vibration = "mild";
  double drill_start_s = 0.0;
  double drill_stop_s = 0.0;
  std::string monitor;       // --monitor ADDR:PORT: serve ridanet monitor's page during the run
  std::string monitor_plan;  // --monitor-plan FILE.csv: the planned well path for its page
  std::string record;        // --record FILE.mcap: record every topic during the run
  std::string hosts;         // --hosts FILE.toml: a string across hosts (hosts_file.hpp)
  bool secure = false;       // --secure: DDS Security, Fast DDS only
  // Drilling a well (the scenario's [drilling] table; these override it).
  std::string well;
  std::optional<int> stands;
  std::optional<double> start_md_m;
};

std::string self_dir() {
  return fs::read_symlink("/proc/self/exe").parent_path().string();
}

std::string timestamp() {
  const auto t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

// Up to 24 stations, one process each (a station can be killed and restarted alone). Longer
// strings: one process per core. Measured on 2 cores (Cyclone, a participant per station, one
// air reader per station): 100 stations matched in 1.5 s at 27 % of one core in 2 processes,
// 5.0 s at 85 % in 20; 200 stations 5.7 s at ~45 % in 2, 13-22 s at ~130 % in 8. Every process
// pair adds discovery and liveliness traffic per participant, and each process's loop is one
// thread, so more processes than cores only cost.
// With a participant per station and discovery scoped to the radio neighbourhood
// (docs/discovery.md), a Cyclone process discovers every participant of the processes that host
// its stations' neighbours, so blocks must stay short beyond 100 stations. Measured at 400
// (Cyclone, 2 cores shared at load 22-120): 200 per process 320/400 matched in 120 s, 40 per
// process 254/400 in 90 s, 20 all in 50 s, 10 (40 processes) 109/400 in 90 s.
constexpr std::size_t kStationBlockLongString = 20;

int stations_per_process_for(std::size_t n, bool participant_per_station) {
  if (n <= 24) return 1;
  if (participant_per_station && n > 100) return static_cast<int>(kStationBlockLongString);
  const std::size_t procs = std::max<std::size_t>(2, std::thread::hardware_concurrency());
  return static_cast<int>((n + procs - 1) / procs);
}

std::string why_not(const relay::Scenario& s, const relay::HopBudget& h) {
  return why_hop_does_not_close(s, h);
}

nlohmann::json link_budget_json(const relay::ChainBudget& budget) {
  nlohmann::json hops = nlohmann::json::array();
  for (const auto& h : budget.hops)
    hops.push_back({{"hop", h.index},
                    {"distance_m", h.distance_m},
                    {"margin_db", h.margin_db},
                    {"predicted_per", h.per},
                    {"predicted_goodput_bps", h.goodput_bps}});
  return hops;
}

void write_summary(const UpOptions& o, const fs::path& dir, const nlohmann::json& j) {
  std::ofstream(dir / "summary.json") << j.dump(2) << "\n";
  if (!o.summary.empty()) std::ofstream(o.summary) << j.dump(2) << "\n";
}

// --air virtual: no processes, no DDS; the model's answer for the same string and seeds.
void run_up_virtual(const UpOptions& o, const relay::Scenario& s, const relay::ChainBudget& budget,
                    const fs::path& dir, double duration_s) {
  if (o.source != "synthetic") {
    fmt::print(stderr,
               "ridanet up: --air virtual needs --source synthetic (the virtual air "
               "carries the radio-only load, not the capsule's processes)\n");
    throw Exit{2};
  }
  if (!o.quiet)
    fmt::print(stderr, "ridanet up: {} stations in the virtual air, {:.0f} s (model)\n", s.stations,
               duration_s);
  const auto r = run_virtual_air(s, {duration_s, o.seed, o.queue, o.fixed_routes, o.firmware,
                                     o.api_mode, o.saturate_packets, o.host_waits_tx_status});
  std::vector<StationView> views;
  for (const auto& st : r.stations) views.push_back({st, 0.0});
  auto j = summary_json(r.streams, views, r.model_time_s);
  j["run"] = {
      {"scenario", s.name},           {"run_dir", dir.string()}, {"air", "virtual"},
      {"stations", s.stations},       {"hops", s.stations - 1},  {"duration_s", r.model_time_s},
      {"wall_time_s", r.wall_time_s}, {"seed", o.seed},          {"fixed_routes", o.fixed_routes},
      {"firmware", o.firmware}};
  j["link_budget"] = link_budget_json(budget);
  write_summary(o, dir, j);
  if (!o.quiet) {
    fmt::print("{}\n", render_view(r.streams, views, r.model_time_s));
    fmt::print(stderr, "ridanet up: summary in {}\n",
               o.summary.empty() ? (dir / "summary.json").string() : o.summary);
  }
  if (!check_accounting(r.streams).ok()) throw Exit{1};
}

// `ip`, for starting a host's processes in its network namespace (execv wants a path).
std::string find_ip() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "";
  dirs += ":/usr/sbin:/sbin:/usr/bin:/bin";
  std::size_t from = 0;
  while (from <= dirs.size()) {
    const auto to = std::min(dirs.find(':', from), dirs.size());
    auto cand = dirs.substr(from, to - from) + "/ip";
    if (to > from && access(cand.c_str(), X_OK) == 0) return cand;
    from = to + 1;
  }
  fmt::print(stderr, "ridanet up: --hosts with start = \"netns\" needs iproute2's `ip`\n");
  throw Exit{2};
}

// The launcher's participant lives on its host: in that host's namespace when the hosts file
// starts the host's processes in one (iproute2 names them under /run/netns). Called before any
// thread exists, so every thread the launcher starts inherits it.
void enter_netns(const std::string& name) {
  const std::string path = "/run/netns/" + name;
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || setns(fd, CLONE_NEWNET) != 0) {
    fmt::print(stderr,
               "ridanet up: cannot enter network namespace '{}' ({}): {}; create it (`ip netns "
               "add`) or run the launcher there with `ip netns exec`\n",
               name, path, std::strerror(errno));
    throw Exit{2};
  }
  close(fd);
}

// Phase 1: the scenario, the link budget's verdict, the run folder.
struct Plan {
  relay::Scenario scenario;
  bool one_station_per_process = false;  // set once the launch options are
  relay::ChainBudget budget;
  fs::path dir;
  std::string scenario_file;
  double duration_s = 0.0;
  std::optional<HostsFile> hosts;
  // Drilling: the schedule the capsule and the navigator share, and their flags.
  std::shared_ptr<const nav::DrillingPlan> drilling;
  std::vector<std::string> plan_args;    // both services
  std::vector<std::string> string_args;  // the capsule: the string's rotation and vibration
  // Relays that enter the hole during the run: started when the BHA passes their depth.
  struct Join {
    int station = 0;
    double md_m = 0.0;
    double model_s = 0.0;  // when the plan's md passes md_m
    ChildSpec spec;
    bool started = false;
    double started_model_s = 0.0;
    std::optional<double> heard_model_s;  // first report hearing all its neighbours
  };
  std::vector<Join> joins;
};

// Model time at which the plan's md first exceeds md_m (it rises only while drilling).
double time_at_md(const nav::DrillingPlan& plan, double md_m) {
  double lo = 0.0, hi = plan.duration_s();
  for (int i = 0; i < 100 && hi - lo > 1e-6; ++i) {
    const double mid = 0.5 * (lo + hi);
    (plan.md_at(mid) > md_m ? hi : lo) = mid;
  }
  return hi;
}

// --well / the scenario's [drilling]: the plan, checked before anything starts (a bad well
// file is one line FILE:LINE and exit 2), the link budget walked as the string grows (refused
// at the first depth where it cannot close), and the run's string and duration from it.
void plan_drilling(UpOptions& o, Plan& pl) {
  std::optional<DrillingScenario> d;
  try {
    if (!o.scenario.scenario_file.empty()) d = load_drilling_scenario(o.scenario.scenario_file);
  } catch (const relay::ScenarioError& e) {
    fmt::print(stderr, "ridanet up: {}\n", e.what());
    throw Exit{2};
  }
  if (!d && o.well.empty() && !o.stands && !o.start_md_m) return;
  if (!d) d.emplace();
  if (!o.well.empty()) d->well = o.well;
  if (o.stands) d->stands = *o.stands;
  if (o.start_md_m) d->start_md_m = o.start_md_m;
  if (d->well.empty()) {
    fmt::print(stderr,
               "ridanet up: drilling needs a well path: --well FILE.csv or well = \"...\" in the "
               "scenario's [drilling] table\n");
    throw Exit{2};
  }
  if (o.source != "capsule" || o.air != "dds") {
    fmt::print(stderr, "ridanet up: drilling a well needs --source capsule and --air dds\n");
    throw Exit{2};
  }
  nav::DrillingPlanParams p;
  p.start_md_m = d->start_md_m.value_or(std::numeric_limits<double>::quiet_NaN());
  p.stands = d->stands;
  p.joints_per_stand = d->joints_per_stand;
  p.joint_length_m = pl.scenario.pipe.joint_length_m;
  p.rop_m_per_h = d->rop_m_per_h;
  p.time_compression = d->time_compression;
  p.first_stop_s = d->first_stop_s;
  p.connection_s = d->connection_s;
  p.string = nav::drilling_vibration(d->vibration);
  p.string.rpm = d->rpm;
  p.string.ramp_s = d->ramp_s;
  try {
    pl.drilling = std::make_shared<const nav::DrillingPlan>(nav::read_well_path(d->well), p);
  } catch (const nav::CsvError& e) {
    fmt::print(stderr, "{}\n", e.what());  // FILE:LINE: what is wrong, what to do
    throw Exit{2};
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "ridanet up: {}\n", e.what());
    throw Exit{2};
  }
  const auto& plan = *pl.drilling;
  // The string as it grows, checked at every length it takes.
  if (auto r = check_growing_string(pl.scenario, plan.start_md_m(), plan.td_md_m(), o.seed)) {
    const int stand = r->md_m <= plan.start_md_m()
                          ? 0
                          : static_cast<int>(std::ceil(
                                (r->md_m - plan.start_md_m()) / plan.stand_length_m() - 1e-9));
    const std::string hop =
        r->hop < 0
            ? std::string("the chain")
            : fmt::format("hop {} (station {} -> {}{}, {:.2f} m)", r->hop, r->hop, r->hop + 1,
                          r->hop + 1 == r->string.stations() - 1 ? ", the surface" : "",
                          r->budget.distance_m);
    fmt::print(stderr,
               "ridanet up: the string cannot close at md {:.2f} m (stand {} of {}, {} relays "
               "in the hole): {} does not close: {}; refusing to drill past it (shorten "
               "chain.spacing_m or drill fewer stands)\n",
               r->md_m, stand, plan.params().stands, r->string.relays, hop, r->why);
    throw Exit{2};
  }
  // The radio string for the run: the one at TD (its longest; see docs/drilling.md); the
  // relays that enter the hole while drilling are started then.
  const auto td = string_at_depth(plan.td_md_m(), pl.scenario.spacing_m);
  const auto at_start = string_at_depth(plan.start_md_m(), pl.scenario.spacing_m);
  for (int j = at_start.relays + 1; j <= td.relays; ++j) {
    Plan::Join jn;
    jn.station = j;
    jn.md_m = join_md_m(j, pl.scenario.spacing_m);
    jn.model_s = time_at_md(plan, jn.md_m);
    pl.joins.push_back(jn);
  }
  // Model limit (docs/drilling.md): the stations keep the TD geometry, so until relay j is
  // started, relay j - 1 reaches the surface over every hop above it at TD.
  for (const auto& jn : pl.joins) {
    double over_m = 0.0;
    for (std::size_t h = static_cast<std::size_t>(jn.station - 1); h < td.hops_m.size(); ++h)
      over_m += td.hops_m[h];
    const auto& sc = pl.scenario;
    const double margin = sc.radio.tx_power_dbm + 2.0 * sc.radio.antenna_gain_dbi -
                          relay::hop_path_loss_db(sc, over_m) - sc.extra_loss_db -
                          sc.radio.sensitivity_dbm;
    if (margin < 0.0) {
      fmt::print(stderr,
                 "ridanet up: until relay {} enters the hole at md {:.2f} m, the string's model "
                 "(stations fixed at their TD positions, docs/drilling.md) has relay {} reach "
                 "the surface over {:.1f} m, {:.1f} dB short of closing; use a chain.spacing_m "
                 "at most half the longest hop that closes\n",
                 jn.station, jn.md_m, jn.station - 1, over_m, -margin);
      throw Exit{2};
    }
  }
  pl.scenario = scenario_at_depth(pl.scenario, td);
  pl.budget = relay::evaluate_chain(pl.scenario, o.seed);
  pl.duration_s = plan.duration_s();
  o.alignment_s = d->alignment_s;
  o.rida_after_s = d->rida_after_s;
  o.rida_duration_s = d->rida_duration_s;
  const auto num = [](double v) { return fmt::format("{}", v); };
  pl.plan_args = {"--well",
                  std::filesystem::absolute(d->well).string(),
                  "--start-md",
                  num(plan.start_md_m()),
                  "--stands",
                  std::to_string(p.stands),
                  "--joints-per-stand",
                  std::to_string(p.joints_per_stand),
                  "--joint-length-m",
                  num(p.joint_length_m),
                  "--rop-m-per-h",
                  num(p.rop_m_per_h),
                  "--time-compression",
                  num(p.time_compression),
                  "--first-stop-s",
                  num(p.first_stop_s),
                  "--connection-s",
                  num(p.connection_s),
                  "--well-toolface-deg",
                  num(d->toolface_deg)};
  pl.string_args = {"--rpm",      num(d->rpm),      "--vibration",
                    d->vibration, "--drill-ramp-s", num(d->ramp_s)};
  if (!o.quiet)
    fmt::print(stderr,
               "ridanet up: drilling {} from md {:.2f} to {:.2f} m: {} stands, {:.1f} s of "
               "drilling each (x{} compressed), {:.0f} s connections, {:.0f} s in all; {} "
               "stations at TD\n",
               d->well, plan.start_md_m(), plan.td_md_m(), p.stands, plan.drill_s(),
               p.time_compression, p.connection_s, plan.duration_s(), td.stations());
}

Plan plan_run(UpOptions& o) {
  Plan pl;
  if (o.rate_hz) o.scenario.sample_rate_hz = o.rate_hz;
  try {
    pl.scenario = build_scenario(o.scenario);
  } catch (const relay::ScenarioError& e) {
    fmt::print(stderr, "ridanet up: {}\n", e.what());
    throw Exit{2};
  }
  if (o.dds != "mixed" && !bus::parse_vendor(o.dds)) {
    fmt::print(stderr, "ridanet up: --dds '{}': use cyclonedds, fastdds or mixed\n", o.dds);
    throw Exit{2};
  }
  if (o.secure && o.dds != "fastdds") {
    fmt::print(stderr, "ridanet up: --secure with --dds {}: refused. {}\n", o.dds,
               bus::security_unsupported_reason(true));
    throw Exit{2};
  }
  if (o.secure && o.air == "virtual") {
    fmt::print(stderr, "ridanet up: --secure needs --air dds (the virtual air has no bus)\n");
    throw Exit{2};
  }
  if (!o.hosts.empty()) {
    try {
      pl.hosts = load_hosts_file(o.hosts);
      place_stations(*pl.hosts, pl.scenario.stations);
      for (const auto& h : pl.hosts->hosts) bus::NetworkProfile::from_file(h.profile);
    } catch (const std::exception& e) {
      fmt::print(stderr, "ridanet up: --hosts: {}\n", e.what());
      throw Exit{2};
    }
  }
  if (std::string error; !o.monitor.empty() && !parse_listen_address(o.monitor, error)) {
    fmt::print(stderr, "ridanet up: --monitor {}\n", error);
    throw Exit{2};
  }
  if (o.pace == "max" && o.source == "capsule" && o.air == "dds") {
    fmt::print(stderr,
               "ridanet up: --pace max with --source capsule: the capsule, motor and navigator "
               "run on the wall clock; use --pace real or --source synthetic\n");
    throw Exit{2};
  }
  if (!o.monitor.empty() && o.air == "virtual") {
    fmt::print(stderr, "ridanet up: --monitor needs --air dds (the virtual air has no bus)\n");
    throw Exit{2};
  }
  pl.duration_s = o.duration_s.value_or(o.source == "capsule" ? 120.0 : 30.0);
  if (o.source == "capsule" && o.air == "dds") {
    const double r = pl.scenario.sample_rate_hz;
    const double per = 150.0 / r;
    if (r <= 0 || std::abs(per - std::round(per)) > 1e-9 || std::fmod(std::round(per), 3.0) != 0) {
      fmt::print(stderr,
                 "ridanet up: sample rate {} Hz: with --source capsule it must divide the "
                 "capsule's 150 Hz by a multiple of 3 (50, 25, 10, 5, 2, 1 Hz ...), so every "
                 "output interval is a whole number of nanoseconds\n",
                 r);
      throw Exit{2};
    }
  }
  if (o.saturate_packets > 0 && o.source != "synthetic") {
    fmt::print(stderr, "ridanet up: --saturate-packets needs --source synthetic\n");
    throw Exit{2};
  }
  pl.budget = relay::evaluate_chain(pl.scenario, o.seed);
  plan_drilling(o, pl);
  if (!pl.budget.connected) {
    for (const auto& h : pl.budget.hops)
      if (!h.closes)
        fmt::print(stderr, "ridanet up: hop {} (station {} -> {}) does not close: {}\n", h.index,
                   h.index, h.index + 1, why_not(pl.scenario, h));
    if (!o.force) {
      fmt::print(stderr,
                 "ridanet up: refusing a string the link budget says cannot connect "
                 "(use --force to run it anyway)\n");
      throw Exit{2};
    }
  }
  pl.dir = o.run_dir.empty() ? fs::path("runs") / timestamp() : fs::path(o.run_dir);
  fs::create_directories(pl.dir / "logs");
  pl.scenario_file = (pl.dir / "scenario.toml").string();
  relay::write_scenario_file(pl.scenario, pl.scenario_file);
  return pl;
}

// Who is who (processes.json), for an operator or a test that wants to kill or restart one.
void write_processes_json(const Plan& pl, uint32_t run_id, const ProcessGroup& group) {
  nlohmann::json procs = nlohmann::json::array();
  for (const auto& c : group.children())
    procs.push_back({{"name", c.spec.name},
                     {"pid", c.pid},
                     {"host", c.spec.host},
                     {"argv", c.spec.argv},
                     {"log", c.spec.log_path}});
  std::ofstream(pl.dir / "processes.json")
      << nlohmann::json{{"run_id", run_id}, {"launcher_pid", getpid()}, {"processes", procs}}.dump(
             2)
      << "\n";
}

// Phase 2a: what every process of the string gets (and the run's motor key).
LaunchOptions launch_options(const UpOptions& o, const Plan& pl, uint32_t run_id) {
  LaunchOptions lo;
  lo.bin_dir = self_dir();
  lo.run_dir = pl.dir.string();
  lo.scenario_file = pl.scenario_file;
  lo.dds = o.dds;
  lo.source = o.source;
  lo.domain = o.domain;
  lo.run_id = run_id;
  const auto n = static_cast<std::size_t>(pl.scenario.stations);
  lo.stations_per_process = o.stations_per_process > 0
                                ? o.stations_per_process
                                : stations_per_process_for(n, o.participant == "station");
  lo.participant = o.participant;
  lo.seed = o.seed;
  lo.queue = o.queue;
  lo.fixed_routes = o.fixed_routes;
  lo.firmware = o.firmware;
  lo.api_mode = o.api_mode;
  lo.saturate_packets = o.saturate_packets;
  lo.host_waits_tx_status = o.host_waits_tx_status;
  lo.time_scale = o.time_scale;
  lo.pace = o.pace;
  lo.pace_step_ms = o.pace_step_ms;
  lo.imu = o.imu;
  lo.sample_rate_hz = pl.scenario.sample_rate_hz;
  lo.encoding = std::string(relay::sample_encoding_name(pl.scenario.packing.encoding));
  lo.alignment_s = o.alignment_s;
  lo.rida_after_s = o.rida_after_s;
  lo.rida_duration_s = o.rida_duration_s;
  lo.no_rotation = o.no_rotation;
  lo.nav_aiding = o.nav_aiding;
  lo.mag_reference = o.mag_reference;
  if (!o.imu_record.empty()) lo.imu_record = fs::absolute(o.imu_record).string();
  lo.motion = o.motion;
  lo.rpm = o.rpm;
  lo.vibration = o.vibration;
  lo.drill_start_s = o.drill_start_s;
  lo.drill_stop_s = o.drill_stop_s;
  lo.plan_args = pl.plan_args;
  lo.string_args = pl.string_args;
  if (o.source == "capsule") {
    // A per-run key, 0600 in the run folder: the motor accepts only commands signed with it.
    lo.key_file = (pl.dir / "motor.key").string();
    bha::write_command_key_file(lo.key_file, bha::generate_command_key());
  }
  if (pl.hosts) {
    lo.hosts = pl.hosts;
    for (const auto& h : pl.hosts->hosts)
      if (h.start == HostStart::netns) lo.ip_path = find_ip();
  }
  if (o.secure) lo.security_dir = (pl.dir / "security").string();
  return lo;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Phase 2b: every process of the string, and who is who (processes.json) for an operator or a
// test that wants to kill or restart one. A host the launcher does not start processes on
// (start = "external") gets its command lines in host-NAME.sh instead.
void launch(Plan& pl, const std::vector<ChildSpec>& plan, uint32_t run_id, ProcessGroup& group) {
  nlohmann::json procs = nlohmann::json::array();
  std::map<std::string, std::string> scripts;
  for (const auto& c : plan) {
    // A relay that enters the hole later is started then (one station per process only).
    auto held = std::find_if(pl.joins.begin(), pl.joins.end(), [&](const Plan::Join& j) {
      return pl.one_station_per_process && c.name == fmt::format("relay-{}", j.station);
    });
    if (held != pl.joins.end()) {
      held->spec = c;
      continue;
    }
    if (!c.external) {
      group.start(c);
      const auto& s = group.children().back();
      procs.push_back({{"name", c.name},
                       {"pid", s.pid},
                       {"host", c.host},
                       {"argv", c.argv},
                       {"log", c.log_path}});
      continue;
    }
    std::string line;
    for (const auto& a : c.argv) line += (line.empty() ? "" : " ") + shell_quote(a);
    scripts[c.host] += line + " > " + shell_quote(c.log_path) + " 2>&1 &\n";
    procs.push_back({{"name", c.name}, {"host", c.host}, {"argv", c.argv}, {"external", true}});
  }
  std::erase_if(pl.joins, [](const Plan::Join& j) { return j.spec.name.empty(); });
  for (const auto& [host, lines] : scripts) {
    const auto path = pl.dir / ("host-" + host + ".sh");
    std::ofstream(path) << "#!/bin/sh\n# ridanet up --hosts: the processes of host '" << host
                        << "' for run " << run_id
                        << ". Start them on that host (the scenario, profile and security files "
                           "at these paths there), by any launcher.\n"
                        << lines << "wait\n";
    fs::permissions(path, fs::perms::owner_all, fs::perm_options::replace);
    fmt::print(stderr, "ridanet up: host '{}' is external: start {} there\n", host, path.string());
  }
  std::ofstream(pl.dir / "processes.json")
      << nlohmann::json{{"run_id", run_id}, {"launcher_pid", getpid()}, {"processes", procs}}.dump(
             2)
      << "\n";
}

// Phase 3: until every station hears all its neighbours. Returns the time it took.
double wait_matched(const UpOptions& o, std::size_t n, RunWatch& watch, ProcessGroup& group,
                    const std::atomic<bool>& interrupted,
                    const std::function<std::size_t()>& ready_count) {
  const auto t_launch = steady_clock::now();
  const double timeout_s =
      o.match_timeout_s > 0 ? o.match_timeout_s : 30.0 + 0.2 * static_cast<double>(n);
  const auto deadline =
      t_launch + duration_cast<steady_clock::duration>(duration<double>(timeout_s));
  std::size_t shown = SIZE_MAX;
  while (!interrupted) {
    const auto k = ready_count();
    if (k != shown) {
      // `shown` is also what the wait below compares with: set it quiet or not (with --quiet
      // it stayed SIZE_MAX, so the wait returned at once and this loop spun a core until all
      // matched; perf of a 400-station start-up found the launcher's main thread busy in
      // RunWatch::ready and in polling its children).
      if (!o.quiet) fmt::print(stderr, "  matched {}/{} stations\n", k, n);
      shown = k;
    }
    if (k == n) return duration<double>(steady_clock::now() - t_launch).count();
    if (steady_clock::now() > deadline) break;
    const int exited = group.wait_any(milliseconds(0));
    if (exited >= 0) {
      const auto& c = group.children()[static_cast<std::size_t>(exited)];
      fmt::print(stderr, "ridanet up: {} exited during start-up (status {}); see {}\n", c.spec.name,
                 c.status, c.spec.log_path);
      // Its last words say why (a refused string, a bad scenario): show them here too.
      std::ifstream log(c.spec.log_path);
      std::string line, last;
      while (std::getline(log, line))
        if (!line.empty()) last = line;
      if (!last.empty()) fmt::print(stderr, "ridanet up: {}: {}\n", c.spec.name, last);
      // A relay that refuses its input (exit 2) makes the run's input bad, not the run.
      throw Exit{WIFEXITED(c.status) && WEXITSTATUS(c.status) == 2 ? 2 : 1};
    }
    watch.stations.wait_until([&] { return interrupted || ready_count() != shown; },
                              steady_clock::now() + milliseconds(200));
  }
  if (interrupted) throw Exit{130};
  fmt::print(stderr, "ridanet up: only {}/{} stations matched their neighbours within {:.0f} s\n",
             ready_count(), n, timeout_s);
  // Scoped to the radio neighbourhood (docs/discovery.md), 400 participants on 2 cores match
  // in 4-5 s on Cyclone; 100 on Fast DDS or mixed do not run (BENCHMARKS.md, "Scale").
  if (o.participant == "station" && n > 200)
    fmt::print(stderr,
               "ridanet up: {} stations are {} DDS participants; --participant process lets the "
               "stations of each relay process share one\n",
               n, n);
  throw Exit{1};
}

// The per-hop table, the monitor's navigation and alert lines, and the motor and survey lines.
std::string live_text(RunWatch& watch, SurfaceMonitor& web, double elapsed_s, bool capsule) {
  const auto now = steady_clock::now();
  web.state().tick(now);
  std::string text = render_view(watch.stream_list(), watch.station_views(), elapsed_s) + "\n" +
                     render_monitor_lines(web.state().state_json(now));
  if (!capsule) return text;
  std::optional<MotorStatus> motor;
  if (auto v = watch.motor_at_surface.samples(); !v.empty()) motor = v.front();
  text += render_motor_line(motor);
  if (auto line = render_survey_line(watch.surveys()); !line.empty()) text += "\n" + line;
  return text;
}

void run_up(UpOptions& o) {
  auto pl = plan_run(o);
  const auto n = static_cast<std::size_t>(pl.scenario.stations);
  if (o.air == "virtual" && !o.record.empty()) {
    fmt::print(stderr, "ridanet up: --record needs --air dds (the virtual air has no bus)\n");
    throw Exit{2};
  }
  if (!o.monitor_plan.empty() && o.monitor.empty()) {
    fmt::print(stderr, "ridanet up: --monitor-plan needs --monitor ADDR:PORT\n");
    throw Exit{2};
  }
  MonitorServerOptions web_options;  // read before anything starts: a bad plan is bad input
  if (!o.monitor_plan.empty())
    web_options.plan = load_monitor_plan(o.monitor_plan, "ridanet up --monitor-plan");
  if (o.air == "virtual") {
    run_up_virtual(o, pl.scenario, pl.budget, pl.dir, pl.duration_s);
    return;
  }
  const bool capsule = o.source == "capsule";
  // Signals go to our own thread; children unblock them before exec.
  const auto run_id = static_cast<uint32_t>(getpid());
  auto launcher_profile = bus::NetworkProfile::loopback();
  if (pl.hosts) {
    const auto& lh = pl.hosts->launcher_host();
    if (lh.start == HostStart::netns) enter_netns(lh.netns);
    launcher_profile = bus::NetworkProfile::from_file(lh.profile);
  }
  const auto lo = launch_options(o, pl, run_id);
  pl.one_station_per_process = lo.stations_per_process == 1;
  const auto plan = launch_plan(lo, pl.scenario);
  if (o.secure) {
    // Fresh material for this run only: one identity per process, the launcher's, and an
    // observer that may subscribe but not publish (for tools attaching to the run).
    bus::SecurityMaterialOptions sm;
    sm.dir = lo.security_dir;
    sm.domain_min = sm.domain_max = o.domain;
    const auto all = bus::ridanet_topic_patterns();
    for (const auto& c : plan) sm.grants.push_back({c.name, all, all});
    sm.grants.push_back({"launcher", all, all});
    sm.grants.push_back({"observer", {}, all});
    try {
      bus::generate_security_material(sm);
    } catch (const std::exception& e) {
      fmt::print(stderr, "ridanet up: --secure: {}\n", e.what());
      throw Exit{1};
    }
    launcher_profile.security = bus::SecurityFiles::from_dir(lo.security_dir, "launcher");
  }
  kit::StopSignals signals;
  std::atomic<bool> interrupted{false};
  const auto launcher_vendor =
      o.dds == "mixed" ? bus::Vendor::cyclonedds : *bus::parse_vendor(o.dds);
  auto participant = bus::Participant::create(launcher_vendor, o.domain, launcher_profile);
  RunWatch watch(*participant);
  std::optional<ClockOffsetProbe> clocks;
  if (pl.hosts) clocks.emplace(*participant);
  // ridanet monitor on the launcher's participant: the live view's nav and alert lines, and the
  // web page on --monitor ADDR:PORT, for as long as the run lasts.
  auto web = start_surface_monitor(*participant, o.monitor, monitor_config_for(pl.scenario),
                                   "ridanet up", web_options);
  auto recording = start_recorder(*participant, o.record, "ridanet up");
  auto control = kit::open_writer(*participant, topics::run_control);
  RunControl rc;
  rc.run_id = run_id;
  rc.state = RunState::RUN_WAITING;
  rc.time_scale = o.time_scale;
  rc.duration_s = pl.duration_s;
  control.write(rc);
  signals.on_stop([&](int) {
    interrupted = true;
    watch.notify();
  });

  ProcessGroup group;
  launch(pl, plan, run_id, group);
  if (!o.quiet)
    fmt::print(stderr, "ridanet up: {} stations in {} processes ({}, source {}), run folder {}\n",
               n, group.children().size(), o.dds, o.source, pl.dir.string());
  // Stations present at the start, and how many of their neighbours are (a relay that enters
  // the hole later is heard once it is started).
  std::vector<bool> present(n, true);
  for (const auto& j : pl.joins) present[static_cast<std::size_t>(j.station)] = false;
  const auto station_configs = relay::derive_station_configs(pl.scenario);
  std::vector<uint32_t> expected(n, 0);
  for (const auto& cfg : station_configs)
    for (const auto& nb : cfg.neighbours)
      if (present[static_cast<std::size_t>(nb.index)])
        ++expected[static_cast<std::size_t>(cfg.index)];
  const auto ready_count = [&]() -> std::size_t {
    if (pl.joins.empty()) return watch.ready(n);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto st = watch.stations.get(static_cast<uint32_t>(i));
      if (present[i] && st && st->neighbours_heard >= expected[i]) ++k;
    }
    return k + (n - static_cast<std::size_t>(std::count(present.begin(), present.end(), true)));
  };
  const double startup_s = wait_matched(o, n, watch, group, interrupted, ready_count);
  nlohmann::json hosts_json = nlohmann::json::array();
  if (pl.hosts) {
    // Each host's clock, measured before the epoch is chosen (clock_offsets.hpp): said, and
    // sent with the epoch so that each host reads it on its own clock.
    std::vector<std::string> names;
    std::vector<std::pair<int, int>> blocks;
    for (std::size_t i = 0; i < pl.hosts->hosts.size(); ++i)
      names.push_back(pl.hosts->hosts[i].name);
    for (const auto& b : place_stations(*pl.hosts, static_cast<int>(n)))
      blocks.emplace_back(b.first, b.last);
    const auto verdict = judge_clocks(clocks->stations(), names, blocks);
    for (std::size_t i = 0; i < verdict.hosts.size(); ++i) {
      const auto& h = verdict.hosts[i];
      hosts_json.push_back({{"host", h.host},
                            {"first_station", blocks[i].first},
                            {"last_station", blocks[i].second},
                            {"clock_ahead_s", h.ahead_s},
                            {"clock_reports", h.reports}});
      // Each host reads the epoch on its own clock: shifted by how far that clock is ahead.
      rc.host_epoch_shift_ns.push_back(h.ahead_ns);
      if (!o.quiet)
        fmt::print(
            stderr,
            "  host {}: stations {}-{}, clock {:+.4f} s against the launcher's ({} reports)\n",
            h.host, blocks[i].first, blocks[i].second, h.ahead_s, h.reports);
    }
    for (const auto& w : verdict.warnings) fmt::print(stderr, "ridanet up: warning: {}\n", w);
    if (!verdict.refusal.empty()) {
      fmt::print(stderr, "ridanet up: refusing to start: {}\n", verdict.refusal);
      throw Exit{1};
    }
  }
  if (!o.quiet)
    fmt::print(stderr, "ridanet up: all matched after {:.2f} s; running {:.0f} s (model)\n",
               startup_s, pl.duration_s);

  // Phase 4: start. Everyone shares this epoch on CLOCK_MONOTONIC.
  const int64_t epoch = monotonic_ns() + static_cast<int64_t>(kStartLead_s * 1e9);
  rc.state = RunState::RUN_RUNNING;
  rc.start_time_ns = static_cast<uint64_t>(epoch);
  control.write(rc);
  const kit::ModelClock clock(epoch, o.time_scale);
  const int64_t end = clock.monotonic_for(static_cast<int64_t>(pl.duration_s * 1e9));
  const bool tty = isatty(STDOUT_FILENO) != 0;
  int64_t next_view = epoch + 1'000'000'000;
  const auto mono_tp = [](int64_t m) { return steady_clock::time_point(nanoseconds(m)); };
  // Phase 4b: run until every station has decided the whole duration (its report says
  // finished). At pace real that is the wall clock's end plus the lag; at pace max whenever the
  // promises get there. A string that makes no progress for 60 s of wall time is given up.
  const int64_t model_end = static_cast<int64_t>(pl.duration_s * 1e9);
  int64_t last_progress_mono = monotonic_ns();
  int64_t last_progress_model = -1;
  bool finished = false;
  // The throughput test is over once the surface has every packet: the string has nothing left
  // to carry, and a DigiMesh string would otherwise exchange promises until the duration ends
  // (its network ACKs and route requests can go either way, so its promises never run out).
  bool all_delivered = false;
  // Stations of a relay process that exited (killed), and when: not waited for while they stay
  // silent. The string routes around them; one started again reports again and counts again.
  using WatchClock = kit::LatestByKey<StationStats>::Clock;
  std::map<uint32_t, WatchClock::time_point> gone_at;
  std::set<uint32_t> gone;
  while (!interrupted) {
    const int exited = group.wait_any(milliseconds(0));
    if (exited >= 0) {
      const auto& c = group.children()[static_cast<std::size_t>(exited)];
      fmt::print(stderr, "ridanet up: {} exited during the run (status {}); see {}\n", c.spec.name,
                 c.status, c.spec.log_path);
      int first = 0, last = -1;
      if (std::sscanf(c.spec.name.c_str(), "relay-%d-%d", &first, &last) == 1) last = first;
      for (int k = first; k <= last; ++k) gone_at[static_cast<uint32_t>(k)] = WatchClock::now();
    }
    // The string grows: a relay enters the hole once the BHA has passed its depth, and joins
    // the running string by discovery.
    const double model_now_s = static_cast<double>(clock.now()) * 1e-9;
    for (auto& jn : pl.joins) {
      if (!jn.started && model_now_s >= jn.model_s) {
        group.start(jn.spec);
        jn.started = true;
        present[static_cast<std::size_t>(jn.station)] = true;
        jn.started_model_s = model_now_s;
        write_processes_json(pl, run_id, group);
        if (!o.quiet)
          fmt::print(stderr, "ridanet up: md {:.1f} m at {:.1f} s: relay {} enters the hole\n",
                     jn.md_m, model_now_s, jn.station);
      }
      if (jn.started && !jn.heard_model_s) {
        // Joined: it hears every neighbour that is in the hole now.
        uint32_t in_hole = 0;
        for (const auto& nb : station_configs[static_cast<std::size_t>(jn.station)].neighbours)
          if (present[static_cast<std::size_t>(nb.index)]) ++in_hole;
        if (const auto st = watch.stations.get(static_cast<uint32_t>(jn.station));
            st && st->neighbours_heard >= std::max<uint32_t>(1, in_hole))
          jn.heard_model_s = model_now_s;
      }
    }
    gone.clear();
    for (const auto& [k, at] : gone_at) {
      const auto seen = watch.stations.arrived(k);
      if (!seen || *seen <= at) gone.insert(k);
    }
    const auto progress = watch.decided_progress(n, gone);
    if (progress.finished == n) {
      finished = true;
      break;
    }
    if (o.saturate_packets > 0)
      if (auto st = watch.streams.get(1); st && st->delivered >= o.saturate_packets) {
        all_delivered = true;
        break;
      }
    if (progress.min_model_ns > last_progress_model) {
      last_progress_model = progress.min_model_ns;
      last_progress_mono = monotonic_ns();
    } else if (monotonic_ns() - last_progress_mono > 60'000'000'000LL && monotonic_ns() >= end) {
      fmt::print(stderr,
                 "ridanet up: no station has decided more for 60 s (slowest at {:.3f} s of "
                 "{:.0f} s): stopping; see the relay logs for the station held back\n",
                 static_cast<double>(progress.min_model_ns) * 1e-9, pl.duration_s);
      break;
    }
    if (monotonic_ns() >= next_view) {
      if (!o.quiet) {
        const double shown =
            o.pace == "max"
                ? static_cast<double>(std::max<int64_t>(0, progress.min_model_ns)) * 1e-9
                : std::min(static_cast<double>(clock.now()) * 1e-9, pl.duration_s);
        fmt::print("{}{}\n", tty ? "\x1b[H\x1b[2J" : "", live_text(watch, *web, shown, capsule));
        std::fflush(stdout);
      }
      next_view = monotonic_ns() + 1'000'000'000;
    }
    watch.stations.wait_until([&] { return interrupted.load(); },
                              mono_tp(std::min(std::max(end, monotonic_ns() + 200'000'000),
                                               std::min(next_view, monotonic_ns() + 200'000'000))));
  }
  (void)model_end;

  // Phase 5: stop. Stations freeze at the stop and keep repeating their final numbers; the
  // services write their own files and exit. What each process cost over the run, first.
  nlohmann::json usage = nlohmann::json::array();
  const double run_wall_s = static_cast<double>(monotonic_ns() - epoch) * 1e-9;
  for (const auto& c : group.children())
    if (auto u = process_usage(c.pid); u && !c.exited)
      usage.push_back({{"name", c.spec.name},
                       {"cpu_s", u->cpu_s},
                       {"cpu_pct_of_core", run_wall_s > 0 ? 100.0 * u->cpu_s / run_wall_s : 0.0},
                       {"rss_mb", u->rss_mb}});
  const int64_t stop_mono = monotonic_ns();
  const auto stop_seen = steady_clock::now();
  // Stopped because everything arrived: as far as every station has decided (at pace max the
  // wall clock says nothing about model time).
  const int64_t stop_model =
      finished ? static_cast<int64_t>(pl.duration_s * 1e9)
      : all_delivered
          ? std::max<int64_t>(0, watch.decided_progress(n, gone).min_model_ns)
          : std::max<int64_t>(0, std::min(clock.model_at(stop_mono),
                                          watch.decided_progress(n, gone).min_model_ns));
  const double run_lag_s = static_cast<double>(monotonic_ns() - end) * 1e-9 * o.time_scale;
  rc.state = RunState::RUN_STOPPING;
  control.write(rc);
  watch.freeze_deadlines();
  const uint32_t stream_id = 1;  // the capsule's stream, or the synthetic one
  const bool final_ok = watch.stations.wait_until(
      [&] {
        auto st = watch.streams.get(stream_id);
        return o.source == "none" || (st && static_cast<int64_t>(st->report_time_ns) >= stop_model);
      },
      steady_clock::now() + seconds(5));
  // Every station's frozen report (sent after the stop) must be in before the summary is made.
  watch.stations.wait_until([&] { return watch.all_reported_since(n, stop_seen, gone); },
                            steady_clock::now() + seconds(5));
  auto streams = watch.stream_list();
  auto stations = watch.station_views();
  // The services end on the stop by themselves, after writing their files.
  const auto services_deadline = steady_clock::now() + seconds(10);
  for (std::size_t i = 0; i < group.children().size(); ++i) {
    const auto& c = group.children()[i];
    if (c.spec.name.rfind("relay-", 0) == 0) continue;
    while (!group.children()[i].exited && steady_clock::now() < services_deadline)
      group.wait_any(milliseconds(100));
  }
  group.stop_all();
  finish_recorder(recording, "ridanet up");

  // Phase 6: the summary.
  auto j = summary_json(streams, stations, static_cast<double>(stop_model) * 1e-9);
  j["run"] = {{"scenario", pl.scenario.name},
              {"run_dir", pl.dir.string()},
              {"air", "dds"},
              {"dds", o.dds},
              {"source", o.source},
              {"stations", n},
              {"hops", n - 1},
              {"processes", group.children().size()},
              {"time_scale", o.time_scale},
              {"pace", o.pace},
              {"pace_step_s", o.pace == "real" ? o.pace_step_ms * 1e-3 : 0.0},
              {"finished", finished},
              {"stopped_all_delivered", all_delivered},
              // How far behind the wall clock the string fell: the worst overdue decision of
              // any station (pace real; a step's wait included), and how long after the wall
              // clock's end the last station finished (model s).
              {"max_lag_s", watch.max_lag_s()},
              {"end_lag_s", o.pace == "real" ? std::max(0.0, run_lag_s) : 0.0},
              {"wall_s", run_wall_s},
              {"fixed_routes", o.fixed_routes},
              {"firmware", o.firmware},
              {"duration_s", static_cast<double>(stop_model) * 1e-9},
              {"startup_to_all_matched_s", startup_s},
              {"hosts", hosts_json},
              {"secure", o.secure},
              {"interrupted", interrupted.load()},
              {"final_stream_report", final_ok}};
  // The capsule, motor and navigator keep the wall clock; a string behind it hands the
  // navigator its samples and the motor its commands that much late, so a stop's R-IDA turns
  // later than the navigator meant. Beyond a tenth of the navigator's default wait before it
  // commands R-IDA (10 s static) the run's navigation is not that of a string in step.
  constexpr double kCapsuleLagWarn_s = 1.0;
  j["run"]["warnings"] = nlohmann::json::array();
  if (capsule && o.pace == "real" && watch.max_lag_s() > kCapsuleLagWarn_s) {
    const std::string w = fmt::format(
        "the string fell {:.1f} s behind the wall clock that the capsule, motor and navigator "
        "keep: samples reached the navigator, and commands the motor, up to that late, so its "
        "stops, rotations and surveys are not those of a string in step (run.max_lag_s)",
        watch.max_lag_s());
    fmt::print(stderr, "ridanet up: warning: {}\n", w);
    j["run"]["warnings"].push_back(w);
  }
  j["link_budget"] = link_budget_json(pl.budget);
  // CPU from launch (start-up included) over the run's wall time; RSS at the stop.
  j["process_usage"] = usage;
  if (capsule) add_capsule_blocks(j, watch, pl.dir);
  if (pl.drilling) {
    nlohmann::json joins = nlohmann::json::array();
    int joined = 0;
    for (const auto& jn : pl.joins) {
      nlohmann::json e = {
          {"station", jn.station},
          {"md_m", jn.md_m},
          {"planned_s", jn.model_s},
          {"started", jn.started},
          {"started_s", jn.started ? nlohmann::json(jn.started_model_s) : nullptr},
          {"heard_neighbours_s", jn.heard_model_s ? nlohmann::json(*jn.heard_model_s) : nullptr}};
      for (const auto& v : stations)
        if (static_cast<int>(v.stats.station_id) == jn.station) e["forwarded"] = v.stats.forwarded;
      for (const auto& v : stations)
        if (static_cast<int>(v.stats.station_id) == jn.station - 1)
          e["next_hop_of_station_below"] = v.stats.next_hop;
      if (jn.heard_model_s) ++joined;
      joins.push_back(e);
    }
    j["drilling"] = drilling_summary(*pl.drilling, pl.scenario.spacing_m, pl.dir, joins, joined);
  }
  const std::string summary_path =
      o.summary.empty() ? (pl.dir / "summary.json").string() : o.summary;
  write_summary(o, pl.dir, j);
  if (!o.quiet) {
    fmt::print("{}\n", live_text(watch, *web, static_cast<double>(stop_model) * 1e-9, capsule));
    fmt::print(stderr, "ridanet up: summary in {}\n", summary_path);
  }
  if (!final_ok) {
    fmt::print(stderr,
               "ridanet up: the surface never sent its final numbers; the summary is the last "
               "report seen\n");
    throw Exit{1};
  }
  if (!check_accounting(streams).ok()) throw Exit{1};
  if (interrupted) throw Exit{130};
}

}  // namespace

void add_up_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("up", "Launch a virtual drill string, run it, show it live, summarise it");
  static UpOptions o;
  // A flag given twice takes its last value, so wrappers can pass defaults that users override
  // (deploy/run.sh passes --duration; `bash deploy/run.sh --duration 300` wins).
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  add_scenario_options(*cmd, o.scenario);
  cmd->add_option("--source", o.source,
                  "capsule: the whole system (capsule, motor, relays as bridges, navigator); "
                  "synthetic: a radio-only load (not an IMU); none: the radio alone")
      ->check(CLI::IsMember({"capsule", "synthetic", "none"}))
      ->capture_default_str();
  cmd->add_option("--imu", o.imu, "Capsule sensor preset: memsense, adis16488a, stim300")
      ->check(CLI::IsMember({"memsense", "adis16488a", "stim300"}))
      ->capture_default_str();
  cmd->add_option("--motion", o.motion,
                  "Capsule truth: static (moves with the motor only) or drilling (string "
                  "rotation at --rpm and --vibration from --drill-start-s to --drill-stop-s, "
                  "nav/drilling_motion.hpp)")
      ->check(CLI::IsMember({"static", "drilling"}))
      ->capture_default_str();
  cmd->add_option("--rpm", o.rpm, "Drilling: rotary speed of the string (rev/min)")
      ->check(CLI::Range(0.0, 300.0))
      ->capture_default_str();
  cmd->add_option("--vibration", o.vibration, "Drilling vibration level")
      ->check(CLI::IsMember({"none", "mild", "severe"}))
      ->capture_default_str();
  cmd->add_option("--drill-start-s", o.drill_start_s, "Drilling: start (model s)")
      ->capture_default_str();
  cmd->add_option("--drill-stop-s", o.drill_stop_s,
                  "Drilling: end (model s; 0: the capsule's default)");
  cmd->add_option("--imu-record", o.imu_record,
                  "The capsule replays this recorded IMU file (thesis or ridanet format) instead "
                  "of its sensor model (no truth, so no azimuth error in the summary)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--rate-hz", o.rate_hz,
                  "Samples per second over the radio (overrides the scenario's)");
  cmd->add_option("--alignment-s", o.alignment_s, "Navigator: static data for the coarse alignment")
      ->capture_default_str();
  cmd->add_option("--rida-after-s", o.rida_after_s,
                  "Navigator: command the R-IDA rotation once a stop is static this long")
      ->capture_default_str();
  cmd->add_option("--rida-duration-s", o.rida_duration_s, "Navigator: R-IDA rotation length")
      ->capture_default_str();
  cmd->add_flag("--no-rotation", o.no_rotation, "Navigator: never command a rotation (ZUPT only)");
  cmd->add_option("--nav-aiding", o.nav_aiding,
                  "Navigator: rida | rida+mag (one magnetometer survey and heading update per "
                  "rotation)")
      ->check(CLI::IsMember({"rida", "rida+mag"}))
      ->capture_default_str();
  cmd->add_option("--mag-reference", o.mag_reference,
                  "Navigator rida+mag: reference field uncertainty model, wmm | ifr")
      ->check(CLI::IsMember({"wmm", "ifr"}))
      ->capture_default_str();
  cmd->add_option("--dds", o.dds, "cyclonedds, fastdds, or mixed (processes alternate)")
      ->capture_default_str();
  cmd->add_option("--air", o.air,
                  "dds: relay processes on the bus; virtual: the same string in the in-process "
                  "model (no DDS, faster than real time), the reference a DDS run is judged by")
      ->check(CLI::IsMember({"dds", "virtual"}))
      ->capture_default_str();
  cmd->add_option("--duration", o.duration_s,
                  "Run length in model seconds (default 120 with the capsule, 30 otherwise)");
  cmd->add_option("--time-scale", o.time_scale, "Model seconds per real second")
      ->capture_default_str();
  cmd->add_option("--summary", o.summary, "Also write the summary JSON here");
  cmd->add_option("--run-dir", o.run_dir, "Run folder (default runs/<date-time>)");
  cmd->add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  cmd->add_option("--stations-per-process", o.stations_per_process,
                  "Stations hosted by one process (0: automatic)")
      ->capture_default_str();
  cmd->add_option("--participant", o.participant,
                  "station: each station its own DDS participant; process: the stations of one "
                  "relay process share one (for long strings: discovery grows with "
                  "participants squared)")
      ->check(CLI::IsMember({"station", "process"}))
      ->capture_default_str();
  cmd->add_option("--match-timeout-s", o.match_timeout_s,
                  "How long start-up may take (0: automatic)");
  cmd->add_option("--seed", o.seed, "RNG seed")->capture_default_str();
  cmd->add_flag("--fixed-routes", o.fixed_routes,
                "Never route around a silent next hop (XBee 802.15.4 firmware: fixed DH/DL)");
  cmd->add_option("--queue", o.queue, "Store-and-forward queue per station")->capture_default_str();
  cmd->add_option("--firmware", o.firmware,
                  "XBee firmware of every station: 802.15.4 (MCU relays) or digimesh (module "
                  "routing, network ACKs, 73-octet payloads); a relay that hears another "
                  "firmware refuses to start")
      ->check(CLI::IsMember({"802.15.4", "digimesh"}))
      ->capture_default_str();
  cmd->add_option("--api-mode", o.api_mode,
                  "XBee AP at the ends: 0 Transparent, 1 API, 2 API escaped")
      ->check(CLI::IsMember({0, 1, 2}))
      ->capture_default_str();
  cmd->add_flag("--host-waits-tx-status", o.host_waits_tx_status,
                "Every MCU writes its next TX request only once the previous one's TX status "
                "is back (the manual's advice in API mode), instead of whenever CTS allows");
  cmd->add_option("--saturate-packets", o.saturate_packets,
                  "Synthetic source: Digi's throughput test instead of the stream's schedule "
                  "(this many packets into the BHA's UART as fast as flow control allows; "
                  "ridanet throughput --dds runs it)")
      ->capture_default_str();
  cmd->add_option("--pace", o.pace,
                  "real: the string never runs ahead of the wall clock x --time-scale; max: as "
                  "fast as the stations' promises allow (--source synthetic or none). Both give "
                  "the virtual air's result")
      ->check(CLI::IsMember({"real", "max"}))
      ->capture_default_str();
  cmd->add_option("--pace-step-ms", o.pace_step_ms,
                  "Pace real: the relays decide in steps of this much wall time, up to one step "
                  "behind the wall clock, for far fewer promise messages (0: continuously; "
                  "docs/station.md, \"Pace real in steps\")")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_flag("--force", o.force, "Run even if the link budget says the chain cannot connect");
  cmd->add_flag("--quiet", o.quiet, "No live view");
  cmd->add_option("--monitor", o.monitor,
                  "Serve ridanet monitor's page on ADDR:PORT during the run (e.g. 127.0.0.1:8080)");
  cmd->add_option(
      "--monitor-plan", o.monitor_plan,
      "Planned well path CSV (md_m, inc_deg, azi_deg) for the monitor's trajectory view");
  cmd->add_option("--hosts", o.hosts,
                  "A string across hosts (deploy/hosts/*.toml): which stations run where, each "
                  "host's network profile; the launcher starts them there (docs/hosts.md)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--secure", o.secure,
                "DDS Security (PKI-DH, AES-GCM-GMAC, topic access control) with material made "
                "for this run under RUN_DIR/security; Fast DDS only");
  cmd->add_option("--record", o.record,
                  "Record every topic of the run into this MCAP file (see ridanet record)");
  cmd->add_option("--well", o.well,
                  "Drill this well path (CSV md_m, inc_deg, azi_deg[, tvd_m, north_m, east_m]) on "
                  "the scenario's [drilling] schedule (deploy/scenarios/drilling.toml)");
  cmd->add_option("--stands", o.stands, "Drilling: stands of three joints to drill")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--start-md", o.start_md_m,
                  "Drilling: start md (default: the well's first station)");
  cmd->callback([] { run_up(o); });
}

}  // namespace ridanet::cli
