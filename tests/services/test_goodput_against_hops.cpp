// Goodput over DDS against hop count, judged by the model itself: the same string, seeds and
// saturating stream run in the in-process virtual air (`ridanet up --air virtual`, every frame
// known the instant it is sent) and over DDS (one ridanet-relay per station, in this test's own
// network namespace). XBee 802.15.4 settings: fixed next hops (no route-around), MAC ACKs,
// 115 200-baud UART, every station within reach of every other (9.14 m in 5" pipe).
//
// A saturated multi-hop string is chaotic: one frame heard a little late changes every draw
// after it, so the DDS run is another sample of the model's distribution, not a copy of seed 1.
// The check is therefore against the spread of the virtual air over 30 seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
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
  int hops;
  double time_scale;  // slow enough that DDS delivery stays inside the 192 us lookahead
};

std::vector<std::string> string_args(int hops) {
  return {"--stations",
          std::to_string(hops + 1),
          "--spacing-m",
          "9.14",
          "--pipe-id-mm",
          "108.6",
          "--source",
          "synthetic",
          "--rate-hz",
          "1000",
          "--fixed-routes",
          "--duration",
          "2"};
}

double virtual_goodput_bps(int hops, int seed, const fs::path& dir) {
  std::string args = "up --air virtual --quiet";
  for (const auto& a : string_args(hops)) args += " " + a;
  const auto summary = (dir / "virtual.json").string();
  args += " --seed " + std::to_string(seed) + " --summary " + summary + " --run-dir " +
          (dir / "vrun").string();
  const auto r = run_ridanet(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(slurp_file(summary)).at("goodput_bps").get<double>();
}

nlohmann::json dds_run(int hops, double time_scale, const fs::path& dir) {
  std::vector<std::string> argv = {kRidanet, "up"};
  for (const auto& a : string_args(hops)) argv.push_back(a);
  const auto summary = (dir / "dds.json").string();
  for (const std::string& a :
       {std::string("--time-scale"), std::to_string(time_scale), std::string("--summary"), summary,
        std::string("--run-dir"), (dir / "run").string(), std::string("--quiet")})
    argv.push_back(a);
  ChildProcess up(argv, (dir / "up.log").string());
  EXPECT_TRUE(up.wait_exit(180s));
  EXPECT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp_file((dir / "up.log").string());
  return nlohmann::json::parse(slurp_file(summary));
}

}  // namespace

TEST(GoodputAgainstHops, DdsStringFallsWithHopCountAsTheVirtualAirPredicts) {
  const Case cases[] = {{1, 0.25}, {3, 0.1}};
  double dds_bps[2] = {0, 0}, lo_bps[2] = {0, 0}, hi_bps[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    const auto [hops, ts] = cases[i];
    const fs::path dir =
        fs::path(::testing::TempDir()) / ("ridanet_goodput_" + std::to_string(hops));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::vector<double> model;
    for (int seed = 1; seed <= 30; ++seed) model.push_back(virtual_goodput_bps(hops, seed, dir));
    const auto [lo, hi] = std::minmax_element(model.begin(), model.end());
    lo_bps[i] = *lo;
    hi_bps[i] = *hi;
    const auto j = dds_run(hops, ts, dir);
    dds_bps[i] = j.at("goodput_bps").get<double>();
    const double late = j.at("fidelity").at("late_share").get<double>();
    std::printf(
        "%d hop(s): DDS %.1f kb/s at time scale %.2f (%.2f %% of frames heard late); virtual "
        "air over 30 seeds %.1f .. %.1f kb/s\n",
        hops, dds_bps[i] / 1e3, ts, 100.0 * late, lo_bps[i] / 1e3, hi_bps[i] / 1e3);
    EXPECT_EQ(j.at("sent").get<uint64_t>(), j.at("delivered").get<uint64_t>() +
                                                j.at("missing").get<uint64_t>() +
                                                j.at("in_flight").get<uint64_t>());
    EXPECT_EQ(j.at("undetected_corrupted").get<uint64_t>(), 0u);
    // Over 2 % late and the run is no longer the model's: say so rather than compare.
    ASSERT_LT(late, 0.02) << "the machine is too loaded for this time scale";
    // Within the model's own spread, widened by 10 % for a 2-second run.
    EXPECT_GE(dds_bps[i], 0.9 * lo_bps[i]);
    EXPECT_LE(dds_bps[i], 1.1 * hi_bps[i]);
  }
  // One hop is held to the 115 200-baud UART (88 payload octets per 97 octet times, 83.6 kb/s;
  // relay/xbee_serial.hpp); three hops share one collision domain, so each frame takes the air
  // three times: at most a third of the air's one-hop rate (144.7 kb/s / 3 = 48 kb/s, 58 % of
  // the UART's). DDS must fall with the hops as the model does.
  EXPECT_LT(dds_bps[1], 1.1 * hi_bps[1] / lo_bps[0] * dds_bps[0]);
  EXPECT_LT(dds_bps[1], 0.58 * dds_bps[0]);
}
