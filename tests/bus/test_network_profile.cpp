// The network profile: loopback by default, checked before use, and loaded from TOML with
// errors that name file:line and the key. No DDS traffic here.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "services/bus/cyclone/cyclone_config.hpp"
#include "services/bus/network_profile.hpp"

using namespace ridanet::bus;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(NetworkProfile, DefaultIsLoopbackOnlyAndSizedForFiveHundredParticipants) {
  const auto p = NetworkProfile::loopback();
  EXPECT_TRUE(p.loopback_only());
  EXPECT_EQ(p.validate(), "");
  EXPECT_GE(p.max_participants_per_host, 500);
  // Ports of the last participant index stay inside the domain's own range.
  EXPECT_LT(
      p.port_base + p.domain_gain * 0 + 11 + p.participant_gain * (p.max_participants_per_host - 1),
      p.port_base + p.domain_gain * 1);
  EXPECT_GE(p.max_domain_id(), 20);
}

TEST(NetworkProfile, CycloneConfigNeverLeavesTheProfile) {
  const auto xml = ridanet::bus::cyclone::config_xml(NetworkProfile::loopback(), 0);
  EXPECT_NE(xml.find("Domain Id=\"any\""), std::string::npos) << "every domain id must be covered";
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos);
  // A tool announces itself to every index, each peer with its port (RTPS 9.6.1.1 with PB 7400,
  // DG 2000, PG 2, d1 10: index 0 at 7410, index 511 at 8432).
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1:7410\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1:8432\"/>"), std::string::npos);
  EXPECT_EQ(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos) << "no port-less peer";
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>15</MaxAutoParticipantIndex>"), std::string::npos);
}

TEST(NetworkProfile, LoadsAMultiHostProfile) {
  const auto path = write_temp("three_hosts.toml",
                               "name = \"three hosts\"\n"
                               "interface_address = \"10.77.0.1\"\n"
                               "peers = [\"10.77.0.1\", \"10.77.0.2\", \"10.77.0.3\"]\n"
                               "max_participants_per_host = 64\n");
  const auto p = NetworkProfile::from_file(path);
  EXPECT_EQ(p.name, "three hosts");
  EXPECT_EQ(p.peers.size(), 3u);
  EXPECT_FALSE(p.loopback_only());
  EXPECT_EQ(p.max_participants_per_host, 64);
}

TEST(NetworkProfile, UnknownKeyNamesFileLineAndKey) {
  const auto path =
      write_temp("bad_key.toml", "name = \"x\"\n\ninterfce_address = \"127.0.0.1\"\n");
  try {
    NetworkProfile::from_file(path);
    FAIL() << "unknown key accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ":3"), std::string::npos) << what;
    EXPECT_NE(what.find("interfce_address"), std::string::npos) << what;
  }
}

TEST(NetworkProfile, BadAddressIsRejected) {
  const auto path = write_temp("bad_addr.toml", "peers = [\"127.0.0.1\", \"not-an-ip\"]\n");
  EXPECT_THROW(NetworkProfile::from_file(path), std::runtime_error);
  NetworkProfile p;
  p.max_participants_per_host = 2000;  // too many for the domain gain
  EXPECT_NE(p.validate(), "");
}

TEST(NetworkProfile, SyntaxErrorNamesTheLine) {
  const auto path = write_temp("syntax.toml", "name = \"x\"\npeers = [\n");
  try {
    NetworkProfile::from_file(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":"), std::string::npos) << e.what();
  }
}

}  // namespace
