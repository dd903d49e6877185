// The DDS string against the in-process virtual air (`ridanet up --air virtual`: every frame
// known the instant it is sent, a second implementation with no promises), same scenario, same
// seed: with conservative synchronisation the DDS run is not another sample of the model's
// distribution but the same run, counter for counter. One ridanet-relay per station, in this
// test's own network namespace, at --pace max (as fast as the promises allow) and at --pace
// real, on cyclonedds, fastdds and a mixed string; with the 802.15.4 firmware (MCU relays) and
// the DigiMesh one (module routing, network ACKs); and `ridanet throughput --dds` against
// `ridanet throughput` in the virtual air.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "tests/support/child_process.hpp"
#include "tests/support/cli_run.hpp"

using namespace std::chrono_literals;
using ridanet::test_support::ChildProcess;
using ridanet::test_support::run_ridanet;
using ridanet::test_support::slurp_file;
namespace fs = std::filesystem;

namespace {

const std::string kRidanet = std::string(RIDANET_BIN_DIR) + "/ridanet";

struct Case {
  std::string name;
  std::vector<std::string> args;  // the string and its load
};

nlohmann::json virtual_run(const Case& c, const fs::path& dir) {
  std::string args = "up --air virtual --quiet";
  for (const auto& a : c.args) args += " " + a;
  const auto summary = (dir / "virtual.json").string();
  args += " --summary " + summary + " --run-dir " + (dir / "vrun").string();
  const auto r = run_ridanet(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(slurp_file(summary));
}

// `step_ms` (pace real): the relays' --pace-step-ms, or their default when negative.
nlohmann::json dds_run(const Case& c, const std::string& dds, const std::string& pace,
                       const fs::path& dir, double step_ms = -1.0) {
  std::vector<std::string> argv = {kRidanet, "up"};
  for (const auto& a : c.args) argv.push_back(a);
  const std::string label = pace + (step_ms >= 0.0 ? fmt::format("-step{}", step_ms) : "");
  const auto summary = (dir / ("dds-" + label + ".json")).string();
  for (const std::string& a :
       {std::string("--dds"), dds, std::string("--pace"), pace, std::string("--summary"), summary,
        std::string("--run-dir"), (dir / ("run-" + label)).string(), std::string("--quiet")})
    argv.push_back(a);
  if (step_ms >= 0.0) {
    argv.emplace_back("--pace-step-ms");
    argv.push_back(fmt::format("{}", step_ms));
  }
  const auto log = (dir / ("up-" + label + ".log")).string();
  ChildProcess up(argv, log);
  EXPECT_TRUE(up.wait_exit(240s)) << slurp_file(log);
  EXPECT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0) << slurp_file(log);
  return nlohmann::json::parse(slurp_file(summary));
}

uint64_t total(const nlohmann::json& j, const char* key) {
  uint64_t n = 0;
  for (const auto& s : j.at("stations")) n += s.at(key).get<uint64_t>();
  return n;
}

void expect_same_run(const nlohmann::json& v, const nlohmann::json& d, const std::string& what) {
  for (const char* k : {"sent", "delivered", "missing", "in_flight", "corrupted_detected"})
    EXPECT_EQ(d.at(k).get<uint64_t>(), v.at(k).get<uint64_t>()) << what << ": " << k;
  EXPECT_DOUBLE_EQ(d.at("goodput_bps").get<double>(), v.at("goodput_bps").get<double>()) << what;
  EXPECT_DOUBLE_EQ(d.at("latency_ms").at("p50").get<double>(),
                   v.at("latency_ms").at("p50").get<double>())
      << what;
  EXPECT_DOUBLE_EQ(d.at("latency_ms").at("p99").get<double>(),
                   v.at("latency_ms").at("p99").get<double>())
      << what;
  const auto& vs = v.at("stations");
  const auto& ds = d.at("stations");
  ASSERT_EQ(ds.size(), vs.size()) << what;
  for (std::size_t i = 0; i < vs.size(); ++i)
    for (const char* k : {"frames_tx", "frames_rx_ok", "frames_rx_fcs_error", "retries",
                          "cca_failures", "drops_queue_full", "forwarded"})
      EXPECT_EQ(ds[i].at(k).get<uint64_t>(), vs[i].at(k).get<uint64_t>())
          << what << ": station " << i << " " << k;
  const auto& f = d.at("fidelity");
  EXPECT_EQ(f.at("frames_late").get<uint64_t>(), 0u) << what;
  EXPECT_EQ(f.at("promise_violations").get<uint64_t>(), 0u) << what;
  EXPECT_TRUE(d.at("run").at("finished").get<bool>()) << what;
  std::printf(
      "%s: sent %llu delivered %llu retries %llu goodput %.1f kb/s; %llu frames, %llu "
      "promise messages (%.2f per frame), max lag %.3f s\n",
      what.c_str(), static_cast<unsigned long long>(d.at("sent").get<uint64_t>()),
      static_cast<unsigned long long>(d.at("delivered").get<uint64_t>()),
      static_cast<unsigned long long>(total(d, "retries")), d.at("goodput_bps").get<double>() / 1e3,
      static_cast<unsigned long long>(f.at("air_frames_sent").get<uint64_t>()),
      static_cast<unsigned long long>(f.at("promises_sent").get<uint64_t>()),
      f.at("promises_per_frame").get<double>(), d.at("run").at("max_lag_s").get<double>());
}

class DdsEqualsVirtualAir : public ::testing::TestWithParam<std::string> {};

// Five stations 15 m apart in 5" pipe (the last hops close to the sensitivity: FCS errors and
// retries) under a source far above what the chain carries (queue-full drops): the chaotic case,
// where one frame decided without another changes every draw after it.
TEST_P(DdsEqualsVirtualAir, MarginalSaturatedStringAtPaceMaxAndReal) {
  const Case c{"marginal",
               {"--stations", "5", "--spacing-m", "15", "--source", "synthetic", "--rate-hz", "400",
                "--duration", "3", "--seed", "3"}};
  const fs::path dir = fs::path(::testing::TempDir()) / ("ridanet_equal_" + GetParam());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto v = virtual_run(c, dir);
  // The case must be the hard one, or equality would prove little.
  ASSERT_GT(total(v, "retries"), 10u);
  ASSERT_GT(total(v, "frames_rx_fcs_error"), 5u);
  ASSERT_GT(total(v, "drops_queue_full"), 10u);
  expect_same_run(v, dds_run(c, GetParam(), "max", dir), GetParam() + " pace max");
  expect_same_run(v, dds_run(c, GetParam(), "real", dir), GetParam() + " pace real");
  // The default paces in 100 ms steps (docs/station.md, "Pace real in steps"); the continuous
  // pace must give the same run.
  expect_same_run(v, dds_run(c, GetParam(), "real", dir, 0.0),
                  GetParam() + " pace real, continuous");
}

INSTANTIATE_TEST_SUITE_P(Vendors, DdsEqualsVirtualAir,
                         ::testing::Values("cyclonedds", "fastdds", "mixed"),
                         [](const auto& i) { return i.param; });

class DigiMeshDdsEqualsVirtualAir : public ::testing::TestWithParam<std::string> {};

// A saturated string under the DigiMesh firmware: relays route in the module (no MCU, no
// UART), every packet waits for its network ACK from the surface, and the BHA's queue
// overflows behind its one network transaction at a time. DigiMesh routes hop by hop to the
// nearest station, so the hops are made marginal (every link weakened to 0.3 dB over the
// sensitivity at 15 m: MAC retries, FCS errors; the 30 m links no longer close). Pace max
// only (the paced case is the 802.15.4 one's above).
TEST_P(DigiMeshDdsEqualsVirtualAir, MarginalSaturatedStringAtPaceMax) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("ridanet_equal_dm_" + GetParam());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto base = (dir / "base.toml").string();
  const auto lb =
      run_ridanet("linkbudget --stations 5 --spacing-m 15 --json --save-scenario " + base);
  ASSERT_EQ(lb.exit_code, 0) << lb.err;
  const double margin_db = nlohmann::json::parse(lb.out)["hops"][0]["margin_db"].get<double>();
  std::string toml = slurp_file(base);
  const std::string key = "extra_loss_db = 0.0";
  const auto at = toml.find(key);
  ASSERT_NE(at, std::string::npos) << toml;
  toml.replace(at, key.size(), "extra_loss_db = " + std::to_string(margin_db - 0.3));
  const auto weak = (dir / "weak.toml").string();
  std::ofstream(weak) << toml;
  const Case c{"digimesh",
               {"--scenario", weak, "--source", "synthetic", "--rate-hz", "400", "--duration", "2",
                "--seed", "3", "--firmware", "digimesh"}};
  const auto v = virtual_run(c, dir);
  ASSERT_EQ(v.at("run").at("firmware"), "digimesh");
  ASSERT_GT(total(v, "retries"), 10u);
  ASSERT_GT(total(v, "frames_rx_fcs_error"), 5u);
  ASSERT_GT(total(v, "drops_queue_full"), 10u);
  expect_same_run(v, dds_run(c, GetParam(), "max", dir), GetParam() + " digimesh pace max");
}

