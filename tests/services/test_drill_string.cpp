// The virtual drill string end to end: `ridanet up` launches ridanet-relay processes over DDS
// (each test in its own network namespace). Checked: exact accounting on each vendor and mixed,
// refusal of a chain the link budget cannot close, kill -9 of a middle relay reported and routed
// around, and its restart rejoining without duplicates reaching the surface.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "services/bus/participant.hpp"
#include "services/topics.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/fresh_dir.hpp"
#include "tests/support/station_watch.hpp"

using namespace ridanet;
using namespace std::chrono_literals;
using test_support::ChildProcess;
using test_support::next_hop_is;
using test_support::StationWatch;
namespace fs = std::filesystem;

namespace {

const std::string kRidanet = std::string(RIDANET_BIN_DIR) + "/ridanet";
const std::string kScenarios = std::string(RIDANET_SOURCE_DIR) + "/deploy/scenarios";

using test_support::slurp_file;
std::string slurp(const std::string& path) {
  return slurp_file(path);
}

fs::path fresh_dir(const std::string& name) {
  return ridanet::test_support::fresh_dir("ridanet_" + name);
}

void expect_exact_accounting(const nlohmann::json& j) {
  const auto sent = j.at("sent").get<uint64_t>();
  EXPECT_EQ(sent, j.at("delivered").get<uint64_t>() + j.at("missing").get<uint64_t>() +
                      j.at("in_flight").get<uint64_t>())
      << j.dump(2);
  EXPECT_EQ(j.at("undetected_corrupted").get<uint64_t>(), 0u);
}

class FiveStations : public ::testing::TestWithParam<std::string> {};

TEST_P(FiveStations, DeliversSyntheticStreamWithExactAccounting) {
  const auto dir = fresh_dir("five_" + GetParam());
  const auto summary = (dir / "summary.json").string();
  // 5" drill pipe, a relay every 3 joints: ~70 dB margin per hop, so nothing should be lost.
  ChildProcess up({kRidanet,      "up",        "--stations",   "5",
                   "--spacing-m", "27.42",     "--pipe-id-mm", "108.6",
                   "--source",    "synthetic", "--rate-hz",    "5",
                   "--dds",       GetParam(),  "--duration",   "8",
                   "--summary",   summary,     "--run-dir",    (dir / "run").string(),
                   "--quiet"},
                  (dir / "up.log").string());
  ASSERT_TRUE(up.wait_exit(120s)) << "ridanet up did not finish";
  ASSERT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp((dir / "up.log").string());
  const auto j = nlohmann::json::parse(slurp(summary));
  expect_exact_accounting(j);
  // 8 s at 5 Hz with 2 samples per 100-octet packet: 20 packets, the last maybe in flight.
  EXPECT_GE(j.at("sent").get<uint64_t>(), 18u);
  // ~70 dB margin per hop: the radio loses nothing, so a miss means a station was starved of CPU
  // past its real-time guard (the run is real time). Allow one such miss, never more.
  EXPECT_LE(j.at("missing").get<uint64_t>(), 1u) << j.dump(2);
  EXPECT_EQ(j.at("duplicates").get<uint64_t>(), 0u);
  EXPECT_LE(j.at("in_flight").get<uint64_t>(), 2u);
  EXPECT_EQ(j.at("stations").size(), 5u);
  // Latency: 4 hops of airtime + ACK + UART per hop is tens of ms, far below a second.
  const double p50 = j.at("latency_ms").at("p50").get<double>();
  EXPECT_GT(p50, 10.0);
  EXPECT_LT(p50, 1000.0);
  std::printf("%s: sent %llu delivered %llu latency p50 %.1f ms, all matched after %.2f s\n",
              GetParam().c_str(), static_cast<unsigned long long>(j["sent"].get<uint64_t>()),
              static_cast<unsigned long long>(j["delivered"].get<uint64_t>()), p50,
              j["run"]["startup_to_all_matched_s"].get<double>());
}

INSTANTIATE_TEST_SUITE_P(Vendors, FiveStations, ::testing::Values("cyclonedds", "fastdds", "mixed"),
                         [](const auto& i) { return i.param; });

TEST(DrillString, RefusesAChainTheLinkBudgetCannotClose) {
  const auto dir = fresh_dir("refuse");
  // 3-1/2" drill pipe (ID 2.764"): below the TE11 cutoff at 2.4 GHz.
  ChildProcess up({kRidanet, "up", "--scenario", kScenarios + "/drill-pipe-3.5in.toml",
                   "--duration", "5", "--run-dir", (dir / "run").string(), "--quiet"},
                  (dir / "up.log").string());
  ASSERT_TRUE(up.wait_exit(30s));
  EXPECT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 2);
  const auto log = slurp((dir / "up.log").string());
  EXPECT_NE(log.find("hop 0 (station 0 -> 1) does not close"), std::string::npos) << log;
  EXPECT_NE(log.find("cutoff"), std::string::npos) << log;
  EXPECT_NE(log.find("--force"), std::string::npos) << log;
}

