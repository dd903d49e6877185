// The whole system over DDS, launched as a user launches it (`ridanet up --source capsule`):
// capsule, motor, relay stations as bridges, navigator, each its own participant, each test in
// its own network namespace. Proven against the capsule's own SD-card log (`ridanet verify`,
// bit for bit), the motor's verdicts, and an offline replay of what the navigator consumed
// (`ridanet nav --format increments`). The identity sent = delivered + missing is not used as
// proof anywhere here.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "services/bus/participant.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/latest_by_key.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/fresh_dir.hpp"

using namespace ridanet;
using namespace std::chrono_literals;
using test_support::ChildProcess;
using test_support::run_ridanet;
using test_support::slurp_file;
namespace fs = std::filesystem;

namespace {

const std::string kRidanet = std::string(RIDANET_BIN_DIR) + "/ridanet";

fs::path fresh_dir(const std::string& name) {
  return ridanet::test_support::fresh_dir("ridanet_ws_" + name);
}

// A short stop: 3 radios in 5" pipe (two hops of ~70 dB margin), the navigator aligning for
// 5 s and commanding a 10 s R-IDA rotation once the stop has been static for 8 s.
std::vector<std::string> up_args(const fs::path& dir, const std::string& dds, double duration_s,
                                 std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {kRidanet,
                                "up",
                                "--stations",
                                "3",
                                "--spacing-m",
                                "27.42",
                                "--pipe-id-mm",
                                "108.6",
                                "--source",
                                "capsule",
                                "--dds",
                                dds,
                                "--duration",
                                std::to_string(duration_s),
                                "--alignment-s",
                                "5",
                                "--rida-after-s",
                                "8",
                                "--rida-duration-s",
                                "10",
                                "--run-dir",
                                (dir / "run").string(),
                                "--summary",
                                (dir / "summary.json").string(),
                                "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

nlohmann::json finish(ChildProcess& up, const fs::path& dir) {
  EXPECT_TRUE(up.wait_exit(240s)) << "ridanet up did not finish";
  EXPECT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp_file((dir / "up.log").string());
  return nlohmann::json::parse(slurp_file((dir / "summary.json").string()));
}

// Nothing the capsule logged is missing at the surface, but possibly the sample measured at the
// run's last instant: the BHA puts a sample into the radio no earlier than its own time
// (services/relay_station/timed_packets.hpp), so that one is still in flight when the stations
// stop. Any other gap, or more than that one, fails.
void expect_nothing_missing_but_the_last(const nlohmann::json& v) {
  const auto missing = v.at("missing").get<uint64_t>();
  EXPECT_LE(missing, 1u) << v.dump(2);
  if (missing == 1) {
    EXPECT_EQ(v.at("missing_ranges").at(0).at("first").get<uint64_t>(),
              v.at("capsule_last_sequence").get<uint64_t>())
        << v.dump(2);
  }
}

nlohmann::json verify(const fs::path& run) {
  const auto r = run_ridanet("verify " + run.string() + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  return nlohmann::json::parse(r.out);
}

nlohmann::json process(const fs::path& run, const std::string& name) {
  const auto procs = nlohmann::json::parse(slurp_file((run / "processes.json").string()));
  for (const auto& p : procs["processes"])
    if (p["name"] == name) return p;
  return nullptr;
}

std::vector<std::string> argv_of(const nlohmann::json& p) {
  std::vector<std::string> argv;
  for (const auto& a : p["argv"]) argv.push_back(a.get<std::string>());
  return argv;
}

// Samples delivered at the surface, watched from the test's own participant.
class Delivered {
 public:
  explicit Delivered(bus::Participant& p) {
    bus::Reader<DeliveredImu>::Handlers h;
    h.on_data = [this](const DeliveredImu& d, const bus::SampleInfo&) { last_.put(d); };
    reader_ = kit::open_reader(p, topics::surface_imu, std::move(h));
  }
  // True once a sample with at least this sequence number was delivered.
  bool wait_sequence(uint32_t seq, std::chrono::seconds timeout) {
    return last_.wait_until(
        [&] {
          auto d = last_.get(1);
          return d && d->sample.sequence_number >= seq;
        },
        std::chrono::steady_clock::now() + timeout);
  }

 private:
  kit::LatestByKey<DeliveredImu> last_{[](const DeliveredImu& d) { return d.capsule_id; }};
  bus::Reader<DeliveredImu> reader_;
};

class WholeSystem : public ::testing::TestWithParam<std::string> {};

// Every sample the surface delivered is the capsule's, bit for bit; the navigator found the
// stop and commanded R-IDA, the motor accepted it (signed), and the offline replay of the
// navigator's input gives its final azimuth to 0.01°.
TEST_P(WholeSystem, DeliversTheCapsulesSamplesAndNavigatesLikeTheOfflineReplay) {
  const auto dir = fresh_dir("e2e_" + GetParam());
  ChildProcess up(up_args(dir, GetParam(), 30), (dir / "up.log").string());
  const auto j = finish(up, dir);
  const auto run = dir / "run";
  const auto v = verify(run);
  EXPECT_EQ(v.at("mismatched").get<uint64_t>(), 0u) << v.dump(2);
  // 30 s at 5 Hz: ~150 output samples; the last may still be on its way at the stop.
  EXPECT_GE(v.at("capsule_samples").get<uint64_t>(), 140u) << v.dump(2);
  EXPECT_GE(v.at("matched").get<uint64_t>(), v.at("capsule_samples").get<uint64_t>() - 3)
      << v.dump(2);
  EXPECT_EQ(v.at("duplicates").get<uint64_t>(), 0u);
  EXPECT_EQ(j.at("verify").at("mismatched").get<uint64_t>(), 0u);
  // The navigator: one stop, one signed R-IDA command, accepted.
  const auto& nav = j.at("nav");
  EXPECT_GE(nav.at("stops").get<int>(), 1) << nav.dump(2);
  EXPECT_GT(nav.at("nav_state_samples").get<uint64_t>(), 100u);
  EXPECT_EQ(j.at("motor").at("accepted").get<uint64_t>(), 1u) << j.at("motor").dump(2);
  EXPECT_EQ(j.at("motor").at("rejected_auth").get<uint64_t>(), 0u);
  ASSERT_FALSE(nav.at("final_azimuth_error_deg").is_null()) << nav.dump(2);
  // Its sigma is honest against the simulated truth (the capsule draws a calibrated
  // magnetometer's residuals; with 2 uT of uncalibrated hard iron the error was 5.8 sigma).
  EXPECT_LE(std::abs(nav.at("final_azimuth_error_deg").get<double>()),
            3.0 * nav.at("final_azimuth_sigma_deg").get<double>())
      << nav.dump(2);
  // Offline: the same samples through `ridanet nav` give the same azimuth.
  const auto offline = run_ridanet("nav " + (run / "navigator-input.csv").string() +
                                   " --format increments --json --alignment-s 5 "
                                   "--rida-request-after-s 8 --rida-duration-s 10");
  ASSERT_EQ(offline.exit_code, 0) << offline.err;
  const auto o = nlohmann::json::parse(offline.out);
  const auto navigator = nlohmann::json::parse(slurp_file((run / "navigator.json").string()));
  EXPECT_NEAR(o.at("final").at("azimuth_deg").get<double>(),
              navigator.at("final_azimuth_deg").get<double>(), 0.01);
  std::printf("%s: %llu samples matched, azimuth %.3f ± %.3f° (error %.3f°), stops %d\n",
              GetParam().c_str(), static_cast<unsigned long long>(v["matched"].get<uint64_t>()),
              nav["final_azimuth_deg"].get<double>(), nav["final_azimuth_sigma_deg"].get<double>(),
              nav["final_azimuth_error_deg"].get<double>(), nav["stops"].get<int>());
}

INSTANTIATE_TEST_SUITE_P(Vendors, WholeSystem, ::testing::Values("cyclonedds", "fastdds", "mixed"),
                         [](const auto& i) { return i.param; });

// Forged, replayed, tampered and out-of-range commands into a running string: each rejected
// for its reason, counted, and none moves the motor; a valid one is confirmed.
class WholeSystemCommands : public ::testing::TestWithParam<std::string> {};

TEST_P(WholeSystemCommands, OnlyTheValidCommandIsAccepted) {
  const auto dir = fresh_dir("commands_" + GetParam());
  ChildProcess up(up_args(dir, GetParam(), 45, {"--no-rotation"}), (dir / "up.log").string());
  const auto run = dir / "run";
  auto observer = bus::Participant::create(bus::Vendor::cyclonedds, 0);
  Delivered delivered(*observer);
  ASSERT_TRUE(delivered.wait_sequence(5, 90s)) << slurp_file((dir / "up.log").string());
  // The command tool joins on one vendor; in a mixed string it meets the surface's.
  const std::string vendor = GetParam() == "fastdds" ? "fastdds" : "cyclonedds";
  const std::string base =
      "command " + run.string() + " rida --duration-s 2 --timeout-s 15 --dds " + vendor;
  const auto ok = run_ridanet(base + " --command-id 1000");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const auto replay = run_ridanet(base + " --command-id 1000");
  EXPECT_EQ(replay.exit_code, 1);
  EXPECT_NE(replay.err.find("replay"), std::string::npos) << replay.err;
  // A key the run never issued.
  const auto other_key = (dir / "other.key").string();
  {
    std::ofstream k(other_key);
    k << std::string(64, 'a') << "\n";
  }
  fs::permissions(other_key, fs::perms::owner_read | fs::perms::owner_write);
  const auto forged = run_ridanet(base + " --command-id 2000 --key " + other_key);
  EXPECT_EQ(forged.exit_code, 1);
  EXPECT_NE(forged.err.find("authentication"), std::string::npos) << forged.err;
  const auto tampered = run_ridanet(base + " --command-id 3000 --tamper-after-signing");
  EXPECT_EQ(tampered.exit_code, 1);
  EXPECT_NE(tampered.err.find("authentication"), std::string::npos) << tampered.err;
  const auto range = run_ridanet(base + " --command-id 4000 --rate-dps 5000");
  EXPECT_EQ(range.exit_code, 1);
  EXPECT_NE(range.err.find("range"), std::string::npos) << range.err;
  const auto j = finish(up, dir);
  const auto& m = j.at("motor");
  EXPECT_EQ(m.at("accepted").get<uint64_t>(), 1u) << m.dump(2);
  EXPECT_EQ(m.at("rejected_replay").get<uint64_t>(), 1u) << m.dump(2);
  EXPECT_EQ(m.at("rejected_auth").get<uint64_t>(), 2u) << m.dump(2);
  EXPECT_EQ(m.at("rejected_range").get<uint64_t>(), 1u) << m.dump(2);
  EXPECT_EQ(verify(run).at("mismatched").get<uint64_t>(), 0u);
}

// kill -9 of the capsule mid-run, then a restart: its log is reopened (a torn record cut), its
// sequence continues, and at the end verify accounts for every logged sample: none missing
// once backfill has run, none mismatched.
class WholeSystemFaults : public ::testing::TestWithParam<std::string> {};

TEST_P(WholeSystemFaults, CapsuleKilledAndRestartedLosesNothingLogged) {
  const auto dir = fresh_dir("capsule_kill_" + GetParam());
  ChildProcess up(up_args(dir, GetParam(), 45, {"--no-rotation"}), (dir / "up.log").string());
  const auto run = dir / "run";
  auto observer = bus::Participant::create(bus::Vendor::cyclonedds, 0);
  Delivered delivered(*observer);
  ASSERT_TRUE(delivered.wait_sequence(20, 90s)) << slurp_file((dir / "up.log").string());
  const auto capsule = process(run, "capsule");
  ASSERT_FALSE(capsule.is_null());
  ASSERT_EQ(::kill(capsule["pid"].get<pid_t>(), SIGKILL), 0);
  ChildProcess again(argv_of(capsule), (dir / "capsule-restarted.log").string());
  ASSERT_TRUE(delivered.wait_sequence(60, 60s))
      << slurp_file((dir / "capsule-restarted.log").string());
  const auto j = finish(up, dir);
  EXPECT_TRUE(again.wait_exit(10s)) << "the restarted capsule did not end with the run";
  const auto v = verify(run);
  EXPECT_EQ(v.at("mismatched").get<uint64_t>(), 0u) << v.dump(2);
  expect_nothing_missing_but_the_last(v);
  EXPECT_EQ(v.at("duplicates").get<uint64_t>(), 0u) << v.dump(2);
  EXPECT_GE(v.at("capsule_samples").get<uint64_t>(), 150u) << v.dump(2);
}

// A relay killed mid-stop: until DDS liveliness names it dead and the BHA routes around it, the
// BHA's frames to it go unanswered and are dropped (retries exhausted); the surface asks for the
// gaps and the capsule re-sends them from its log. At the end nothing logged is missing, and
// some came by backfill.
TEST_P(WholeSystemFaults, RelayKilledMidStopIsRecoveredByBackfill) {
  const auto dir = fresh_dir("relay_kill_" + GetParam());
  ChildProcess up(up_args(dir, GetParam(), 60), (dir / "up.log").string());
  const auto run = dir / "run";
  auto observer = bus::Participant::create(bus::Vendor::cyclonedds, 0);
  Delivered delivered(*observer);
  ASSERT_TRUE(delivered.wait_sequence(40, 90s)) << slurp_file((dir / "up.log").string());
  const auto relay = process(run, "relay-1");
  ASSERT_FALSE(relay.is_null());
  ASSERT_EQ(::kill(relay["pid"].get<pid_t>(), SIGKILL), 0);
  // Down until the BHA has dropped packets it could not hand on (its retries exhausted or its
  // queue full): those samples exist only in the capsule's log now.
  kit::LatestByKey<StationStats> stations([](const StationStats& s) { return s.station_id; });
  bus::Reader<StationStats>::Handlers hs;
  hs.on_data = [&](const StationStats& s, const bus::SampleInfo&) { stations.put(s); };
  auto stats_in = kit::open_reader(*observer, topics::station_stats, std::move(hs));
  ASSERT_TRUE(stations.wait_until(
      [&] {
        const auto b = stations.get(0);
        return b && b->drops_queue_full + b->drops_retry_exhausted >= 1;
      },
      std::chrono::steady_clock::now() + 60s))
      << "the BHA never dropped a packet while its only next hop was dead";
  ChildProcess again(argv_of(relay), (dir / "relay-restarted.log").string());
  const auto j = finish(up, dir);
  again.signal(SIGTERM);
  EXPECT_TRUE(again.wait_exit(10s));
  const auto v = verify(run);
  EXPECT_EQ(v.at("mismatched").get<uint64_t>(), 0u) << v.dump(2);
  EXPECT_GT(v.at("backfilled").get<uint64_t>(), 0u) << v.dump(2);
  expect_nothing_missing_but_the_last(v);
  EXPECT_EQ(j.at("verify").at("mismatched").get<uint64_t>(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Vendors, WholeSystemCommands,
                         ::testing::Values("cyclonedds", "fastdds", "mixed"),
                         [](const auto& i) { return i.param; });
INSTANTIATE_TEST_SUITE_P(Vendors, WholeSystemFaults,
                         ::testing::Values("cyclonedds", "fastdds", "mixed"),
                         [](const auto& i) { return i.param; });

}  // namespace