INSTANTIATE_TEST_SUITE_P(Vendors, DigiMeshDdsEqualsVirtualAir,
                         ::testing::Values("cyclonedds", "fastdds", "mixed"),
                         [](const auto& i) { return i.param; });

nlohmann::json throughput(const std::string& args) {
  const auto r = run_ridanet("throughput " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

// `ridanet throughput --dds` runs Digi's test over relay processes: the same figures as the
// virtual air for the same seeds, run for run, and one hop held to what the BHA's UART carries
// (Transmit Request 0x10 of 14 + payload frame-data octets + 4 framing at 115 200 baud, 8N1:
// 90000991 "API operation").
void expect_same_throughput(const std::string& firmware, int hops, const std::string& bytes,
                            const std::string& dds) {
  const std::string args = "--firmware " + firmware + " --hops " + std::to_string(hops) +
                           " --bytes " + bytes + " --baud 115200 --seeds 2";
  const auto v = throughput(args);
  const fs::path work =
      fs::path(::testing::TempDir()) / ("ridanet_tp_" + firmware + std::to_string(hops) + dds);
  const auto d = throughput(args + " --dds " + dds + " --work-dir " + work.string());
  const std::string what = firmware + " " + std::to_string(hops) + " hop(s) over " + dds;
  EXPECT_EQ(d.at("air"), "dds") << what;
  ASSERT_EQ(d.at("runs").size(), v.at("runs").size()) << what;
  for (std::size_t k = 0; k < v.at("runs").size(); ++k) {
    const auto& rv = v["runs"][k];
    const auto& rd = d["runs"][k];
    EXPECT_EQ(rd.at("delivered_packets"), rv.at("delivered_packets")) << what << " seed " << k + 1;
    EXPECT_DOUBLE_EQ(rd.at("elapsed_s").get<double>(), rv.at("elapsed_s").get<double>())
        << what << " seed " << k + 1;
    EXPECT_DOUBLE_EQ(rd.at("goodput_bps").get<double>(), rv.at("goodput_bps").get<double>())
        << what << " seed " << k + 1;
  }
  for (const char* key : {"goodput_bps", "goodput_min_bps", "goodput_max_bps", "elapsed_s"})
    EXPECT_DOUBLE_EQ(d.at(key).get<double>(), v.at(key).get<double>()) << what << " " << key;
  std::printf("%s: goodput %.1f kb/s (%.1f-%.1f), virtual air %.1f kb/s\n", what.c_str(),
              d["goodput_bps"].get<double>() / 1e3, d["goodput_min_bps"].get<double>() / 1e3,
              d["goodput_max_bps"].get<double>() / 1e3, v["goodput_bps"].get<double>() / 1e3);
}

TEST(ThroughputOverDds, DigiMeshOneAndThreeHopsEqualTheVirtualAir) {
  expect_same_throughput("digimesh", 1, "3500", "cyclonedds");
  expect_same_throughput("digimesh", 3, "3500", "mixed");
  const auto one = throughput("--firmware digimesh --hops 1 --bytes 7000 --baud 115200");
  const double p = one.at("packet_octets").get<double>();
  EXPECT_LE(one.at("goodput_bps").get<double>(), p * 8.0 / ((p + 18.0) * 10.0 / 115200.0));
}

TEST(ThroughputOverDds, XBee802154ThreeHopsEqualTheVirtualAir) {
  expect_same_throughput("802.15.4", 3, "4400", "fastdds");
}

// Saturated goodput over 1 and 3 hops (XBee 802.15.4 settings: fixed next hops, MAC ACKs,
// 115 200-baud UART, 9.14 m in 5" pipe): the DDS string's is the virtual air's for the same
// seed, and falls with the hops as the shared air says.
TEST(GoodputAgainstHops, DdsGoodputEqualsTheVirtualAirAndFallsWithHops) {
  double bps[2] = {0, 0};
  const int hops[2] = {1, 3};
  for (int i = 0; i < 2; ++i) {
    const Case c{
        std::to_string(hops[i]) + " hops",
        {"--stations", std::to_string(hops[i] + 1), "--spacing-m", "9.14", "--pipe-id-mm", "108.6",
         "--source", "synthetic", "--rate-hz", "1000", "--fixed-routes", "--duration", "2"}};
    const fs::path dir =
        fs::path(::testing::TempDir()) / ("ridanet_goodput_" + std::to_string(hops[i]));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto v = virtual_run(c, dir);
    const auto d = dds_run(c, "cyclonedds", "max", dir);
    expect_same_run(v, d, c.name);
    bps[i] = d.at("goodput_bps").get<double>();
  }
  // One hop is held to the 115 200-baud UART (88 payload octets per 97 octet times, 83.6 kb/s;
  // relay/xbee_serial.hpp); three hops share one collision domain, so each frame takes the air
  // three times: at most a third of the air's one-hop rate (144.7 kb/s / 3 = 48 kb/s, 58 % of
  // the UART's).
  EXPECT_LT(bps[0], 83.6e3);
  EXPECT_LT(bps[1], 0.58 * bps[0]);
}

}  // namespace
