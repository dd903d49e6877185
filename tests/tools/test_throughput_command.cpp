// `ridanet throughput` as a user runs it: the fixed interface (goodput_bps, goodput_min_bps,
// goodput_max_bps, elapsed_s), one hop bounded by what a 115 200-baud UART carries (8N1, 9
// octets of TX16/RX16 framing around each packet: XBee 802.15.4 manual 90000982), fewer bits
// per second with more hops, the DigiMesh preset likewise bounded by its own UART frames, bad
// input exits 2. (--dds runs: tests/services/test_goodput_against_hops.cpp.)
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_run.hpp"

namespace {
using ridanet::test_support::run_ridanet;

nlohmann::json run_json(const std::string& args) {
  const auto r = run_ridanet("throughput " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(ThroughputCommand, OneHopIsBoundedByTheUart) {
  const auto j = run_json("--firmware 802.15.4 --hops 1 --bytes 30000 --baud 115200 --seeds 3");
  for (const char* k : {"goodput_bps", "goodput_min_bps", "goodput_max_bps", "elapsed_s"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    ASSERT_TRUE(j[k].is_number()) << k;
  }
  const double p = j["packet_octets"].get<double>();
  // Each packet crosses the BHA's UART as p + 9 octets of 10 bits: no more than this arrives.
  const double uart_bps = p * 8.0 / ((p + 9.0) * 10.0 / 115200.0);
  const double g = j["goodput_bps"].get<double>();
  EXPECT_LE(g, uart_bps);
  EXPECT_GE(g, 0.9 * uart_bps);  // one hop: the air (~4 ms a frame) keeps up with the UART
  EXPECT_LE(j["goodput_min_bps"].get<double>(), g);
  EXPECT_GE(j["goodput_max_bps"].get<double>(), g);
  EXPECT_EQ(j["runs"].size(), 3u);
  EXPECT_NEAR(j["elapsed_s"].get<double>(), 30000.0 * 8.0 / g, 0.05 * 30000.0 * 8.0 / g);
}

TEST(ThroughputCommand, MoreHopsCarryLess) {
  const double g1 =
      run_json("--firmware 802.15.4 --hops 1 --bytes 20000 --baud 115200")["goodput_bps"]
          .get<double>();
  const double g3 =
      run_json("--firmware 802.15.4 --hops 3 --bytes 20000 --baud 115200")["goodput_bps"]
          .get<double>();
  EXPECT_LT(g3, g1);
  EXPECT_GT(g3, 0.0);
}

// DigiMesh: packets of at most NP = 73 octets (90002277 "Maximum payload"; the 16-bit IMU
// packing gives 70), each written as a 0x10 Transmit Request of 14 + payload frame-data octets
// plus 4 of framing (90000991, API operation); the source waits for each network ACK.
TEST(ThroughputCommand, DigiMeshOneHopIsBoundedByItsUartFrames) {
  const auto j = run_json("--firmware digimesh --hops 1 --bytes 14000 --baud 115200 --seeds 2");
  EXPECT_EQ(j["firmware"], "digimesh");
  const double p = j["packet_octets"].get<double>();
  EXPECT_LE(p, 73.0);
  EXPECT_GE(p, 60.0);
  EXPECT_TRUE(j["complete"].get<bool>());
  const double uart_bps = p * 8.0 / ((p + 18.0) * 10.0 / 115200.0);
  const double g = j["goodput_bps"].get<double>();
  EXPECT_GT(g, 0.0);
  EXPECT_LE(g, uart_bps);
  const double g3 =
      run_json("--firmware digimesh --hops 3 --bytes 7000 --baud 115200")["goodput_bps"]
          .get<double>();
  EXPECT_LT(g3, g);
}

// A host that waits for each Transmit Status (0x8B, 7 frame-data octets + 4 framing) before its
// next Transmit Request (14 + payload + 4) no longer overlaps the UART with the air: each
// packet costs at least both frames' serial time (10 bits an octet at 115 200 baud) plus its
// data frame on the air (54 + payload octets of PSDU, 6 of SHR/PHR, 32 us an octet: 90002277
// "Maximum payload", IEEE 802.15.4-2006 6.5.3) and its network ACK (54 + 6 octets).
TEST(ThroughputCommand, HostWaitingForTxStatusPaysSerialAndAirInTurn) {
  const auto overlap = run_json("--firmware digimesh --hops 1 --bytes 7000 --baud 115200");
  const auto waits =
      run_json("--firmware digimesh --hops 1 --bytes 7000 --baud 115200 --host-waits-tx-status");
  EXPECT_TRUE(waits["host_waits_tx_status"].get<bool>());
  const double p = waits["packet_octets"].get<double>();
  const double octet_s = 10.0 / 115200.0;
  const double per_packet_s =
      (p + 18.0 + 11.0) * octet_s + (54.0 + p + 6.0) * 32e-6 + (54.0 + 6.0) * 32e-6;
  const double g = waits["goodput_bps"].get<double>();
  EXPECT_LE(g, p * 8.0 / per_packet_s);
  EXPECT_LT(g, 0.6 * overlap["goodput_bps"].get<double>());
  EXPECT_TRUE(waits["complete"].get<bool>());
}

TEST(ThroughputCommand, TextOutputHasTheFixedKeys) {
  const auto r = run_ridanet("throughput --firmware 802.15.4 --hops 1 --bytes 5000 --baud 115200");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* k : {"goodput_bps ", "goodput_min_bps ", "goodput_max_bps ", "elapsed_s "}) {
    EXPECT_NE(r.out.find(k), std::string::npos) << k;
  }
}

TEST(ThroughputCommand, BadOrUnsupportedInputExits2) {
  EXPECT_EQ(
      run_ridanet("throughput --firmware 802.15.4 --hops 0 --bytes 10 --baud 115200").exit_code, 2);
  EXPECT_EQ(run_ridanet("throughput --firmware zigbee --hops 1 --bytes 10 --baud 115200").exit_code,
            2);
  const auto dds = run_ridanet(
      "throughput --firmware 802.15.4 --hops 1 --bytes 10 --baud 115200 --dds opensplice");
  EXPECT_EQ(dds.exit_code, 2);
  EXPECT_NE(dds.err.find("cyclonedds, fastdds or mixed"), std::string::npos) << dds.err;
  EXPECT_EQ(run_ridanet("throughput --help").exit_code, 0);
}

}  // namespace
