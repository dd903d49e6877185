// `ridanet up --air virtual`: the string in the in-process model, with the DDS run's summary
// keys. Checked: exact accounting, no late frame (the virtual air has no delivery delay), the
// same seed gives the same summary, and the latency is bounded below by what the UART and the
// air take at the least (computed here from the XBee and 802.15.4 timings, not by the model).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/cli_run.hpp"

using ridanet::test_support::run_ridanet;
using ridanet::test_support::slurp_file;
namespace fs = std::filesystem;

namespace {

nlohmann::json run_virtual(const std::string& name, const std::string& extra) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("ridanet_up_virtual_" + name);
  fs::remove_all(dir);
  const auto summary = (dir / "s.json").string();
  const auto r = run_ridanet(
      "up --air virtual --quiet --source synthetic --stations 5 --spacing-m 27.42 "
      "--pipe-id-mm 108.6 --rate-hz 5 --duration 30 --run-dir " +
      (dir / "run").string() + " --summary " + summary + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "run" / "scenario.toml"));
  return nlohmann::json::parse(slurp_file(summary));
}

}  // namespace

TEST(UpVirtual, FiveStationsBalanceAndNothingIsLate) {
  const auto j = run_virtual("five", "");
  const auto sent = j.at("sent").get<uint64_t>();
  EXPECT_EQ(sent, j.at("delivered").get<uint64_t>() + j.at("missing").get<uint64_t>() +
                      j.at("in_flight").get<uint64_t>());
  EXPECT_EQ(j.at("undetected_corrupted").get<uint64_t>(), 0u);
  EXPECT_EQ(j.at("missing").get<uint64_t>(), 0u);
  EXPECT_GE(sent, 70u);  // 5 Hz for 30 s, two samples a packet: 75 packets
  EXPECT_EQ(j.at("fidelity").at("frames_late").get<uint64_t>(), 0u);
  EXPECT_GT(j.at("fidelity").at("frames_heard").get<uint64_t>(), 0u);
  EXPECT_EQ(j.at("run").at("air"), "virtual");
  EXPECT_EQ(j.at("stations").size(), 5u);
  // Lower bound from the timings alone: the UART at both ends and twice per relay (115 200
  // baud 8N1 = 86.8 us an octet, 9 octets of API framing), and per hop one CCA (8 symbols,
  // 128 us) + RX-to-TX turnaround (192 us) + the data PPDU (PSDU = payload + 9 MHR + 2 FCS,
  // plus 6 octets of SHR/PHR, 32 us an octet). The ACK follows the frame's end and overlaps
  // the next UART transfer. XBee's RN = 0 (macMinBE 0) makes the first backoff 0.
  const double octet_s = 10.0 / 115200.0;
  const double payload = j.at("offered_bps").get<double>() / 8.0 / 2.5;  // 2.5 packets/s
  const double uart_s = (2 + 2 * 3) * (payload + 9) * octet_s;
  const double air_s = 4 * (128e-6 + 192e-6 + (payload + 11 + 6) * 32e-6);
  const double p50_ms = j.at("latency_ms").at("p50").get<double>();
  std::printf("p50 %.2f ms, lower bound %.2f ms (UART %.2f, air %.2f), %.0f-octet packets\n",
              p50_ms, 1e3 * (uart_s + air_s), 1e3 * uart_s, 1e3 * air_s, payload);
  EXPECT_GE(p50_ms, 1e3 * (uart_s + air_s) - 1e-3);
  EXPECT_LE(p50_ms, 1e3 * (uart_s + air_s) + 4 * 1.0);  // a busy CCA costs ~1 ms a hop
}

TEST(UpVirtual, SameSeedGivesTheSameSummary) {
  auto a = run_virtual("a", "--seed 7");
  auto b = run_virtual("b", "--seed 7");
  for (auto* j : {&a, &b}) {
    j->erase("elapsed_s");
    (*j)["run"].erase("run_dir");
    (*j)["run"].erase("wall_time_s");
  }
  EXPECT_EQ(a.dump(), b.dump());
}

TEST(UpVirtual, NeedsTheSyntheticSource) {
  const auto r = run_ridanet(
      "up --air virtual --stations 3 --source none --duration 1 --quiet "
      "--run-dir " +
      (fs::path(::testing::TempDir()) / "rv_none").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--source synthetic"), std::string::npos) << r.err;
}
