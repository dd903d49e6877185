// A drill string across three "hosts" (deploy/hosts/three-hosts.toml): network namespaces on a
// bridge inside the test's own sandbox (tests/support/hosts_sandbox.sh 3), each host its own
// address and network profile. `ridanet up --hosts` places two stations per host and starts
// them there. Checked on cyclonedds, fastdds and mixed: the string delivers with exact
// accounting, a relay killed -9 on the middle host is routed around, every host's clock was
// measured and agrees, and every frame on the bridge stays between the hosts' addresses. A
// secured Fast string across the hosts delivers; --secure is refused for the other vendors; a
// host whose clock runs 2 s behind or 5 s ahead (a time namespace shifts it) still gives the
// virtual air's run, the launcher sending it the epoch shifted by what it measured.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <net/if.h>
#include <sched.h>
#include <unistd.h>

#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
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
const std::string kTests = std::string(RIDANET_BIN_DIR) + "/../tests";
const std::string kDeploy = std::string(RIDANET_SOURCE_DIR) + "/deploy";
const std::string kHosts = kDeploy + "/hosts/three-hosts.toml";

std::string slurp(const std::string& p) {
  return test_support::slurp_file(p);
}

fs::path fresh_dir(const std::string& name) {
  return ridanet::test_support::fresh_dir("ridanet_hosts_" + name);
}

// 6 stations of 5" pipe, a relay every 3 joints: two per host. 54.8 m (two spacings) still
// closes, so a dead relay can be routed around (as in test_drill_string.cpp).
std::vector<std::string> up_args(const std::string& dds, const fs::path& dir,
                                 const std::string& hosts, const std::string& duration) {
  return {kRidanet,       "up",
          "--hosts",      hosts,
          "--stations",   "6",
          "--spacing-m",  "27.42",
          "--pipe-id-mm", "108.6",
          "--source",     "synthetic",
          "--rate-hz",    "5",
          "--dds",        dds,
          "--duration",   duration,
          "--summary",    (dir / "summary.json").string(),
          "--run-dir",    (dir / "run").string()};
}

void expect_exact_accounting(const nlohmann::json& j) {
  EXPECT_EQ(j.at("sent").get<uint64_t>(), j.at("delivered").get<uint64_t>() +
                                              j.at("missing").get<uint64_t>() +
                                              j.at("in_flight").get<uint64_t>())
      << j.dump(2);
  EXPECT_EQ(j.at("undetected_corrupted").get<uint64_t>(), 0u);
  EXPECT_EQ(j.at("duplicates").get<uint64_t>(), 0u);
}

// Joins a host's network namespace for this thread and those it starts later (the observer's
// DDS threads), as the launcher does.
void enter_host(const std::string& netns) {
  const int fd = open(("/run/netns/" + netns).c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0) << netns;
  ASSERT_EQ(setns(fd, CLONE_NEWNET), 0) << netns;
  close(fd);
}

// The sandbox has lo, the bridge and the hosts' ports, nothing else to leave by.
void expect_only_sandbox_interfaces() {
  auto* list = if_nameindex();
  ASSERT_NE(list, nullptr);
  for (auto* i = list; i->if_index != 0; ++i) {
    const std::string n = i->if_name;
    EXPECT_TRUE(n == "lo" || n == "br0" || n == "h0-sw" || n == "h1-sw" || n == "h2-sw") << n;
  }
  if_freenameindex(list);
}

void expect_wire_stayed_inside(const nlohmann::json& tap) {
  std::printf("bridge: %s\n", tap.dump().c_str());
  EXPECT_GT(tap.at("ipv4_in_subnet").get<uint64_t>(), 100u) << "the tap saw no DDS traffic";
  EXPECT_EQ(tap.at("ipv4_outside").get<uint64_t>(), 0u) << tap.dump(2);
  EXPECT_EQ(tap.at("ipv6").get<uint64_t>(), 0u) << tap.dump(2);
  EXPECT_EQ(tap.at("other").get<uint64_t>(), 0u) << tap.dump(2);
  for (const char* port : {"h0-sw", "h1-sw", "h2-sw"})
    EXPECT_GT(tap.at("interfaces").value(port, 0u), 0u) << port << " carried nothing";
}

