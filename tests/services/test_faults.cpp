// Faults in a running whole system (`ridanet up --source capsule`), CI-sized (issue 14 part 4;
// the long campaign is deploy/bench/faults.sh, BENCHMARKS.md section 10). Each case in its own
// network namespace. Proven against the capsule's own SD-card log (`ridanet verify`: nothing
// the capsule logged is missing at the surface, nothing arrives twice, every delivered sample
// is the logged one bit for bit) and the run's promise ledger (no neighbour's promise broken).
//   - a relay frozen (SIGSTOP) for longer than its liveliness lease, then thawed (SIGCONT): its
//     neighbours route around it and back, and the packets it held while frozen are not lost;
//   - a short kill/restart storm: a random middle relay killed -9 every 2 s (4 times) and
//     started again at once with the launcher's command line.
#include <gtest/gtest.h>
#include <signal.h>

#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>

#include "services/bus/participant.hpp"
#include "services/kit/endpoints.hpp"
#include "services/topics.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/fresh_dir.hpp"
#include "tests/support/station_watch.hpp"

using namespace ridanet;
using namespace std::chrono_literals;
using test_support::ChildProcess;
using test_support::next_hop_is;
using test_support::run_ridanet;
using test_support::slurp_file;
namespace fs = std::filesystem;

