// The hosts file (tools/ridanet/hosts_file.hpp), station placement, and the clock verdict
// (tools/ridanet/clock_offsets.hpp) without any DDS traffic.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tools/ridanet/clock_offsets.hpp"
#include "tools/ridanet/hosts_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ridanet::cli;

const std::string kHosts = std::string(RIDANET_SOURCE_DIR) + "/deploy/hosts/three-hosts.toml";

std::string write(const std::string& name, const std::string& text) {
  const auto p = fs::path(::testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(HostsFile, TheExampleNamesThreeNamespacedHostsWithTheirProfiles) {
  const auto f = load_hosts_file(kHosts);
  ASSERT_EQ(f.hosts.size(), 3u);
  EXPECT_EQ(f.launcher, "h2");
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(f.hosts[k].start, HostStart::netns);
    EXPECT_EQ(f.hosts[k].netns, "ridanet-h" + std::to_string(k));
    EXPECT_TRUE(fs::exists(f.hosts[k].profile)) << f.hosts[k].profile;
  }
}

TEST(HostsFile, StationsGoInStringOrderEvenSharesFirstHostsTakeTheRest) {
  const auto f = load_hosts_file(kHosts);
  auto b = place_stations(f, 6);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].first, 0);
  EXPECT_EQ(b[0].last, 1);
  EXPECT_EQ(b[1].first, 2);
  EXPECT_EQ(b[2].last, 5);
  b = place_stations(f, 7);
  EXPECT_EQ(b[0].last, 2);  // 3 + 2 + 2
  EXPECT_EQ(b[1].last, 4);
  EXPECT_EQ(b[2].last, 6);
  EXPECT_THROW(place_stations(f, 2), std::runtime_error);  // a host would carry none
}

TEST(HostsFile, FixedCountsMustAddUp) {
  const auto p = write("fixed.toml",
                       "[[host]]\nname = \"a\"\nprofile = \"a.toml\"\nstations = 2\n"
                       "[[host]]\nname = \"b\"\nprofile = \"b.toml\"\nstations = 3\n");
  const auto f = load_hosts_file(p);
  EXPECT_EQ(f.launcher, "b");  // default: the surface end's host
  EXPECT_EQ(place_stations(f, 5)[1].first, 2);
  EXPECT_THROW(place_stations(f, 6), std::runtime_error);
}

TEST(HostsFile, MistakesNameFileLineAndKey) {
  const auto p = write("bad.toml", "name = \"x\"\n[[host]]\nname = \"a\"\nprofil = \"a.toml\"\n");
  try {
    load_hosts_file(p);
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.toml:4"), std::string::npos) << m;
    EXPECT_NE(m.find("'profil'"), std::string::npos) << m;
  }
  const auto q = write("ext.toml",
                       "launcher = \"a\"\n[[host]]\nname = \"a\"\nprofile = \"a.toml\"\n"
                       "start = \"external\"\n");
  EXPECT_THROW(load_hosts_file(q), std::runtime_error);  // the launcher cannot be external
}

ClockOffsetProbe::Station ahead(double s) {
  return {static_cast<int64_t>(s * 1e9), 3};
}

// A host ahead or behind is measured (the largest report - receipt over its stations) and said
// above 10 ms; its processes are sent the epoch shifted by it (services/kit/run_follower.hpp),
// so only a host that never reported is refused.
TEST(ClockVerdict, MeasuresEachHostWarnsAboveTenMillisecondsRefusesOnlyTheUnmeasured) {
  const std::vector<std::string> hosts = {"a", "b"};
  const std::vector<std::pair<int, int>> blocks = {{0, 1}, {2, 3}};
  auto v =
      judge_clocks({{0, ahead(-0.0004)}, {1, ahead(-0.0002)}, {2, ahead(0.001)}}, hosts, blocks);
  EXPECT_TRUE(v.refusal.empty()) << v.refusal;
  EXPECT_TRUE(v.warnings.empty());
  EXPECT_NEAR(v.hosts[1].ahead_s, 0.001, 1e-9);
  EXPECT_EQ(v.hosts[0].reports, 6);
  v = judge_clocks({{0, ahead(0)}, {2, ahead(-0.5)}}, hosts, blocks);
  EXPECT_TRUE(v.refusal.empty());  // behind: later, never wrong
  EXPECT_EQ(v.warnings.size(), 1u);
  v = judge_clocks({{0, ahead(0)}, {3, ahead(5.0)}}, hosts, blocks);
  EXPECT_TRUE(v.refusal.empty()) << v.refusal;  // ahead: the epoch it is sent is shifted
  EXPECT_NEAR(v.hosts[1].ahead_s, 5.0, 1e-9);
  ASSERT_EQ(v.warnings.size(), 1u);
  EXPECT_NE(v.warnings[0].find("host 'b'"), std::string::npos) << v.warnings[0];
  v = judge_clocks({{0, ahead(0)}}, hosts, blocks);
  EXPECT_NE(v.refusal.find("no station report from host 'b'"), std::string::npos);
}

}  // namespace
