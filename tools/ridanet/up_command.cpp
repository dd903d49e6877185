// ridanet up: launch a virtual drill string (one ridanet-relay process per station, or several
// stations per process for long strings), wait until every station hears its neighbours, start
// the run, show it live, stop it, and leave a run folder: the scenario used, each process' log
// and summary.json. Every child is stopped on Ctrl-C, on --duration, and dies with the launcher
// if the launcher is killed (PR_SET_PDEATHSIG).
#include <signal.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "relay/chain_budget.hpp"
#include "relay/scenario_writer.hpp"
#include "services/bus/participant.hpp"
#include "services/relay_station/model_clock.hpp"
#include "services/topics.hpp"
#include "tools/ridanet/commands.hpp"
#include "tools/ridanet/measure_view.hpp"
#include "tools/ridanet/monitor_service.hpp"
#include "tools/ridanet/monitor_terminal.hpp"
#include "tools/ridanet/process_group.hpp"
#include "tools/ridanet/scenario_options.hpp"
#include "tools/ridanet/virtual_run.hpp"

namespace ridanet::cli {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono;
using station::monotonic_ns;

struct UpOptions {
  ScenarioOptions scenario;
  std::string source = "synthetic";
  std::optional<double> rate_hz;
  std::string dds = "cyclonedds";
  std::string air = "dds";  // dds: relay processes on the bus; virtual: the in-process model
  double duration_s = 30.0;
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
  double guard_ms = 0.0;       // 0: ridanet-relay's default
  double ack_slack_ms = -1.0;  // < 0: ridanet-relay's default
  std::string monitor;         // --monitor ADDR:PORT: serve ridanet monitor's page during the run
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

bus::Vendor vendor_for(const std::string& dds, std::size_t process_index) {
  if (dds == "mixed")
    return process_index % 2 == 0 ? bus::Vendor::cyclonedds : bus::Vendor::fastdds;
  return *bus::parse_vendor(dds);
}

// Up to 24 stations, one process each (a station can be killed and restarted alone). Longer
// strings: one process per core. Measured on 2 cores (Cyclone, a participant per station, one
// air reader per station): 100 stations matched in 1.5 s at 27 % of one core in 2 processes,
// 5.0 s at 85 % in 20; 200 stations 5.7 s at ~45 % in 2, 13-22 s at ~130 % in 8. Every process
// pair adds discovery and liveliness traffic per participant, and each process's loop is one
// thread, so more processes than cores only cost.
int stations_per_process_for(std::size_t n) {
  if (n <= 24) return 1;
  const std::size_t procs = std::max<std::size_t>(2, std::thread::hardware_concurrency());
  return static_cast<int>((n + procs - 1) / procs);
}

// Why a hop does not close, in the words an engineer checks first.
std::string why_not(const relay::Scenario& s, const relay::HopBudget& h) {
  if (s.path == relay::PathModel::pipe &&
      (!h.pipe.body.propagates || !h.pipe.tool_joint.propagates))
    return fmt::format(
        "the {} bore is below the TE11 cutoff ({:.2f} GHz) at {:.3f} GHz: the field "
        "decays, {:.0f} dB over {:.1f} m",
        h.pipe.body.propagates ? "tool-joint" : "pipe-body",
        (h.pipe.body.propagates ? h.pipe.tool_joint : h.pipe.body).cutoff_hz * 1e-9,
        s.frequency_hz() * 1e-9, h.path_loss_db, h.distance_m);
  return fmt::format(
      "path loss {:.1f} dB over {:.1f} m leaves {:.1f} dBm, {:.1f} dB under the radio's "
      "sensitivity",
      h.path_loss_db, h.distance_m, h.rx_power_dbm, -h.margin_db);
}

class Monitor {
 public:
  explicit Monitor(bus::Participant& p)
      : stats_(p.reader<StationStats>(topics::kStationStats, topics::stats_qos())),
        stream_(p.reader<StreamStats>(topics::kStreamStats, topics::stats_qos())) {
    stats_.on_data([this](const StationStats& s, const bus::SampleInfo&) {
      std::lock_guard lk(mu_);
      stations_[s.station_id] = {s, monotonic_ns()};
      cv_.notify_all();
    });
    stream_.on_data([this](const StreamStats& s, const bus::SampleInfo&) {
      std::lock_guard lk(mu_);
      streams_[s.stream_id] = s;
      cv_.notify_all();
    });
  }
  // Stations whose neighbours all match, of n.
  std::size_t ready(std::size_t n) {
    std::lock_guard lk(mu_);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      auto it = stations_.find(static_cast<uint32_t>(i));
      if (it != stations_.end() &&
          it->second.first.neighbours_heard >= it->second.first.neighbours_expected)
        ++k;
    }
    return k;
  }
  // True when each of stations 0..n-1 reported after `since` (CLOCK_MONOTONIC ns).
  bool all_reported_since(std::size_t n, int64_t since) {
    std::lock_guard lk(mu_);
    for (std::size_t i = 0; i < n; ++i) {
      auto it = stations_.find(static_cast<uint32_t>(i));
      if (it == stations_.end() || it->second.second < since) return false;
    }
    return true;
  }
  bool wait(const std::function<bool()>& pred, int64_t until_mono) {
    std::unique_lock lk(mu_);
    return cv_.wait_until(lk, steady_clock::time_point(nanoseconds(until_mono)), [&] {
      lk.unlock();
      const bool r = pred();
      lk.lock();
      return r;
    });
  }
  void notify() { cv_.notify_all(); }
  std::vector<StreamStats> streams() {
    std::lock_guard lk(mu_);
    std::vector<StreamStats> v;
    for (auto& [id, s] : streams_) v.push_back(s);
    return v;
  }
  std::vector<StationView> stations() {
    std::lock_guard lk(mu_);
    std::vector<StationView> v;
    const int64_t now = monotonic_ns();
    for (auto& [id, s] : stations_)
      v.push_back({s.first, static_cast<double>(now - s.second) * 1e-9});
    return v;
  }
  std::optional<StreamStats> stream(uint32_t id) {
    std::lock_guard lk(mu_);
    auto it = streams_.find(id);
    if (it == streams_.end()) return std::nullopt;
    return it->second;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<uint32_t, std::pair<StationStats, int64_t>> stations_;
  std::map<uint32_t, StreamStats> streams_;
  bus::Reader<StationStats> stats_;
  bus::Reader<StreamStats> stream_;
};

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
                    const fs::path& dir) {
  if (o.source != "synthetic") {
    fmt::print(stderr, "ridanet up: --air virtual needs --source synthetic\n");
    throw Exit{2};
  }
  if (!o.quiet)
    fmt::print(stderr, "ridanet up: {} stations in the virtual air, {:.0f} s (model)\n", s.stations,
               o.duration_s);
  const auto r = run_virtual_air(s, {o.duration_s, o.seed, o.queue, o.fixed_routes});
  std::vector<StationView> views;
  for (const auto& st : r.stations) views.push_back({st, 0.0});
  auto j = summary_json(r.streams, views, r.model_time_s);
  j["run"] = {
      {"scenario", s.name},           {"run_dir", dir.string()}, {"air", "virtual"},
      {"stations", s.stations},       {"hops", s.stations - 1},  {"duration_s", r.model_time_s},
      {"wall_time_s", r.wall_time_s}, {"seed", o.seed},          {"fixed_routes", o.fixed_routes}};
  j["link_budget"] = link_budget_json(budget);
  write_summary(o, dir, j);
  if (!o.quiet) {
    fmt::print("{}\n", render_view(r.streams, views, r.model_time_s));
    fmt::print(stderr, "ridanet up: summary in {}\n",
               o.summary.empty() ? (dir / "summary.json").string() : o.summary);
  }
  if (!check_accounting(r.streams).ok()) throw Exit{1};
}

void run_up(UpOptions& o) {
  if (o.rate_hz) o.scenario.sample_rate_hz = o.rate_hz;
  relay::Scenario s;
  try {
    s = build_scenario(o.scenario);
  } catch (const relay::ScenarioError& e) {
    fmt::print(stderr, "ridanet up: {}\n", e.what());
    throw Exit{2};
  }
  if (o.dds != "mixed" && !bus::parse_vendor(o.dds)) {
    fmt::print(stderr, "ridanet up: --dds '{}': use cyclonedds, fastdds or mixed\n", o.dds);
    throw Exit{2};
  }
  if (std::string error; !o.monitor.empty() && !parse_listen_address(o.monitor, error)) {
    fmt::print(stderr, "ridanet up: --monitor {}\n", error);
    throw Exit{2};
  }
  const auto budget = relay::evaluate_chain(s, o.seed);
  if (!budget.connected) {
    for (const auto& h : budget.hops)
      if (!h.closes)
        fmt::print(stderr, "ridanet up: hop {} (station {} -> {}) does not close: {}\n", h.index,
                   h.index, h.index + 1, why_not(s, h));
    if (!o.force) {
      fmt::print(stderr,
                 "ridanet up: refusing a string the link budget says cannot connect "
                 "(use --force to run it anyway)\n");
      throw Exit{2};
    }
  }
  const auto n = static_cast<std::size_t>(s.stations);
  int per = o.stations_per_process;
  if (per <= 0) per = stations_per_process_for(n);

  const fs::path dir = o.run_dir.empty() ? fs::path("runs") / timestamp() : fs::path(o.run_dir);
  fs::create_directories(dir / "logs");
  const std::string scenario_file = (dir / "scenario.toml").string();
  relay::write_scenario_file(s, scenario_file);

  if (o.air == "virtual") {
    if (!o.monitor.empty()) {
      fmt::print(stderr, "ridanet up: --monitor needs --air dds (the virtual air has no bus)\n");
      throw Exit{2};
    }
    run_up_virtual(o, s, budget, dir);
    return;
  }

  // Signals go to our own thread; children unblock them before exec.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::atomic<bool> interrupted{false};

  const auto launcher_vendor =
      o.dds == "mixed" ? bus::Vendor::cyclonedds : *bus::parse_vendor(o.dds);
  auto participant = bus::Participant::create(launcher_vendor, o.domain);
  Monitor monitor(*participant);
  // ridanet monitor on the launcher's participant: the live view's nav and alert lines, and the
  // web page on --monitor ADDR:PORT, for as long as the run lasts.
  auto web = start_surface_monitor(*participant, o.monitor, monitor_config_for(s), "ridanet up");
  auto control = participant->writer<RunControl>(topics::kRunControl, topics::run_control_qos());
  const uint32_t run_id = static_cast<uint32_t>(getpid());
  RunControl rc;
  rc.run_id = run_id;
  rc.state = RunState::RUN_WAITING;
  rc.time_scale = o.time_scale;
  rc.duration_s = o.duration_s;
  control.write(rc);

  std::thread signals([&] {
    int sig = 0;
    sigwait(&set, &sig);
    interrupted = true;
    monitor.notify();
  });
  struct SignalJoin {
    std::thread& t;
    ~SignalJoin() {
      // SIGTERM is blocked and taken by sigwait in that thread: this wakes it, it kills nothing.
      pthread_kill(t.native_handle(), SIGTERM);  // NOLINT(bugprone-bad-signal-to-kill-thread)
      t.join();
    }
  } join{signals};

  ProcessGroup group;
  const std::string relay_bin = self_dir() + "/ridanet-relay";
  std::size_t proc = 0;
  for (std::size_t first = 0; first < n; first += static_cast<std::size_t>(per), ++proc) {
    const std::size_t last = std::min(n - 1, first + static_cast<std::size_t>(per) - 1);
    const std::string range =
        first == last ? std::to_string(first) : fmt::format("{}-{}", first, last);
    const auto v = vendor_for(o.dds, proc);
    ChildSpec c;
    c.name = "relay-" + range;
    c.argv = {relay_bin,
              "--scenario",
              scenario_file,
              "--stations",
              range,
              "--dds",
              std::string(bus::to_string(v)),
              "--domain",
              std::to_string(o.domain),
              "--run-id",
              std::to_string(run_id),
              "--source",
              o.source,
              "--seed",
              std::to_string(o.seed),
              "--queue",
              std::to_string(o.queue),
              "--stats-period-s",
              "0.5"};
    // The relays learn the time scale from run control at the start; they are told it here too
    // so that slack given in real time converts to model time before the run.
    c.argv.insert(c.argv.end(), {"--time-scale", fmt::format("{}", o.time_scale)});
    if (o.fixed_routes) c.argv.emplace_back("--fixed-routes");
    c.argv.insert(c.argv.end(), {"--participant", o.participant});
    if (o.guard_ms > 0) c.argv.insert(c.argv.end(), {"--guard-ms", fmt::format("{}", o.guard_ms)});
    if (o.ack_slack_ms >= 0)
      c.argv.insert(c.argv.end(), {"--ack-slack-ms", fmt::format("{}", o.ack_slack_ms)});
    c.log_path = (dir / "logs" / (c.name + ".log")).string();
    group.start(c);
  }
  const auto t_launch = steady_clock::now();
  // Who is who, for an operator (or a test) who wants to kill or restart one station.
  {
    nlohmann::json procs = nlohmann::json::array();
    for (const auto& c : group.children())
      procs.push_back(
          {{"name", c.spec.name}, {"pid", c.pid}, {"argv", c.spec.argv}, {"log", c.spec.log_path}});
    std::ofstream(dir / "processes.json")
        << nlohmann::json{{"run_id", run_id}, {"launcher_pid", getpid()}, {"processes", procs}}
               .dump(2)
        << "\n";
  }
  if (!o.quiet)
    fmt::print(stderr, "ridanet up: {} stations in {} processes ({}), run folder {}\n", n, proc,
               o.dds, dir.string());

  // Wait until every station hears all its neighbours.
  const double match_timeout =
      o.match_timeout_s > 0 ? o.match_timeout_s : 30.0 + 0.2 * static_cast<double>(n);
  const int64_t match_deadline = monotonic_ns() + static_cast<int64_t>(match_timeout * 1e9);
  std::size_t shown = SIZE_MAX;
  bool all_ready = false;
  while (!interrupted) {
    const auto k = monitor.ready(n);
    if (k != shown && !o.quiet) {
      fmt::print(stderr, "  matched {}/{} stations\n", k, n);
      shown = k;
    }
    if (k == n) {
      all_ready = true;
      break;
    }
    if (monotonic_ns() > match_deadline) break;
    const int exited = group.wait_any(milliseconds(0));
    if (exited >= 0) {
      const auto& c = group.children()[static_cast<std::size_t>(exited)];
      fmt::print(stderr, "ridanet up: {} exited during start-up (status {}); see {}\n", c.spec.name,
                 c.status, c.spec.log_path);
      throw Exit{1};
    }
    monitor.wait([&] { return interrupted || monitor.ready(n) != shown; },
                 monotonic_ns() + 200'000'000);
  }
  if (interrupted) throw Exit{130};
  if (!all_ready) {
    fmt::print(stderr, "ridanet up: only {}/{} stations matched their neighbours within {:.0f} s\n",
               monitor.ready(n), n, match_timeout);
    // Discovery among one participant per station grows with their number squared; on 2 cores
    // 400 of them did not always finish (measured: 25 s idle, 208 s, or 368/400 in 300 s).
    if (o.participant == "station" && n > 200)
      fmt::print(stderr,
                 "ridanet up: {} stations are {} DDS participants; --participant process lets the "
                 "stations of each relay process share one\n",
                 n, n);
    throw Exit{1};
  }
  const double startup_s = duration<double>(steady_clock::now() - t_launch).count();
  if (!o.quiet)
    fmt::print(stderr, "ridanet up: all matched after {:.2f} s; running {:.0f} s (model)\n",
               startup_s, o.duration_s);

  // Start: everyone shares this epoch on CLOCK_MONOTONIC.
  const int64_t epoch = monotonic_ns() + 300'000'000;
  rc.state = RunState::RUN_RUNNING;
  rc.start_time_ns = static_cast<uint64_t>(epoch);
  control.write(rc);
  const station::ModelClock clock(epoch, o.time_scale);
  const int64_t end = clock.monotonic_for(static_cast<int64_t>(o.duration_s * 1e9));
  const bool tty = isatty(STDOUT_FILENO) != 0;
  int64_t next_view = epoch + 1'000'000'000;
  while (!interrupted && monotonic_ns() < end) {
    const int exited = group.wait_any(milliseconds(0));
    if (exited >= 0) {
      const auto& c = group.children()[static_cast<std::size_t>(exited)];
      fmt::print(stderr, "ridanet up: {} exited during the run (status {}); see {}\n", c.spec.name,
                 c.status, c.spec.log_path);
    }
    if (monotonic_ns() >= next_view) {
      if (!o.quiet) {
        web->state().tick(steady_clock::now());
        const auto text = render_view(monitor.streams(), monitor.stations(),
                                      static_cast<double>(clock.now()) * 1e-9) +
                          render_monitor_lines(web->state().state_json(steady_clock::now()));
        fmt::print("{}{}\n", tty ? "\x1b[H\x1b[2J" : "", text);
        std::fflush(stdout);
      }
      next_view += 1'000'000'000;
    }
    monitor.wait([&] { return interrupted.load(); }, std::min(end, next_view));
  }
  // Stop: stations freeze at the stop and keep repeating their final numbers.
  const int64_t stop_mono = monotonic_ns();
  const int64_t stop_model = clock.model_at(stop_mono);
  rc.state = RunState::RUN_STOPPING;
  control.write(rc);
  const bool final_ok = monitor.wait(
      [&] {
        auto st = monitor.stream(1);
        return o.source != "synthetic" ||
               (st && static_cast<int64_t>(st->report_time_ns) >= stop_model);
      },
      monotonic_ns() + 5'000'000'000);
  // Every station's frozen report (sent after the stop) must be in before the summary is made.
  monitor.wait([&] { return monitor.all_reported_since(n, stop_mono); },
               monotonic_ns() + 5'000'000'000);
  auto streams = monitor.streams();
  auto stations = monitor.stations();
  group.stop_all();

  auto j = summary_json(streams, stations, static_cast<double>(stop_model) * 1e-9);
  j["run"] = {{"scenario", s.name},
              {"run_dir", dir.string()},
              {"air", "dds"},
              {"dds", o.dds},
              {"stations", n},
              {"hops", n - 1},
              {"processes", proc},
              {"time_scale", o.time_scale},
              {"fixed_routes", o.fixed_routes},
              {"duration_s", static_cast<double>(stop_model) * 1e-9},
              {"startup_to_all_matched_s", startup_s},
              {"interrupted", interrupted.load()},
              {"final_stream_report", final_ok}};
  j["link_budget"] = link_budget_json(budget);
  const std::string summary_path = o.summary.empty() ? (dir / "summary.json").string() : o.summary;
  write_summary(o, dir, j);
  if (!o.quiet) {
    fmt::print("{}\n", render_view(streams, stations, static_cast<double>(stop_model) * 1e-9));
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
  // (deploy/run.sh passes --duration 60; `bash deploy/run.sh --duration 300` wins).
  cmd->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  add_scenario_options(*cmd, o.scenario);
  cmd->add_option("--source", o.source, "BHA data: synthetic IMU stream, or none")
      ->check(CLI::IsMember({"synthetic", "none"}))
      ->capture_default_str();
  cmd->add_option("--rate-hz", o.rate_hz, "Synthetic sample rate (overrides the scenario's)");
  cmd->add_option("--dds", o.dds, "cyclonedds, fastdds, or mixed (processes alternate)")
      ->capture_default_str();
  cmd->add_option("--air", o.air,
                  "dds: relay processes on the bus; virtual: the same string in the in-process "
                  "model (no DDS, faster than real time), the reference a DDS run is judged by")
      ->check(CLI::IsMember({"dds", "virtual"}))
      ->capture_default_str();
  cmd->add_option("--duration", o.duration_s, "Run length in model seconds")->capture_default_str();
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
  cmd->add_option("--guard-ms", o.guard_ms,
                  "Real-time guard for DDS delivery before air decisions (0: relay default)");
  cmd->add_option("--ack-slack-ms", o.ack_slack_ms,
                  "Extra real time an ACK timeout waits for a late ACK (default: automatic, 5 ms "
                  "at real time, 0 slower); frames it releases are heard late by that much");
  cmd->add_flag("--force", o.force, "Run even if the link budget says the chain cannot connect");
  cmd->add_flag("--quiet", o.quiet, "No live view");
  cmd->add_option("--monitor", o.monitor,
                  "Serve ridanet monitor's page on ADDR:PORT during the run (e.g. 127.0.0.1:8080)");
  cmd->callback([] { run_up(o); });
}

}  // namespace ridanet::cli
