// Receiver channel: bit flips drawn per bit must reproduce the O-QPSK BER they are drawn from
// (checked against the formula evaluated in the test, binomial tolerance), PER must match
// 1 - (1 - BER)^bits, interference must lower SINR only where it overlaps, and FCS decides.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "relay/mac_frame.hpp"
#include "relay/oqpsk_ber.hpp"
#include "relay/promise.hpp"
#include "relay/receiver_channel.hpp"

using namespace ridanet::relay;

namespace {
std::vector<std::uint8_t> frame(std::size_t payload) {
  return encode_mac_frame(
      make_short_data_frame(1, 2, 3, 4, true, std::vector<std::uint8_t>(payload, 0x33)));
}
}  // namespace

TEST(ReceiverChannel, BitErrorRateMatchesFormula) {
  const ReceiverChannel ch(-100.0, -100, -36);
  std::mt19937_64 rng(42);
  const double sinr_db = -1.0;
  const double ber = oqpsk_ber_db(sinr_db);
  std::size_t errors = 0;
  std::size_t bits = 0;
  for (int n = 0; n < 3000; ++n) {
    auto psdu = frame(100);
    const auto r = ch.receive(0, -100.0 + sinr_db, psdu, {}, rng);
    errors += r.bit_errors;
    bits += psdu.size() * 8;
  }
  const double measured = static_cast<double>(errors) / static_cast<double>(bits);
  const double sigma = std::sqrt(ber * (1 - ber) / static_cast<double>(bits));
  EXPECT_NEAR(measured, ber, 5.0 * sigma) << "BER " << ber;
}

TEST(ReceiverChannel, PacketErrorRateMatchesFormulaAndFcsDecides) {
  const ReceiverChannel ch(-100.0, -100, -36);
  std::mt19937_64 rng(9);
  const double sinr_db = 0.8;
  const std::size_t n = 4000;
  std::size_t lost = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto psdu = frame(60);
    const auto r = ch.receive(0, -100.0 + sinr_db, psdu, {}, rng);
    if (!r.delivered()) ++lost;
    // CRC-16 catches every frame with 1-3 bit errors; clean frames always pass.
    if (r.synchronised && r.bit_errors == 0) {
      EXPECT_TRUE(r.mac.ok());
    }
    if (r.bit_errors > 0 && r.bit_errors <= 3) {
      EXPECT_FALSE(r.mac.ok());
    }
  }
  // Expected loss: PSDU errors or SFD/PHR errors (16 more bits).
  const std::size_t octets = frame(60).size();
  const double per = packet_error_rate(oqpsk_ber_db(sinr_db), octets + 2);
  const double sigma = std::sqrt(per * (1 - per) / static_cast<double>(n));
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(n), per, 5.0 * sigma);
}

TEST(ReceiverChannel, InterferenceOnlyWhereItOverlaps) {
  const ReceiverChannel ch(-100.0, -100, -36);
  std::mt19937_64 rng(1);
  auto psdu = frame(100);
  const TimeNs airtime = phy::airtime_ns(psdu.size());
  // Interferer 6 dB stronger over the last quarter: SINR there ~ -6 dB (BER ~ 0.12 by the
  // formula: ~28 expected errors in 232 bits), elsewhere 30 dB.
  const std::vector<HeardTransmission> heard = {{3 * airtime / 4, 2 * airtime, -64.0}};
  const auto r = ch.receive(0, -70.0, psdu, heard, rng);
  EXPECT_NEAR(r.min_sinr_db, -6.0, 0.01);
  EXPECT_GT(r.bit_errors, 0u);
  EXPECT_FALSE(r.delivered());
  auto clean = frame(100);
  const auto c = ch.receive(0, -70.0, clean, {}, rng);
  EXPECT_NEAR(c.min_sinr_db, 30.0, 0.01);
  EXPECT_TRUE(c.delivered());
}

TEST(ReceiverChannel, RssiAsXbeeReportsIt) {
  const ReceiverChannel ch(-100.4, -100, -36);
  std::mt19937_64 rng(1);
  auto a = frame(10);
  EXPECT_EQ(ch.receive(0, -63.4, a, {}, rng).rssi_minus_dbm, 63);
  auto b = frame(10);
  EXPECT_EQ(ch.receive(0, -10.0, b, {}, rng).rssi_dbm, -36);  // saturates at the ceiling
  auto d = frame(10);
  EXPECT_EQ(ch.receive(0, -80.4, d, {}, rng).lqi, 255);  // 20 dB SINR
}

TEST(ReceiverChannel, CcaSeesOverlappingFrames) {
  const std::vector<HeardTransmission> heard = {{1000, 2000, -80.0}};
  EXPECT_TRUE(ReceiverChannel::channel_busy(500, 600, heard));
  EXPECT_FALSE(ReceiverChannel::channel_busy(2000, 100, heard));
  EXPECT_FALSE(ReceiverChannel::channel_busy(0, 1000, heard));
}

// What a neighbour's vouching for an ACK rests on (relay/promise.hpp, kCertainAckSinr): at that
// SINR, overlapped by nothing, the BER is exactly zero, so an ACK is decoded and the receiver
// draws nothing from its engine (whatever its seed); a little below it, bits are drawn. The
// O-QPSK formula itself is checked against the standard's curve in test_oqpsk_ber.cpp.
TEST(ReceiverChannel, AnAckAtTheCertainSinrIsDecodedWithoutADraw) {
  EXPECT_EQ(oqpsk_ber(kCertainAckSinr), 0.0);
  EXPECT_EQ(oqpsk_ber(kCertainAckSinr * 10.0), 0.0);
  const double noise_dbm = -101.0;
  const ReceiverChannel ch(noise_dbm, -100, -36);
  const double certain_db = 10.0 * std::log10(kCertainAckSinr);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    const std::mt19937_64 before = rng;
    auto psdu = encode_mac_frame(make_ack_frame(7));
    const auto r = ch.receive(0, noise_dbm + certain_db + 0.01, psdu, {}, rng);
    EXPECT_TRUE(r.delivered());
    EXPECT_EQ(r.bit_errors, 0u);
    EXPECT_TRUE(rng == before) << "a draw at the certain SINR, seed " << seed;
  }
  // 12 dB below it the BER is small but not zero: the receiver draws.
  EXPECT_GT(oqpsk_ber_db(certain_db - 12.0), 0.0);
  std::mt19937_64 rng(1);
  const std::mt19937_64 before = rng;
  auto psdu = encode_mac_frame(make_ack_frame(7));
  (void)ch.receive(0, noise_dbm + certain_db - 12.0, psdu, {}, rng);
  EXPECT_FALSE(rng == before);
}