// Two relays started by hand on different firmware (the launcher passes one --firmware to all):
// each hears the other's keep-alives before the run, names the neighbour and both firmwares,
// and exits 2 without waiting for a start.
TEST(DrillString, RefusesAStringOfMixedFirmware) {
  const auto dir = fresh_dir("firmware");
  const auto scenario = (dir / "two.toml").string();
  auto lb = ChildProcess({kRidanet, "linkbudget", "--stations", "2", "--spacing-m", "9.14",
                          "--save-scenario", scenario},
                         (dir / "lb.log").string());
  ASSERT_TRUE(lb.wait_exit(30s));
  const std::string relay = std::string(RIDANET_BIN_DIR) + "/ridanet-relay";
  ChildProcess a({relay, "--scenario", scenario, "--station", "0", "--source", "none", "--firmware",
                  "digimesh"},
                 (dir / "relay-0.log").string());
  ChildProcess b({relay, "--scenario", scenario, "--station", "1", "--source", "none", "--firmware",
                  "802.15.4"},
                 (dir / "relay-1.log").string());
  ASSERT_TRUE(a.wait_exit(30s)) << slurp((dir / "relay-0.log").string());
  ASSERT_TRUE(b.wait_exit(30s)) << slurp((dir / "relay-1.log").string());
  EXPECT_TRUE(WIFEXITED(a.exit_status()) && WEXITSTATUS(a.exit_status()) == 2);
  EXPECT_TRUE(WIFEXITED(b.exit_status()) && WEXITSTATUS(b.exit_status()) == 2);
  const auto log0 = slurp((dir / "relay-0.log").string());
  EXPECT_NE(log0.find("station 0 runs firmware digimesh but its neighbour 1 runs 802.15.4"),
            std::string::npos)
      << log0;
  const auto log1 = slurp((dir / "relay-1.log").string());
  EXPECT_NE(log1.find("station 1 runs firmware 802.15.4 but its neighbour 0 runs digimesh"),
            std::string::npos)
      << log1;
}

// O-QPSK BER (IEEE 802.15.4-2006 E.4.1.8, as DESIGN.md gives it), written here independently of
// relay/oqpsk_ber.cpp, for the ACK's PER.
double oqpsk_ber(double sinr_db) {
  const double sinr = std::pow(10.0, sinr_db / 10.0);
  double sum = 0.0, binom = 1.0;  // C(16, k)
  for (int k = 1; k <= 16; ++k) {
    binom = binom * (16 - k + 1) / k;
    if (k >= 2)
      sum += ((k % 2 == 0) ? 1.0 : -1.0) * binom * std::exp(20.0 * sinr * (1.0 / k - 1.0));
  }
  return 8.0 / 15.0 / 16.0 * sum;
}

TEST(DrillString, MeasuredPerAgreesWithTheLinkBudgetWithinThreeSigma) {
  const auto dir = fresh_dir("per");
  // One hop of 5" pipe, weakened (extra_loss_db) to leave 0.06 dB of margin: PER of a ~100-octet
  // data frame a few percent.
  const auto base = (dir / "base.toml").string();
  auto lb = ChildProcess(
      {kRidanet, "linkbudget", "--stations", "2", "--spacing-m", "27.42", "--pipe-id-mm", "108.6",
       "--sample-rate-hz", "100", "--json", "--save-scenario", base},
      (dir / "lb0.json").string());
  ASSERT_TRUE(lb.wait_exit(30s));
  const auto j0 = nlohmann::json::parse(slurp((dir / "lb0.json").string()));
  const double extra = j0["hops"][0]["margin_db"].get<double>() - 0.0625;
  std::string toml = slurp(base);
  const std::string key = "extra_loss_db = 0.0";
  const auto at = toml.find(key);
  ASSERT_NE(at, std::string::npos) << toml;
  toml.replace(at, key.size(), "extra_loss_db = " + std::to_string(extra));
  const auto weak = (dir / "weak.toml").string();
  std::ofstream(weak) << toml;
  auto lb2 = ChildProcess({kRidanet, "linkbudget", "--scenario", weak, "--json"},
                          (dir / "lb1.json").string());
  ASSERT_TRUE(lb2.wait_exit(30s));
  const auto j1 = nlohmann::json::parse(slurp((dir / "lb1.json").string()));
  const auto& hop = j1["hops"][0];
  ASSERT_TRUE(hop["closes"].get<bool>());
  const double per_data = hop["per"].get<double>();
  const double per_ack = 1.0 - std::pow(1.0 - oqpsk_ber(hop["snr_db"].get<double>()), 8 * 5);
  const double predicted = 1.0 - (1.0 - per_data) * (1.0 - per_ack);
  ASSERT_GT(per_data, 0.01);
  ASSERT_LT(per_data, 0.3);

  const auto summary = (dir / "summary.json").string();
  ChildProcess up({kRidanet, "up", "--scenario", weak, "--source", "synthetic", "--duration", "20",
                   "--summary", summary, "--run-dir", (dir / "run").string(), "--quiet"},
                  (dir / "up.log").string());
  ASSERT_TRUE(up.wait_exit(120s));
  ASSERT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp((dir / "up.log").string());
  const auto j = nlohmann::json::parse(slurp(summary));
  expect_exact_accounting(j);
  nlohmann::json bha;
  for (const auto& st : j["stations"])
    if (st["station_id"] == 0) bha = st;
  ASSERT_FALSE(bha.is_null());
  // First attempts = frames not counted as retries; failed first attempts = no ACK to them.
  const double n =
      static_cast<double>(bha["frames_tx"].get<uint64_t>() - bha["retries"].get<uint64_t>());
  const double measured = bha["per_measured"].get<double>();
  const double sigma = std::sqrt(predicted * (1.0 - predicted) / n);
  std::printf(
      "one hop at %.2f dB SNR: first-attempt failure %.4f measured over %.0f frames, "
      "%.4f predicted (data PER %.4f, ACK PER %.4f), 3 sigma %.4f\n",
      hop["snr_db"].get<double>(), measured, n, predicted, per_data, per_ack, 3 * sigma);
  EXPECT_GT(n, 500.0);
  EXPECT_NEAR(measured, predicted, 3.0 * sigma);
}

