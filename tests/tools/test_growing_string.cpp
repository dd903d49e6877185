// The relay string as a well is drilled: how many relays are in the hole at each depth, and the
// first depth at which a string whose spacing its radios cannot span stops closing. The depth is
// checked against the Friis free-space range of the XBee 802.15.4 (S1) from its manual's figures
// (0 dBm out, -92 dBm sensitivity; Digi 90000982, Specifications), not against ridanet's budget.
#include "tools/ridanet/growing_string.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace ridanet::cli {
namespace {

TEST(GrowingString, RelaysEnterTheHoleOneSpacingApart) {
  const auto shallow = string_at_depth(20.0, 27.42);
  EXPECT_EQ(shallow.relays, 0);
  ASSERT_EQ(shallow.hops_m.size(), 1u);
  EXPECT_DOUBLE_EQ(shallow.hops_m[0], 20.0);
  const auto at_join = string_at_depth(2 * 27.42, 27.42);  // relay 2 is at the rotary table
  EXPECT_EQ(at_join.relays, 1);
  EXPECT_NEAR(at_join.hops_m.back(), 27.42, 1e-9);
  const auto deeper = string_at_depth(100.0, 27.42);
  EXPECT_EQ(deeper.relays, 3);
  EXPECT_EQ(deeper.stations(), 5);
  EXPECT_NEAR(deeper.hops_m.back(), 100.0 - 3 * 27.42, 1e-9);
  EXPECT_DOUBLE_EQ(string_at_depth(0.0, 27.42).hops_m[0], kMinimumSurfaceHop_m);
}

TEST(GrowingString, AStringItsRadiosCannotSpanIsRefusedWhereTheTopHopOutrunsFriis) {
  relay::Scenario s = relay::default_scenario();
  s.path = relay::PathModel::free_space;
  s.radio = *relay::find_radio_preset("xbee-s1");
  s.channel = 12;
  s.spacing_m = 500.0;
  // Friis: d = c / (4 pi f) 10^((P_tx - S) / 20), f = 2410 MHz (802.15.4 channel 12).
  const double f = 2405e6 + 5e6 * (12 - 11);
  const double d_max = 299792458.0 / (4.0 * std::numbers::pi * f) * std::pow(10.0, 92.0 / 20.0);
  EXPECT_NEAR(d_max, 394.1, 0.1);
  EXPECT_FALSE(check_growing_string(s, 0.0, 350.0, 1).has_value());
  const auto r = check_growing_string(s, 0.0, 548.4, 1);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->md_m, d_max, 0.02);
  EXPECT_EQ(r->hop, 0);
  EXPECT_EQ(r->string.relays, 0);
  EXPECT_NE(r->why.find("under the radio's sensitivity"), std::string::npos) << r->why;
  // With relays every 200 m the same radios close all the way down.
  s.spacing_m = 200.0;
  EXPECT_FALSE(check_growing_string(s, 0.0, 1500.0, 1).has_value());
}

}  // namespace
}  // namespace ridanet::cli