class ThreeHosts : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreeHosts, DeliversRoutesAroundAKilledHostRelayAndStaysOnTheBridge) {
  const auto dir = fresh_dir("kill_" + GetParam());
  expect_only_sandbox_interfaces();
  // The tap counts on the sandbox's side of every port; started before this thread moves.
  const auto tap_json = (dir / "tap.json").string();
  ChildProcess tap({kTests + "/wire_tap", "count", "--subnet", "10.77.0.0/24", "--out", tap_json},
                   (dir / "tap.log").string());
  enter_host("ridanet-h2");
  auto observer = bus::Participant::create(
      bus::Vendor::cyclonedds, 0,
      bus::NetworkProfile::from_file(kDeploy + "/profiles/three-hosts-h2.toml"));
  StationWatch watch(*observer);
  auto args = up_args(GetParam(), dir, kHosts, "12");
  args.push_back("--quiet");
  ChildProcess up(args, (dir / "up.log").string());
  ASSERT_TRUE(watch.wait([](const auto& m) { return next_hop_is(m, 1, 2); }, 60s))
      << slurp((dir / "up.log").string());
  const auto procs = nlohmann::json::parse(slurp((dir / "run" / "processes.json").string()));
  nlohmann::json victim;
  std::map<std::string, std::string> host_of;
  for (const auto& p : procs["processes"]) {
    host_of[p["name"].get<std::string>()] = p["host"].get<std::string>();
    if (p["name"] == "relay-2") victim = p;
  }
  EXPECT_EQ(host_of["relay-0"], "h0");
  EXPECT_EQ(host_of["relay-1"], "h0");
  EXPECT_EQ(host_of["relay-2"], "h1");
  EXPECT_EQ(host_of["relay-3"], "h1");
  EXPECT_EQ(host_of["relay-5"], "h2");
  ASSERT_FALSE(victim.is_null());
  ASSERT_EQ(::kill(victim["pid"].get<pid_t>(), SIGKILL), 0);
  const auto killed = bus::Clock::now();
  ASSERT_TRUE(watch.wait([](const auto& m) { return next_hop_is(m, 1, 3); }, 10s))
      << "station 1 (h0) never routed around the dead station 2 (h1)";
  const double reroute_s = std::chrono::duration<double>(bus::Clock::now() - killed).count();
  std::printf("%s: station 1 on h0 routed around station 2 on h1 %.2f s after kill -9\n",
              GetParam().c_str(), reroute_s);
  RecordProperty("reroute_after_kill_s", std::to_string(reroute_s));
  EXPECT_LE(reroute_s, 2.5);  // lease 1 s + a 0.5 s stats period + slack, as on one host
  ASSERT_TRUE(up.wait_exit(90s)) << "ridanet up did not finish";
  ASSERT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp((dir / "up.log").string());
  tap.signal(SIGTERM);
  ASSERT_TRUE(tap.wait_exit(10s));
  const auto j = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  expect_exact_accounting(j);
  EXPECT_GT(j.at("delivered").get<uint64_t>(), j.at("sent").get<uint64_t>() / 2) << j.dump(2);
  const auto& hosts = j.at("run").at("hosts");
  ASSERT_EQ(hosts.size(), 3u) << j["run"].dump(2);
  for (const auto& h : hosts) {
    EXPECT_GT(h.at("clock_reports").get<int>(), 0) << h.dump();
    // One kernel, one CLOCK_MONOTONIC: what is measured is the reports' latency alone.
    EXPECT_LT(std::abs(h.at("clock_ahead_s").get<double>()), 0.05) << h.dump();
  }
  std::printf("%s: sent %llu delivered %llu missing %llu, all matched after %.2f s\n",
              GetParam().c_str(), static_cast<unsigned long long>(j["sent"].get<uint64_t>()),
              static_cast<unsigned long long>(j["delivered"].get<uint64_t>()),
              static_cast<unsigned long long>(j["missing"].get<uint64_t>()),
              j["run"]["startup_to_all_matched_s"].get<double>());
  expect_wire_stayed_inside(nlohmann::json::parse(slurp(tap_json)));
}

INSTANTIATE_TEST_SUITE_P(Vendors, ThreeHosts, ::testing::Values("cyclonedds", "fastdds", "mixed"),
                         [](const auto& i) { return i.param; });

