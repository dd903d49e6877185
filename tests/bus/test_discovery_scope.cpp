// Discovery scopes: which indices a participant announces itself to, the ports that follows,
// and the Cyclone configuration a station gets. No DDS traffic here.
#include <gtest/gtest.h>

#include <algorithm>

#include "services/bus/cyclone/cyclone_config.hpp"
#include "services/bus/discovery_scope.hpp"

using namespace ridanet::bus;

namespace {

bool contains(const std::vector<int32_t>& v, int32_t x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

TEST(DiscoveryScope, PortsFollowTheRtpsDefaultMapping) {
  // RTPS 2.2 9.6.1.1 with its default parameters (PB 7400, DG 250, PG 2, d1 10): the
  // metatraffic unicast port of domain 0 participant 0 is 7410, participant 1 7412, domain 1
  // participant 0 7660 (the ports Wireshark's RTPS dissector and both vendors' docs list).
  NetworkProfile p;
  p.domain_gain = 250;
  p.max_participants_per_host = 100;
  EXPECT_EQ(discovery_unicast_port(p, 0, 0), 7410);
  EXPECT_EQ(discovery_unicast_port(p, 0, 1), 7412);
  EXPECT_EQ(discovery_unicast_port(p, 1, 0), 7660);
}

TEST(DiscoveryScope, AToolAnnouncesToEveryIndex) {
  const auto p = NetworkProfile::loopback();
  const auto to = DiscoveryScope::tool().announce_to(p);
  EXPECT_EQ(to.size(), static_cast<std::size_t>(p.max_participants_per_host));
  EXPECT_TRUE(contains(to, 0));
  EXPECT_TRUE(contains(to, p.max_participants_per_host - 1));
}

TEST(DiscoveryScope, AStationAnnouncesToItsPeersAndTheToolsOnly) {
  const auto p = NetworkProfile::loopback();
  const auto s = DiscoveryScope::fixed(100, {98, 99, 101, 102});
  const auto to = s.announce_to(p);
  EXPECT_EQ(to.size(), static_cast<std::size_t>(DiscoveryScope::kToolIndices) + 4);
  for (int32_t i = 0; i < DiscoveryScope::kToolIndices; ++i) EXPECT_TRUE(contains(to, i)) << i;
  EXPECT_TRUE(contains(to, 98));
  EXPECT_TRUE(contains(to, 102));
  EXPECT_FALSE(contains(to, 100)) << "not to itself";
  EXPECT_FALSE(contains(to, 103));
  EXPECT_FALSE(contains(to, 200));
  EXPECT_TRUE(std::is_sorted(to.begin(), to.end()));
}

TEST(DiscoveryScope, RejectsIndicesOutsideTheStationRange) {
  const auto p = NetworkProfile::loopback();
  EXPECT_EQ(DiscoveryScope::fixed(DiscoveryScope::kToolIndices, {}).validate(p), "");
  EXPECT_NE(DiscoveryScope::fixed(DiscoveryScope::kToolIndices - 1, {}).validate(p), "")
      << "a station must not take a tool index";
  const auto too_far = DiscoveryScope::fixed(p.max_participants_per_host, {}).validate(p);
  EXPECT_NE(too_far.find("max_participants_per_host"), std::string::npos) << too_far;
  EXPECT_NE(DiscoveryScope::fixed(20, {p.max_participants_per_host}).validate(p), "");
}

TEST(DiscoveryScope, CycloneStationConfigHasItsIndexAndOnlyItsPeers) {
  const auto p = NetworkProfile::loopback();
  const auto xml = ridanet::bus::cyclone::config_xml(p, 3, DiscoveryScope::fixed(40, {41}));
  // Index 40 as index 0 of port base 7400 + 2*40 (Cyclone refuses indices above 120).
  EXPECT_NE(xml.find("<ParticipantIndex>0</ParticipantIndex>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Base>7480</Base>"), std::string::npos) << xml;
  // Domain 3: 7400 + 3*2000 + 10 = 13410 for index 0; index 41 at 13492; index 42 at 13494.
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1:13410\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1:13492\"/>"), std::string::npos);
  EXPECT_EQ(xml.find("13494"), std::string::npos) << "index 42 is no peer of this station";
  EXPECT_EQ(xml.find("MaxAutoParticipantIndex"), std::string::npos);
}

}  // namespace