namespace {

const std::string kRidanet = std::string(RIDANET_BIN_DIR) + "/ridanet";

fs::path fresh_dir(const std::string& name) {
  return ridanet::test_support::fresh_dir("ridanet_faults_" + name);
}

// 5 radios in 5" pipe, a relay every 3 joints (27.42 m): 54.8 m still closes, so station 1 can
// reach station 3 past a dead station 2 (as in test_drill_string.cpp). No R-IDA rotation: the
// faults, not the navigator, are under test, and the capsule then costs least CPU.
std::vector<std::string> up_args(const fs::path& dir, double duration_s) {
  return {kRidanet,
          "up",
          "--stations",
          "5",
          "--spacing-m",
          "27.42",
          "--pipe-id-mm",
          "108.6",
          "--source",
          "capsule",
          "--dds",
          "cyclonedds",
          "--duration",
          std::to_string(duration_s),
          "--no-rotation",
          "--run-dir",
          (dir / "run").string(),
          "--summary",
          (dir / "summary.json").string(),
          "--quiet"};
}

nlohmann::json processes(const fs::path& run) {
  const auto all = nlohmann::json::parse(slurp_file((run / "processes.json").string()));
  nlohmann::json by_name;
  for (const auto& p : all.at("processes")) by_name[p.at("name").get<std::string>()] = p;
  return by_name;
}

std::vector<std::string> argv_of(const nlohmann::json& p) {
  std::vector<std::string> argv;
  for (const auto& a : p["argv"]) argv.push_back(a.get<std::string>());
  return argv;
}

// Latest StationStats per station and the highest sample sequence delivered at the surface.
class Watch {
 public:
  explicit Watch(bus::Participant& p)
      : stats_(p.reader<StationStats>(topics::kStationStats, topics::stats_qos())) {
    stats_.on_data([this](const StationStats& s, const bus::SampleInfo&) {
      std::lock_guard lk(mu_);
      latest_[s.station_id] = s;
      cv_.notify_all();
    });
    bus::Reader<DeliveredImu>::Handlers h;
    h.on_data = [this](const DeliveredImu& d, const bus::SampleInfo&) {
      std::lock_guard lk(mu_);
      if (!d.backfilled) last_seq_ = std::max<int64_t>(last_seq_, d.sample.sequence_number);
      cv_.notify_all();
    };
    imu_ = kit::open_reader(p, topics::surface_imu, std::move(h));
  }
  bool wait(const std::function<bool(const std::map<uint32_t, StationStats>&, int64_t)>& pred,
            std::chrono::steady_clock::time_point until) {
    std::unique_lock lk(mu_);
    return cv_.wait_until(lk, until, [&] { return pred(latest_, last_seq_); });
  }
  int64_t last_sequence() {
    std::lock_guard lk(mu_);
    return last_seq_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<uint32_t, StationStats> latest_;
  int64_t last_seq_ = -1;
  bus::Reader<StationStats> stats_;
  bus::Reader<DeliveredImu> imu_;
};

// Nothing the capsule logged is unaccounted for at the surface, nothing came twice, every
// delivered sample is the logged one; no promise of any station was broken.
void expect_nothing_lost_or_doubled(const fs::path& dir, ChildProcess& up, uint64_t min_samples) {
  ASSERT_TRUE(up.wait_exit(120s)) << "ridanet up did not finish";
  EXPECT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp_file((dir / "up.log").string());
  const auto r = run_ridanet("verify " + (dir / "run").string() + " --json");
  ASSERT_FALSE(r.out.empty()) << r.err;
  const auto v = nlohmann::json::parse(r.out);
  EXPECT_EQ(v.at("mismatched").get<uint64_t>(), 0u) << v.dump(2);
  // Unaccounted: a logged sample the surface never got. The last two (0.4 s at 5 Hz, above the
  // string's 80 ms latency) may still have been on their way at the stop.
  const auto last = v.at("capsule_samples").get<uint64_t>() - 1;
  for (const auto& range : v.at("missing_ranges"))
    EXPECT_GE(range.at("first").get<uint64_t>() + 1, last) << "unaccounted:\n" << v.dump(2);
  EXPECT_EQ(v.at("duplicates").get<uint64_t>(), 0u) << v.dump(2);
  EXPECT_EQ(v.at("not_in_capsule").get<uint64_t>(), 0u) << v.dump(2);
  EXPECT_GE(v.at("capsule_samples").get<uint64_t>(), min_samples) << v.dump(2);
  const auto j = nlohmann::json::parse(slurp_file((dir / "summary.json").string()));
  // And the air stayed causal: no station broke a promise, and none heard a frame at a model
  // time it had already decided (a frozen relay's frames, sent while its neighbours counted it
  // gone, are not heard: relay/conservative_station.hpp, on_frame).
  EXPECT_EQ(j.at("fidelity").at("promise_violations").get<uint64_t>(), 0u)
      << j.at("fidelity").dump(2);
  EXPECT_EQ(j.at("fidelity").at("frames_late").get<uint64_t>(), 0u) << j.at("fidelity").dump(2);
  std::printf("verify: capsule %llu matched %llu missing %llu duplicates %llu backfilled %llu\n",
              static_cast<unsigned long long>(v["capsule_samples"].get<uint64_t>()),
              static_cast<unsigned long long>(v["matched"].get<uint64_t>()),
              static_cast<unsigned long long>(v["missing"].get<uint64_t>()),
              static_cast<unsigned long long>(v["duplicates"].get<uint64_t>()),
              static_cast<unsigned long long>(v["backfilled"].get<uint64_t>()));
}

TEST(Faults, RelayFrozenPastItsLeaseIsRoutedAroundAndLosesNothing) {
  const auto dir = fresh_dir("freeze");
  const auto run = dir / "run";
  auto observer = bus::Participant::create(bus::Vendor::cyclonedds, 0);
  Watch watch(*observer);
  ChildProcess up(up_args(dir, 22), (dir / "up.log").string());
  const auto start_deadline = std::chrono::steady_clock::now() + 60s;
  ASSERT_TRUE(watch.wait(
      [](const auto& m, int64_t seq) { return next_hop_is(m, 1, 2) && seq >= 5; }, start_deadline))
      << slurp_file((dir / "up.log").string());
  const pid_t pid = processes(run)["relay-2"]["pid"].get<pid_t>();
  ASSERT_EQ(::kill(pid, SIGSTOP), 0);
  const auto frozen = std::chrono::steady_clock::now();
  // Frozen, not dead: its sockets stay open, only its liveliness lapses (1 s lease).
  const bool rerouted =
      watch.wait([](const auto& m, int64_t) { return next_hop_is(m, 1, 3); }, frozen + 10s);
  const double reroute_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - frozen).count();
  // Stay frozen until the bypass has carried 10 more samples (2 s at 5 Hz): well past the lease.
  const int64_t seq = watch.last_sequence();
  const bool carried = watch.wait([&](const auto&, int64_t s) { return s >= seq + 10; },
                                  std::chrono::steady_clock::now() + 10s);
  ASSERT_EQ(::kill(pid, SIGCONT), 0);
  const auto thawed = std::chrono::steady_clock::now();
  EXPECT_TRUE(rerouted) << "station 1 never routed around the frozen station 2";
  EXPECT_TRUE(carried) << "the bypass carried nothing while station 2 was frozen";
  RecordProperty("reroute_after_sigstop_s", std::to_string(reroute_s));
  // Issue 4's figure for a dead relay: reported within 2 s (lease 1 s + a 0.5 s stats period).
  EXPECT_LE(reroute_s, 2.5);
  const bool back =
      watch.wait([](const auto& m, int64_t) { return next_hop_is(m, 1, 2); }, thawed + 10s);
  const double back_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - thawed).count();
  EXPECT_TRUE(back) << "station 1 never returned to the thawed station 2";
  std::printf("frozen %.2f s: rerouted after %.2f s, back on station 2 %.2f s after SIGCONT\n",
              std::chrono::duration<double>(thawed - frozen).count(), reroute_s, back_s);
  expect_nothing_lost_or_doubled(dir, up, 100);
  // Thawed, it did not hear what its neighbours decided while they counted it gone (a void
  // cuts the link both ways, docs/station.md), and the summary says so.
  const auto f = nlohmann::json::parse(slurp_file((dir / "summary.json").string())).at("fidelity");
  EXPECT_GT(f.at("frames_deaf").get<uint64_t>(), 0u) << f.dump(2);
  std::printf(
      "fidelity: %llu voids, %llu frames not heard in a void, %llu deaf, %llu ACKs "
      "assumed\n",
      static_cast<unsigned long long>(f.at("promise_voids").get<uint64_t>()),
      static_cast<unsigned long long>(f.at("frames_in_void").get<uint64_t>()),
      static_cast<unsigned long long>(f.at("frames_deaf").get<uint64_t>()),
      static_cast<unsigned long long>(f.at("acks_assumed").get<uint64_t>()));
}