TEST(ThreeHostsSecure, SecuredFastStringDelivers) {
  const auto dir = fresh_dir("secure");
  auto args = up_args("fastdds", dir, kHosts, "8");
  args.insert(args.end(), {"--secure", "--quiet"});
  ChildProcess up(args, (dir / "up.log").string());
  ASSERT_TRUE(up.wait_exit(90s)) << "ridanet up did not finish";
  ASSERT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp((dir / "up.log").string());
  const auto j = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  expect_exact_accounting(j);
  EXPECT_TRUE(j["run"]["secure"].get<bool>());
  EXPECT_GE(j.at("sent").get<uint64_t>(), 15u);  // 8 s at 5 Hz, two samples a packet
  EXPECT_LE(j.at("missing").get<uint64_t>(), 1u) << j.dump(2);
  const auto sec = dir / "run" / "security";
  EXPECT_TRUE(fs::exists(sec / "ca.pem"));
  EXPECT_TRUE(fs::exists(sec / "relay-3.cert.pem"));
  EXPECT_FALSE(fs::exists(sec / "ca.key.pem")) << "the run's CA key must not outlive the signing";
  std::printf("secured fastdds across 3 hosts: sent %llu delivered %llu, matched after %.2f s\n",
              static_cast<unsigned long long>(j["sent"].get<uint64_t>()),
              static_cast<unsigned long long>(j["delivered"].get<uint64_t>()),
              j["run"]["startup_to_all_matched_s"].get<double>());
}

TEST(ThreeHostsSecure, RefusedForCycloneAndMixedWithTheReason) {
  for (const char* dds : {"cyclonedds", "mixed"}) {
    const auto dir = fresh_dir(std::string("refuse_") + dds);
    auto args = up_args(dds, dir, kHosts, "5");
    args.insert(args.end(), {"--secure", "--quiet"});
    ChildProcess up(args, (dir / "up.log").string());
    ASSERT_TRUE(up.wait_exit(30s));
    EXPECT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 2) << dds;
    const auto log = slurp((dir / "up.log").string());
    EXPECT_NE(log.find("no security plugin"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(dir / "run" / "processes.json")) << "nothing may start";
  }
}

// A copy of the example hosts file in `dir` with its profiles made absolute and `edit` applied.
std::string hosts_copy(const fs::path& dir, const std::function<void(std::string&)>& edit) {
  std::string hosts = slurp(kHosts);
  for (std::size_t p; (p = hosts.find("\"../profiles/")) != std::string::npos;)
    hosts.replace(p, 13, "\"" + kDeploy + "/profiles/");
  edit(hosts);
  const auto path = dir / "hosts.toml";
  std::ofstream(path) << hosts;
  return path.string();
}

TEST(ThreeHostsExternal, SomethingElseStartsTheMiddleHostFromTheWrittenCommands) {
  // h1 is "external": the launcher writes host-h1.sh and waits; here the test is the other
  // launcher, running the script in h1's namespace as ssh or systemd would on a real machine.
  const auto dir = fresh_dir("external");
  const auto hosts = hosts_copy(dir, [](std::string& h) {
    const std::string from = "start = \"netns\"\nnetns = \"ridanet-h1\"";
    const auto at = h.find(from);
    ASSERT_NE(at, std::string::npos);
    h.replace(at, from.size(), "start = \"external\"");
  });
  auto args = up_args("cyclonedds", dir, hosts, "6");
  args.push_back("--quiet");
  ChildProcess up(args, (dir / "up.log").string());
  const auto script = dir / "run" / "host-h1.sh";
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!fs::exists(script) && std::chrono::steady_clock::now() < deadline && up.running() &&
         !up.wait_exit(50ms)) {
  }
  ASSERT_TRUE(fs::exists(script)) << slurp((dir / "up.log").string());
  ChildProcess other({"/usr/bin/env", "ip", "netns", "exec", "ridanet-h1", "sh", script.string()},
                     (dir / "other-launcher.log").string());
  ASSERT_TRUE(up.wait_exit(90s)) << "ridanet up did not finish";
  ASSERT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp((dir / "up.log").string());
  EXPECT_TRUE(other.wait_exit(20s)) << "the external host's relays did not end with the run";
  const auto j = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  expect_exact_accounting(j);
  EXPECT_LE(j.at("missing").get<uint64_t>(), 1u) << j.dump(2);
  EXPECT_GE(j.at("sent").get<uint64_t>(), 10u);
  const auto procs = nlohmann::json::parse(slurp((dir / "run" / "processes.json").string()));
  int external = 0;
  for (const auto& p : procs["processes"]) external += p.value("external", false) ? 1 : 0;
  EXPECT_EQ(external, 2);  // relay-2 and relay-3
}

