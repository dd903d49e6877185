// Route-around policy on a hand-built neighbour list (no link budget involved): nearest first,
// down after N consecutive failures, probes of the nearer hop, liveliness.
#include <gtest/gtest.h>

#include "relay/route_table.hpp"

namespace ridanet::relay {
namespace {

// Station 2 of 6; it reaches 0, 1 (down) and 3, 4 (up) but not 5 (too weak).
StationConfig middle_station() {
  StationConfig c;
  c.index = 2;
  c.stations = 6;
  c.route.failures_before_reroute = 2;
  c.route.probe_interval_ns = 1'000;
  c.neighbours = {{0, 1, 18.0, -90.0, true},
                  {1, 2, 9.0, -60.0, true},
                  {3, 4, 9.0, -60.0, true},
                  {4, 5, 18.0, -95.0, true},
                  {5, 6, 27.0, -104.0, false}};
  return c;
}

TEST(RouteTable, NearestReachableStationFirstInEachDirection) {
  RouteTable t(middle_station());
  EXPECT_EQ(t.current(Direction::uplink), 3);
  EXPECT_EQ(t.current(Direction::downlink), 1);
  EXPECT_EQ(t.candidates(Direction::uplink), (std::vector<int>{3, 4}));  // 5 is not reachable
  EXPECT_EQ(t.candidates(Direction::downlink), (std::vector<int>{1, 0}));
}

TEST(RouteTable, ConsecutiveFailuresRerouteAndAProbeBringsTheHopBack) {
  RouteTable t(middle_station());
  EXPECT_FALSE(t.report_failure(Direction::uplink, 3, false, 10));
  // A success in between resets the count: failures must be consecutive.
  EXPECT_FALSE(t.report_success(Direction::uplink, 3, 20));
  EXPECT_FALSE(t.report_failure(Direction::uplink, 3, false, 30));
  const auto change = t.report_failure(Direction::uplink, 3, false, 40);
  ASSERT_TRUE(change);
  EXPECT_EQ(change->from_index, 3);
  EXPECT_EQ(change->to_index, 4);
  EXPECT_EQ(t.current(Direction::uplink), 4);
  // Before the probe interval: traffic goes to 4.
  auto c = t.choose(Direction::uplink, 500);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->index, 4);
  EXPECT_FALSE(c->probe);
  // At the interval: one frame probes 3; it fails; 4 carries on until the next interval.
  c = t.choose(Direction::uplink, 1'040);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->index, 3);
  EXPECT_TRUE(c->probe);
  EXPECT_FALSE(t.report_failure(Direction::uplink, 3, true, 1'100));
  c = t.choose(Direction::uplink, 1'200);
  EXPECT_EQ(c->index, 4);
  // Next probe is answered: the route returns to the nearer hop.
  c = t.choose(Direction::uplink, 2'100);
  EXPECT_TRUE(c->probe);
  const auto back = t.report_success(Direction::uplink, 3, 2'200);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->from_index, 4);
  EXPECT_EQ(back->to_index, 3);
  // The downlink side never noticed.
  EXPECT_EQ(t.current(Direction::downlink), 1);
}

TEST(RouteTable, WhenEveryHopIsDownItWaitsForProbes) {
  RouteTable t(middle_station());
  for (int hop : {3, 4}) {
    t.report_failure(Direction::uplink, hop, false, 0);
    t.report_failure(Direction::uplink, hop, false, 0);
  }
  EXPECT_EQ(t.current(Direction::uplink), -1);
  EXPECT_FALSE(t.choose(Direction::uplink, 10));  // hold the queue
  EXPECT_TRUE(t.has_candidates(Direction::uplink));
  // Probes alternate between the down hops.
  auto a = t.choose(Direction::uplink, *t.next_probe_ns(Direction::uplink));
  ASSERT_TRUE(a);
  auto b = t.choose(Direction::uplink, *t.next_probe_ns(Direction::uplink));
  ASSERT_TRUE(b);
  EXPECT_TRUE(a->probe && b->probe);
  EXPECT_NE(a->index, b->index);
}

TEST(RouteTable, LivelinessLostAndRegained) {
  RouteTable t(middle_station());
  auto changes = t.set_alive(3, false, 5);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].to_index, 4);
  // A hop without liveliness is not probed.
  auto c = t.choose(Direction::uplink, 1'000'000);
  EXPECT_EQ(c->index, 4);
  EXPECT_FALSE(c->probe);
  changes = t.set_alive(3, true, 6);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].to_index, 3);
}

TEST(RouteTable, AnEndStationHasNoCandidatesBeyondIt) {
  StationConfig top = middle_station();
  top.index = 5;
  top.neighbours = {{4, 5, 9.0, -60.0, true}};
  RouteTable t(top);
  EXPECT_FALSE(t.has_candidates(Direction::uplink));
  EXPECT_FALSE(t.choose(Direction::uplink, 0));
  EXPECT_EQ(t.current(Direction::downlink), 4);
}

}  // namespace
}  // namespace ridanet::relay