TEST(Faults, KillRestartStormOfRandomRelaysLosesNothing) {
  const auto dir = fresh_dir("storm");
  const auto run = dir / "run";
  auto observer = bus::Participant::create(bus::Vendor::cyclonedds, 0);
  Watch watch(*observer);
  // 24 s: the last kill at about 8 s; a gap is asked for once 5 s old (2 s checks), and a
  // request lost on the downlink is asked again after the measured round trip's timeout, 1-2 s
  // (relay/backfill_asker.hpp): answered before the end. (With the fixed 15 s re-ask of
  // before, a 24 s storm once ended with a gap whose request had been lost.)
  ChildProcess up(up_args(dir, 24), (dir / "up.log").string());
  ASSERT_TRUE(
      watch.wait([](const auto& m, int64_t seq) { return next_hop_is(m, 1, 2) && seq >= 5; },
                 std::chrono::steady_clock::now() + 60s))
      << slurp_file((dir / "up.log").string());
  const auto procs = processes(run);
  std::map<int, pid_t> pid_of;
  for (int k : {1, 2, 3}) pid_of[k] = procs["relay-" + std::to_string(k)]["pid"].get<pid_t>();
  std::vector<std::unique_ptr<ChildProcess>> restarted;
  std::mt19937 rng(14);  // the number: a fixed, arbitrary sequence of victims
  std::uniform_int_distribution<int> pick(1, 3);
  std::string victims;
  for (int i = 0; i < 4; ++i) {
    const int v = pick(rng);
    const auto at = std::chrono::steady_clock::now();
    ASSERT_EQ(::kill(pid_of[v], SIGKILL), 0) << "relay-" << v;
    const std::string name = "relay-" + std::to_string(v);
    restarted.push_back(std::make_unique<ChildProcess>(
        argv_of(procs[name]), (dir / (name + ".restart-" + std::to_string(i) + ".log")).string()));
    pid_of[v] = restarted.back()->pid();
    victims += " " + std::to_string(v);
    // The storm's period: the next kill 2 s after this one, whatever the string does meanwhile
    // (the fault's schedule, not a wait for the string; nothing becomes true at its end).
    watch.wait([](const auto&, int64_t) { return false; }, at + 2s);
  }
  std::printf("storm: killed and restarted relays%s, 2 s apart\n", victims.c_str());
  expect_nothing_lost_or_doubled(dir, up, 100);
  for (auto& c : restarted) {
    if (!c->wait_exit(15s)) {
      ADD_FAILURE() << "a restarted relay did not end with the run";
      c->signal(SIGTERM);
      c->wait_exit(10s);
    }
  }
}

}  // namespace