// The hosts file with h1's processes in a time namespace whose CLOCK_MONOTONIC is shifted by
// `seconds` (unshare --time; negative: behind).
std::string h1_clock_shifted(const fs::path& dir, int seconds) {
  return hosts_copy(dir, [seconds](std::string& h) {
    const std::string key = "netns = \"ridanet-h1\"\n";
    const auto at = h.find(key);
    ASSERT_NE(at, std::string::npos);
    h.insert(at + key.size(), "exec_prefix = [\"unshare\", \"--time\", \"--monotonic\", \"" +
                                  std::to_string(seconds) +
                                  "\", \"--fork\", \"--kill-child\", \"--\"]\n");
  });
}

// The exact air across hosts needs no common wall clock: h1's processes run with their
// CLOCK_MONOTONIC shifted by `shift_s` (a time namespace), the launcher measures that before the
// start and sends h1 the epoch shifted by it (docs/hosts.md), and the run is the virtual air's,
// counter for counter. Paced (the default): an unshifted epoch 2 s late kept the string 2 s
// behind the wall clock, one 5 s early made h1's stations join late (at a model time past 0).
void expect_virtual_airs_run_with_h1_shifted(int shift_s) {
  const auto dir = fresh_dir("shifted_" + std::to_string(shift_s));
  const auto path = h1_clock_shifted(dir, shift_s);
  auto args = up_args("mixed", dir, path, "8");
  args.push_back("--quiet");
  ChildProcess up(args, (dir / "up.log").string());
  ASSERT_TRUE(up.wait_exit(90s)) << "ridanet up did not finish";
  ASSERT_TRUE(WIFEXITED(up.exit_status()) && WEXITSTATUS(up.exit_status()) == 0)
      << slurp((dir / "up.log").string());
  const auto d = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  // The same string in the virtual air: the hosts file changes where stations run, not what
  // they are.
  const auto vdir = dir / "virtual";
  const auto r = test_support::run_ridanet(
      "up --air virtual --stations 6 --spacing-m 27.42 --pipe-id-mm 108.6 --source synthetic "
      "--rate-hz 5 --duration 8 --quiet --summary " +
      (vdir / "summary.json").string() + " --run-dir " + (vdir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = nlohmann::json::parse(slurp((vdir / "summary.json").string()));
  for (const char* k : {"sent", "delivered", "missing", "in_flight"})
    EXPECT_EQ(d.at(k), v.at(k)) << k;
  ASSERT_EQ(d.at("stations").size(), v.at("stations").size());
  for (std::size_t i = 0; i < v.at("stations").size(); ++i)
    EXPECT_EQ(d["stations"][i].at("retries"), v["stations"][i].at("retries")) << "station " << i;
  EXPECT_EQ(d.at("latency_ms").at("p50"), v.at("latency_ms").at("p50"));
  EXPECT_EQ(d.at("latency_ms").at("p99"), v.at("latency_ms").at("p99"));
  EXPECT_EQ(d.at("fidelity").at("promise_violations").get<uint64_t>(), 0u);
  EXPECT_EQ(d.at("fidelity").at("frames_late").get<uint64_t>(), 0u);
  EXPECT_GE(v.at("delivered").get<uint64_t>(), 15u) << "nothing carried: proves nothing";
  double ahead_s = 0.0;
  for (const auto& h : d.at("run").at("hosts"))
    if (h.at("host") == "h1") ahead_s = h.at("clock_ahead_s").get<double>();
  // Measured one way: the shift less the reports' latency.
  EXPECT_NEAR(ahead_s, shift_s, 0.1) << d["run"].dump(2);
  // Started together: no station waited out the offset at the start.
  EXPECT_LT(d.at("run").at("max_lag_s").get<double>(), 0.5) << d["run"].dump(2);
  std::printf(
      "h1 shifted %+d s, measured %+.4f s ahead; max lag %.3f s; sent %llu delivered %llu\n",
      shift_s, ahead_s, d.at("run").at("max_lag_s").get<double>(),
      static_cast<unsigned long long>(d["sent"].get<uint64_t>()),
      static_cast<unsigned long long>(d["delivered"].get<uint64_t>()));
}

TEST(ThreeHostsClock, AHostBehindStillGivesTheVirtualAirsRun) {
  expect_virtual_airs_run_with_h1_shifted(-2);
}

TEST(ThreeHostsClock, AHostFarAheadStillGivesTheVirtualAirsRun) {
  expect_virtual_airs_run_with_h1_shifted(5);
}

}  // namespace