class KillMiddle : public ::testing::TestWithParam<std::string> {};

TEST_P(KillMiddle, ReportedRoutedAroundAndRejoinsWithoutDuplicates) {
  const auto dir = fresh_dir("kill_" + GetParam());
  const auto run = dir / "run";
  const auto summary = (dir / "summary.json").string();
  auto observer = bus::Participant::create(bus::Vendor::cyclonedds, 0);
  StationWatch watch(*observer);
  ChildProcess up({kRidanet,       "up",         "--stations", "5",         "--spacing-m", "27.42",
                   "--pipe-id-mm", "108.6",      "--source",   "synthetic", "--rate-hz",   "5",
                   "--dds",        GetParam(),   "--duration", "40",        "--summary",   summary,
                   "--run-dir",    run.string(), "--quiet"},
                  (dir / "up.log").string());
  // Running: station 1 forwards to station 2.
  ASSERT_TRUE(watch.wait([](const auto& m) { return next_hop_is(m, 1, 2); }, 90s))
      << slurp((dir / "up.log").string());
  const auto procs = nlohmann::json::parse(slurp((run / "processes.json").string()));
  nlohmann::json victim;
  for (const auto& p : procs["processes"])
    if (p["name"] == "relay-2") victim = p;
  ASSERT_FALSE(victim.is_null());
  const pid_t pid = victim["pid"].get<pid_t>();
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const auto killed = bus::Clock::now();
  // Station 1 hears station 3 directly (54.8 m of 5" pipe closes): it must route around.
  ASSERT_TRUE(watch.wait([](const auto& m) { return next_hop_is(m, 1, 3); }, 10s))
      << "station 1 never routed around the dead station 2";
  const double reroute_s = std::chrono::duration<double>(bus::Clock::now() - killed).count();
  RecordProperty("reroute_after_kill_s", std::to_string(reroute_s));
  std::printf("%s: station 1 reported the route change %.2f s after kill -9 of station 2\n",
              GetParam().c_str(), reroute_s);
  // Issue 4: reported within 2 s (lease 1 s + one 0.5 s stats period; 0.5 s scheduling slack).
  EXPECT_LE(reroute_s, 2.5);
  // Restart it as the launcher started it; it rejoins the run in progress.
  std::vector<std::string> argv;
  for (const auto& a : victim["argv"]) argv.push_back(a.get<std::string>());
  ChildProcess again(argv, (dir / "relay-2-restarted.log").string());
  ASSERT_TRUE(watch.wait([](const auto& m) { return next_hop_is(m, 1, 2); }, 30s))
      << "station 1 never returned to station 2\n"
      << slurp((dir / "relay-2-restarted.log").string());
  ASSERT_TRUE(up.wait_exit(120s)) << "ridanet up did not finish";
  again.signal(SIGTERM);
  EXPECT_TRUE(again.wait_exit(10s));
  ASSERT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp((dir / "up.log").string());
  const auto j = nlohmann::json::parse(slurp(summary));
  expect_exact_accounting(j);
  EXPECT_EQ(j.at("duplicates").get<uint64_t>(), 0u) << j.dump(2);
  EXPECT_GT(j.at("delivered").get<uint64_t>(), j.at("sent").get<uint64_t>() / 2);
  // Its neighbours went ahead without its promise once its liveliness was lost, and say where
  // (conservative synchronisation: the window in which outcomes depended on it being dead).
  const auto& f = j.at("fidelity");
  EXPECT_GE(f.at("promise_voids").get<uint64_t>(), 2u) << f.dump(2);
  ASSERT_FALSE(f.at("void_windows").empty()) << f.dump(2);
  for (const auto& w : f.at("void_windows")) {
    EXPECT_LE(w.at("from_s").get<double>(), w.at("to_s").get<double>()) << f.dump(2);
    EXPECT_LT(w.at("to_s").get<double>(), 40.0) << f.dump(2);
  }
  EXPECT_EQ(f.at("promise_violations").get<uint64_t>(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Vendors, KillMiddle, ::testing::Values("cyclonedds", "fastdds"),
                         [](const auto& i) { return i.param; });

}  // namespace
