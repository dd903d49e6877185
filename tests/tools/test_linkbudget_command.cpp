// `ridanet linkbudget` as a user runs it: the fixed JSON interface (hops with distance_m,
// path_loss_db, rx_power_dbm, margin_db, per; connected), its internal consistency
// (rx = tx - loss, margin = rx - sensitivity, hops = stations - 1, connected = every hop
// closes), bad scenarios exit 2 with file:line on stderr, --help exits 0.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_run.hpp"

namespace {
using CliRun = ridanet::test_support::CliRun;
CliRun run(const std::string& args) {
  return ridanet::test_support::run_ridanet("linkbudget " + args);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  return path.string();
}

std::string scenario(const std::string& name) {
  return std::string(RIDANET_SOURCE_DIR) + "/deploy/scenarios/" + name;
}
}  // namespace

TEST(LinkbudgetCommand, FixedJsonInterface) {
  const CliRun r = run("--stations 4 --spacing-m 18.28 --pipe-id-mm 108.6 --fluid air --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("hops"));
  ASSERT_TRUE(j.contains("connected"));
  ASSERT_EQ(j["hops"].size(), 3u);
  bool all = true;
  for (const auto& h : j["hops"]) {
    for (const char* k : {"distance_m", "path_loss_db", "rx_power_dbm", "margin_db", "per"}) {
      ASSERT_TRUE(h.contains(k)) << k;
      ASSERT_TRUE(h[k].is_number()) << k;
    }
    EXPECT_DOUBLE_EQ(h["distance_m"].get<double>(), 18.28);
    EXPECT_NEAR(h["rx_power_dbm"].get<double>(),
                j["tx_power_dbm"].get<double>() - h["path_loss_db"].get<double>(), 1e-9);
    EXPECT_NEAR(h["margin_db"].get<double>(),
                h["rx_power_dbm"].get<double>() - j["sensitivity_dbm"].get<double>(), 1e-9);
    EXPECT_GE(h["per"].get<double>(), 0.0);
    EXPECT_LE(h["per"].get<double>(), 1.0);
    all = all && h["margin_db"].get<double>() >= 0.0;
  }
  EXPECT_EQ(j["connected"].get<bool>(), all);
  EXPECT_TRUE(j["connected"].get<bool>());  // 5" pipe, 2 joints per hop
}

TEST(LinkbudgetCommand, WaterBasedMudDisconnects) {
  const CliRun r = run("--stations 2 --spacing-m 9 --pipe-id-mm 77 --fluid wbm --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["connected"].get<bool>());
  EXPECT_LT(j["hops"][0]["margin_db"].get<double>(), 0.0);
}

TEST(LinkbudgetCommand, ScenarioFileTable) {
  const CliRun r = run("--scenario " + scenario("thesis-line-pipe.toml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("every hop closes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("margin"), std::string::npos);
}

TEST(LinkbudgetCommand, FlagsOverrideScenario) {
  const CliRun r = run("--scenario " + scenario("drill-pipe-5in.toml") + " --stations 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["hops"].size(), 2u);
}

TEST(LinkbudgetCommand, UnknownKeyExits2WithFileAndLine) {
  const std::string f =
      write_temp("lb_unknown", "name = \"x\"\n[pipe]\nbody_id_mm = 70\ncolour = \"red\"\n");
  const CliRun r = run("--scenario " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(f + ":4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pipe.colour"), std::string::npos) << r.err;
  std::filesystem::remove(f);
}

TEST(LinkbudgetCommand, NegativeSpacingInFileExits2WithLine) {
  const std::string f = write_temp("lb_negative", "[chain]\nstations = 3\nspacing_m = -1\n");
  const CliRun r = run("--scenario " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(f + ":3:"), std::string::npos) << r.err;
  std::filesystem::remove(f);
}

TEST(LinkbudgetCommand, UnknownFluidInFileExits2WithLine) {
  const std::string f = write_temp("lb_fluid", "[pipe]\nbody_id_mm = 70\n\nfluid = \"honey\"\n");
  const CliRun r = run("--scenario " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(f + ":4:"), std::string::npos) << r.err;
  std::filesystem::remove(f);
}

TEST(LinkbudgetCommand, BadFlagsExit2) {
  EXPECT_EQ(run("--spacing-m -3").exit_code, 2);
  EXPECT_EQ(run("--pipe-id-mm 0").exit_code, 2);
  EXPECT_EQ(run("--fluid honey").exit_code, 2);
  EXPECT_EQ(run("--stations 1").exit_code, 2);
}

TEST(LinkbudgetCommand, HelpExits0) {
  const CliRun r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--pipe-id-mm"), std::string::npos);
}

// --save-scenario writes the effective scenario (file + flags); loading it back must reproduce
// the run exactly: the same JSON (every number bit-equal, MAC simulation seeded the same) and,
// written again, the same TOML text (the writer prints every field; its first-line comment naming
// where the scenario came from is the only allowed difference).
namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::string text, line;
  while (std::getline(in, line))
    if (line.rfind("# Built from:", 0) != 0) text += line + "\n";
  return text;
}
}  // namespace

TEST(LinkbudgetCommand, SavedScenarioReproducesFlagRun) {
  const std::string f1 = write_temp("lb_saved1_", "");
  const std::string f2 = write_temp("lb_saved2_", "");
  const CliRun a =
      run("--stations 4 --spacing-m 18.28 --pipe-id-mm 101.3 --tool-joint-id-mm 88.9 --fluid obm "
          "--radio xbee-s1 --channel 20 --sample-rate-hz 50 --encoding float32 --encoder --no-ack "
          "--json --save-scenario " +
          f1);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CliRun b = run("--scenario " + f1 + " --json --save-scenario " + f2);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(nlohmann::json::parse(a.out), nlohmann::json::parse(b.out));
  const std::string t1 = read_text(f1);
  EXPECT_NE(t1.find("body_id_mm = 101.3"), std::string::npos) << t1;
  EXPECT_NE(t1.find("preset = \"xbee-s1\""), std::string::npos) << t1;
  EXPECT_EQ(t1, read_text(f2));
  std::filesystem::remove(f1);
  std::filesystem::remove(f2);
}

TEST(LinkbudgetCommand, SavedScenarioReproducesFileWithOverrides) {
  const std::string f1 = write_temp("lb_saved3_", "");
  const CliRun a = run("--scenario " + scenario("thesis-corridor.toml") +
                       " --stations 3 --sample-rate-hz 20 --json --save-scenario " + f1);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CliRun b = run("--scenario " + f1 + " --json");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(nlohmann::json::parse(a.out), nlohmann::json::parse(b.out));
  EXPECT_EQ(nlohmann::json::parse(b.out)["hops"].size(), 2u);
  std::filesystem::remove(f1);
}

TEST(LinkbudgetCommand, SampleRateAboveFileLimitExits2NamingFlag) {
  // A scenario file accepts at most 10000 Hz (relay/scenario.cpp); the flag may not exceed it,
  // or the run folder's scenario.toml would not load back.
  const CliRun r = run("--sample-rate-hz 20000");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--sample-rate-hz"), std::string::npos) << r.err;
}

// The rate the model sustains (virtual air, MAC + queued UART) beside the analytic bound: it
// never exceeds the bound, nor what one 115 200-baud UART carries (the packet plus 9 octets of
// TX16 framing per 10-bit octet), and each is labelled.
TEST(LinkbudgetCommand, SustainedRateIsBelowTheAnalyticBoundAndLabelled) {
  const CliRun r = run("--stations 4 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& e = j["end_to_end"];
  ASSERT_TRUE(e["sustained_bps"].is_number());
  const double sustained = e["sustained_bps"].get<double>();
  const double rf = j["overhead"]["rf_payload_octets"].get<double>();
  const double uart_bps = rf * 8.0 * 115200.0 / 10.0 / (rf + 9.0);
  EXPECT_GT(sustained, 0.0);
  EXPECT_LE(sustained, e["capacity_bps"].get<double>());
  EXPECT_LE(sustained, uart_bps);
  EXPECT_NE(e["capacity_kind"].get<std::string>().find("upper bound"), std::string::npos);
  EXPECT_NE(e["sustained_kind"].get<std::string>().find("virtual air"), std::string::npos);
  const CliRun t = run("--stations 4");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("analytic bound (upper)"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("sustained by the model"), std::string::npos) << t.out;
  const CliRun skip = run("--stations 4 --json --no-sustained");
  ASSERT_EQ(skip.exit_code, 0) << skip.err;
  EXPECT_TRUE(nlohmann::json::parse(skip.out)["end_to_end"]["sustained_bps"].is_null());
}
