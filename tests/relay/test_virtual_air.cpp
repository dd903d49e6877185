// The virtual drill string: N station engines on one virtual clock. Every number asserted here
// is compared with something computed independently in this file (the O-QPSK formula of IEEE
// 802.15.4-2006 eq. E.2 re-implemented below, MAC timing from the standard's constants, the
// stations' own drop counters against the surface's ledger), never with an output of the code
// under test alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "relay/chain_budget.hpp"
#include "relay/station_config.hpp"
#include "relay/virtual_air.hpp"

namespace ridanet::relay {
namespace {

// Second implementation of the O-QPSK BER (IEEE 802.15.4-2006 E.4.1.8, eq. E.2) and of the PER
// of an N-octet PSDU with independent bit errors, written from the standard, not from
// relay/oqpsk_ber.cpp.
double reference_ber(double sinr_db) {
  const double sinr = std::pow(10.0, sinr_db / 10.0);
  double sum = 0.0;
  for (int k = 2; k <= 16; ++k) {
    double binom = 1.0;
    for (int i = 1; i <= k; ++i) binom = binom * (16 - k + i) / i;
    sum += ((k % 2 == 0) ? 1.0 : -1.0) * binom * std::exp(20.0 * sinr * (1.0 / k - 1.0));
  }
  return std::clamp(8.0 / 15.0 / 16.0 * sum, 0.0, 0.5);
}
double reference_per(double sinr_db, std::size_t octets) {
  return 1.0 - std::pow(1.0 - reference_ber(sinr_db), 8.0 * static_cast<double>(octets));
}

// 5" drill pipe in air, XBee-PRO S1, one station per 9.14 m joint (scenario defaults).
Scenario pipe_string(int stations) {
  Scenario s = default_scenario();
  s.stations = stations;
  return s;
}

VirtualAirOptions stream_options(double rate_hz, double seconds) {
  VirtualAirOptions o;
  o.stream.sample_rate_hz = rate_hz;
  o.source_duration_ns = static_cast<TimeNs>(seconds * 1e9);
  o.drain_ns = 5'000'000'000;
  return o;
}

// Every packet the BHA sent is delivered, dropped by a station (counted with a reason), lost
// with a station that died, or still held somewhere; the surface ledger must agree exactly.
void expect_exact_accounting(const VirtualAirReport& r) {
  const StreamStats& s = r.stream;
  EXPECT_EQ(s.sent, s.delivered + s.missing + s.in_flight);
  EXPECT_EQ(s.undetected_corrupted, 0u);
  EXPECT_EQ(s.duplicates, 0u);
  EXPECT_EQ(s.missing + s.in_flight, r.uplink_undelivered_accounted + r.uplink_silently_lost)
      << "surface ledger and station drop counters disagree";
  // A packet vanishes without a drop only when its sender took another exchange's ACK.
  EXPECT_LE(r.uplink_silently_lost, r.acks_misattributed);
}

void print(const char* what, const VirtualAirReport& r) {
  const StreamStats& s = r.stream;
  std::printf(
      "[%s] sent %llu delivered %llu missing %llu in_flight %llu corrupted_detected %llu "
      "duplicates %llu goodput %.0f b/s latency p50 %.2f p99 %.2f max %.2f ms, drops %llu "
      "(queue %llu retries %llu caf %llu noroute %llu; of delivered %llu), silently lost %llu, "
      "misattributed ACKs %llu\n",
      what, static_cast<unsigned long long>(s.sent), static_cast<unsigned long long>(s.delivered),
      static_cast<unsigned long long>(s.missing), static_cast<unsigned long long>(s.in_flight),
      static_cast<unsigned long long>(s.corrupted_detected),
      static_cast<unsigned long long>(s.duplicates), s.goodput_bps, s.latency.p50_ms,
      s.latency.p99_ms, s.latency.max_ms, static_cast<unsigned long long>(r.uplink_drops_total()),
      static_cast<unsigned long long>(r.uplink_drops[0]),
      static_cast<unsigned long long>(r.uplink_drops[1]),
      static_cast<unsigned long long>(r.uplink_drops[2]),
      static_cast<unsigned long long>(r.uplink_drops[3]),
      static_cast<unsigned long long>(r.uplink_drops_of_delivered),
      static_cast<unsigned long long>(r.uplink_silently_lost),
      static_cast<unsigned long long>(r.acks_misattributed));
}

TEST(VirtualAir, FiveStationsCarryAFiveHertzStreamWithExactAccounting) {
  VirtualAir air(derive_station_configs(pipe_string(5)), stream_options(5.0, 120.0));
  const VirtualAirReport r = air.run();
  print("5 Hz", r);
  expect_exact_accounting(r);
  // 5 Hz at 2 samples per packet for 120 s: 300 packets, all delivered on this strong string
  // (-4 dBm per hop, ~96 dB over the noise floor).
  EXPECT_EQ(r.stream.sent, 300u);
  EXPECT_EQ(r.stream.delivered, 300u);
  EXPECT_EQ(r.stream.in_flight, 0u);
  EXPECT_EQ(r.uplink_held_at_end, 0u);
  EXPECT_EQ(r.uplink_silently_lost, 0u);
  EXPECT_EQ(r.stream.missing, r.uplink_drops_total());
}

TEST(VirtualAir, SaturatingStreamKeepsExactAccounting) {
  VirtualAirOptions o = stream_options(5.0, 20.0);
  o.saturate = true;
  VirtualAir air(derive_station_configs(pipe_string(5)), o);
  const VirtualAirReport r = air.run();
  print("saturated 5 stations", r);
  expect_exact_accounting(r);
  // 4 hops on one air, every packet crossing 5 UARTs: more than a quarter of what one
  // 115 200-baud UART carries (11 520 octets/s / 97-octet TX16 frames = 118.8 packets/s) over
  // the 20 s source.
  EXPECT_GT(static_cast<double>(r.stream.delivered), 20.0 * 11520.0 / 97.0 / 4.0);
}

}  // namespace
}  // namespace ridanet::relay

namespace ridanet::relay {
namespace {

// PSDU of one synthetic packet (2 ADIS16488A 32-bit samples: 12 + 72 + 4 = 88 octets) in a
// short-address data frame: 9 octets MHR + 88 + 2 FCS.
constexpr std::size_t kDataPsduOctets = 99;
constexpr std::size_t kAckPsduOctets = 5;

// SNR (dB) at which reference_per reaches `per` for this PSDU (bisection, PER falls with SNR).
double reference_snr_for_per(double per, std::size_t octets) {
  double lo = -5.0;
  double hi = 15.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (reference_per(mid, octets) > per ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Sets the link a<->b to `snr_db` over the noise floor.
void set_link_snr(std::vector<StationConfig>& cfgs, int a, int b, double snr_db) {
  const StationConfig& ca = cfgs[static_cast<std::size_t>(a)];
  const double target = ca.noise_floor_dbm + snr_db;
  add_link_loss(cfgs, a, b, ca.neighbour(b)->rx_power_dbm - target);
}

TEST(VirtualAir, LowMarginHopCorruptsFramesAndTheChecksCatchEveryOne) {
  auto cfgs = derive_station_configs(pipe_string(5));
  // Hop 2 -> 3 at a 4.5 % data-frame PER: 0.1 dB over the XBee's sensitivity (where a 99-octet
  // PSDU has PER 4.9 %), the worst hop the route table still uses.
  set_link_snr(cfgs, 2, 3, reference_snr_for_per(0.045, kDataPsduOctets));
  VirtualAir air(cfgs, stream_options(40.0, 120.0));
  const VirtualAirReport r = air.run();
  print("low-margin hop", r);
  expect_exact_accounting(r);
  const StationCounters& s3 = r.stations[3];
  std::printf("station 3: rx_fcs_error %llu rx_sync_lost %llu rx_ok %llu\n",
              static_cast<unsigned long long>(s3.rx_fcs_error),
              static_cast<unsigned long long>(s3.rx_sync_lost),
              static_cast<unsigned long long>(s3.rx_ok));
  EXPECT_GT(s3.rx_fcs_error, 50u);  // ~0.045 x ~2400 frames on that hop were corrupted...
  EXPECT_EQ(r.stream.undetected_corrupted, 0u);  // ...and none reached the surface unnoticed
  EXPECT_GT(r.stream.delivered, r.stream.sent * 95 / 100);  // MAC retries recover nearly all
}

TEST(VirtualAir, MeasuredHopPerMatchesTheOqpskPredictionWithinThreeSigma) {
  // The most marginal hop the route table uses: 0.1 dB above sensitivity, set through the
  // scenario's per-hop extra loss so that `ridanet linkbudget` (evaluate_chain) sees it too.
  Scenario sc = pipe_string(2);
  const double snr_db = reference_snr_for_per(0.045, kDataPsduOctets);
  const double nominal = derive_station_configs(sc)[0].neighbour(1)->rx_power_dbm;
  sc.extra_loss_db = nominal - (sc.radio.noise_floor_dbm() + snr_db);
  const auto cfgs = derive_station_configs(sc);
  ASSERT_NEAR(cfgs[0].neighbour(1)->rx_power_dbm - cfgs[0].noise_floor_dbm, snr_db, 1e-9);
  const ChainBudget budget = evaluate_chain(sc);
  ASSERT_EQ(budget.hops.size(), 1u);
  ASSERT_EQ(budget.overhead.psdu_octets, kDataPsduOctets);
  VirtualAir air(cfgs, stream_options(100.0, 80.0));  // 50 packets/s, one hop: no collisions
  const VirtualAirReport r = air.run();
  print("marginal single hop", r);
  expect_exact_accounting(r);

  // Receiver side: FCS failures among the data frames it synchronised on, against the PER of
  // the 99-octet PSDU at this SNR (IEEE 802.15.4 eq. E.2, independent bit errors).
  const LinkReceiveStats& link = air.station(1).receive_stats().at(0);
  const double n = static_cast<double>(link.data_frames);
  const double measured = 1.0 - static_cast<double>(link.data_ok) / n;
  const double predicted = reference_per(snr_db, kDataPsduOctets);
  const double sigma = std::sqrt(predicted * (1.0 - predicted) / n);
  std::printf("data PER measured %.4f predicted %.4f (n %.0f, 3 sigma %.4f)\n", measured, predicted,
              n, 3.0 * sigma);
  EXPECT_GT(n, 3000.0);
  EXPECT_TRUE(cfgs[0].neighbour(1)->reachable);
  EXPECT_NEAR(measured, predicted, 3.0 * sigma);
  // ...and against the link budget's own figure for this hop (ridanet linkbudget's "per").
  std::printf("linkbudget per %.4f\n", budget.hops[0].per);
  EXPECT_NEAR(measured, budget.hops[0].per, 3.0 * sigma);

  // Sender side: first transmissions not ACKed. An attempt succeeds when the data frame and
  // its ACK both arrive, each including its SFD + PHR (2 octets that lose sync when hit).
  const HopSendStats& hop = air.station(0).send_stats().at(1);
  const double m = static_cast<double>(hop.first_transmissions);
  const double ok = (1.0 - reference_per(snr_db, kDataPsduOctets + 2)) *
                    (1.0 - reference_per(snr_db, kAckPsduOctets + 2));
  const double sigma_tx = std::sqrt(ok * (1.0 - ok) / m);
  std::printf("attempt failure measured %.4f predicted %.4f (n %.0f, 3 sigma %.4f)\n",
              hop.attempt_failure(), 1.0 - ok, m, 3.0 * sigma_tx);
  EXPECT_NEAR(hop.attempt_failure(), 1.0 - ok, 3.0 * sigma_tx);
  EXPECT_NEAR(r.stations[0].measured_uplink_per, hop.attempt_failure(), 1e-12);
}

// Saturated goodput of an n-hop string whose stations all hear one another (5" pipe, 9.14 m
// joints: even 6 hops apart a station is received at -16 dBm, above the -90 dBm CCA level).
// Route-around is switched off so that every packet takes all n hops (with it, a congested
// station soon finds that the BHA reaches the surface directly). Goodput is counted over the
// source's 20 s, with no drain.
double saturated_goodput_bps(int hops, const CsmaParams& csma) {
  Scenario s = pipe_string(hops + 1);
  s.csma = csma;
  StationConfigOptions so;
  so.route.failures_before_reroute = 1 << 30;
  VirtualAirOptions o = stream_options(5.0, 20.0);
  o.saturate = true;
  o.drain_ns = 0;
  VirtualAir air(derive_station_configs(s, so), o);
  const VirtualAirReport r = air.run();
  print(("saturated " + std::to_string(hops) + " hops").c_str(), r);
  expect_exact_accounting(r);
  return static_cast<double>(r.stream.delivered_payload_octets) * 8.0 / 20.0;
}

// Highest packet rate an n-hop string carries with >= 99 % delivery over 20 s (bisection on
// the offered rate), as goodput of the 88-octet packets; route-around off as above.
double sustainable_goodput_bps(int hops, bool uart = true) {
  StationConfigOptions so;
  so.route.failures_before_reroute = 1 << 30;
  so.uart = uart;
  const auto cfgs = derive_station_configs(pipe_string(hops + 1), so);
  double lo = 0.0;    // packets/s known to pass
  double hi = 300.0;  // above the 1-hop cycle rate (205 frames/s)
  for (int i = 0; i < 10; ++i) {
    const double mid = 0.5 * (lo + hi);
    VirtualAirOptions o = stream_options(2.0 * mid, 20.0);  // 2 samples per packet
    VirtualAir air(cfgs, o);
    const VirtualAirReport r = air.run();
    expect_exact_accounting(r);
    (static_cast<double>(r.stream.delivered) >= 0.99 * static_cast<double>(r.stream.sent) ? lo
                                                                                          : hi) =
        mid;
  }
  return lo * 88 * 8;
}

TEST(VirtualAir, MultiHopGoodputFallsWithHopCountBelowTheSharedAirBound) {
  // One hop, analytic: with XBee RN = 0 (macMinBE 0) the first backoff is 0 units and a lone
  // sender's CCA always finds the air idle, so each frame costs CCA (8 symbols) + turnaround
  // (12) + data PPDU (6 + 99 octets) + turnaround + ACK PPDU (6 + 5 octets) + LIFS (40 symbols)
  // [IEEE 802.15.4-2006 6.9.9, Table 22, 7.5.1.3, 7.4.2] and carries 88 payload octets.
  const double symbol_s = 16e-6;
  const double air_octet_s = 2 * symbol_s;
  const double data_s = (6 + kDataPsduOctets) * air_octet_s;
  const double ack_s = (6 + kAckPsduOctets) * air_octet_s;
  const double cycle_s =
      8 * symbol_s + 12 * symbol_s + data_s + 12 * symbol_s + ack_s + 40 * symbol_s;
  const double g1_analytic = 88 * 8 / cycle_s;
  // n hops on one shared air: each packet occupies the air n times for at least data +
  // turnaround + ACK (CCA, LIFS and backoff of one sender may overlap another's frame), so
  // g_n <= 704 bit / (n (data + turnaround + ACK)) whatever the MAC does.
  const double air_bound_1 = 88 * 8 / (data_s + 12 * symbol_s + ack_s);
  // The MCU <-> XBee UART at 115 200 baud, 8N1, queues: each packet crosses the BHA's as a
  // TX16 request of 88 + 9 octets (XBee 802.15.4 manual 90000982, API frames), so one hop can
  // carry no more than 88 payload octets per 97 octet times, whatever the air does; at 1 hop
  // that is below the air's cycle (g1_analytic), so the UART sets the pace.
  const double octet_s = 10.0 / 115200.0;
  const double uart_limit = 88 * 8 / (97 * octet_s);
  const double g1_expected = std::min(g1_analytic, uart_limit);
  const CsmaParams xbee = xbee_csma_defaults();
  const double g1 = saturated_goodput_bps(1, xbee);
  const double g3 = saturated_goodput_bps(3, xbee);
  const double g6 = saturated_goodput_bps(6, xbee);
  std::printf(
      "XBee RN=0 goodput 1/3/6 hops: %.0f / %.0f / %.0f b/s; analytic 1 hop %.0f (air), %.0f "
      "(UART); shared-air bound %.0f / %.0f / %.0f; ratios g3/g1 %.3f g6/g1 %.3f (DigiMesh on "
      "S1 hardware measured 27.0/10.9/5.78 kb/s: 0.404, 0.214)\n",
      g1, g3, g6, g1_analytic, uart_limit, air_bound_1, air_bound_1 / 3, air_bound_1 / 6, g3 / g1,
      g6 / g1);
  EXPECT_NEAR(g1, g1_expected, 0.01 * g1_expected);
  EXPECT_LE(g3, air_bound_1 / 3);
  EXPECT_LE(g6, air_bound_1 / 6);
  EXPECT_GT(g1, g3);
  EXPECT_GT(g3, g6);
  // The standard's defaults (macMinBE 3) for comparison: reported, bounded the same way.
  const CsmaParams standard{};
  const double s3 = saturated_goodput_bps(3, standard);
  const double s6 = saturated_goodput_bps(6, standard);
  std::printf("macMinBE 3 goodput 3/6 hops: %.0f / %.0f b/s\n", s3, s6);
  EXPECT_LE(s3, air_bound_1 / 3);
  EXPECT_LE(s6, air_bound_1 / 6);

  // Offered just below what the string carries (>= 99 % delivered) instead of saturating the
  // BHA: one hop is the UART's limit; more hops share the air (never more than the air bound).
  const double c1 = sustainable_goodput_bps(1);
  const double c3 = sustainable_goodput_bps(3);
  const double c6 = sustainable_goodput_bps(6);
  std::printf(
      "sustainable (>= 99 %% delivered) goodput 1/3/6 hops: %.0f / %.0f / %.0f b/s; "
      "g1_analytic/n %.0f / %.0f / %.0f\n",
      c1, c3, c6, g1_analytic, g1_analytic / 3, g1_analytic / 6);
  // (>= 99 % delivered lets the offered rate exceed capacity by up to 1 %, and the 32 packets
  // the BHA's MCU queues still drain in the 5 s after the 20 s source.)
  EXPECT_LE(c1, g1_expected * 1.01 + 32 * 88 * 8 / 20.0);
  EXPECT_GE(c1, g1_expected * 0.95);
  EXPECT_LE(c3, air_bound_1 / 3);
  EXPECT_LE(c6, air_bound_1 / 6);
  EXPECT_GT(c1, c3);
  EXPECT_GT(c3, c6);

  // The MAC alone (radios that forward as soon as their ACK is out, no MCU/UART in between):
  // the chain serialises itself and the prediction g1/n holds - from above, since one
  // sender's LIFS/CCA/turnaround overlaps another's frame - up to the shared-air bound.
  const double m3 = sustainable_goodput_bps(3, false);
  const double m6 = sustainable_goodput_bps(6, false);
  std::printf("MAC only (no UART) sustainable goodput 3/6 hops: %.0f / %.0f b/s\n", m3, m6);
  EXPECT_GE(m3, 0.9 * g1_analytic / 3);
  EXPECT_LE(m3, air_bound_1 / 3);
  EXPECT_GE(m6, 0.9 * g1_analytic / 6);
  EXPECT_LE(m6, air_bound_1 / 6);
}

}  // namespace
}  // namespace ridanet::relay

namespace ridanet::relay {
namespace {

struct RouteChangeAt {
  int station;
  int from;
  int to;
  TimeNs at_ns;
};
std::vector<RouteChangeAt> uplink_changes(const VirtualAirReport& r) {
  std::vector<RouteChangeAt> out;
  for (const auto& e : r.route_changes) {
    if (e.event.direction != Direction::uplink) continue;
    out.push_back({e.station, e.event.route.from_index, e.event.route.to_index, e.event.at_ns});
  }
  return out;
}

TEST(VirtualAir, DeadMiddleStationIsRoutedAroundAndRejoinsWithoutDuplicates) {
  // 5" pipe: station 1 receives station 3 at -6 dBm, so the budget allows skipping station 2.
  auto cfgs = derive_station_configs(pipe_string(5));
  ASSERT_TRUE(cfgs[1].neighbour(3)->reachable);
  VirtualAir air(cfgs, stream_options(5.0, 60.0));
  const TimeNs down = 20'000'000'000;
  const TimeNs up = 40'000'000'000;
  air.schedule_outage({2, down, up});
  const VirtualAirReport r = air.run();
  print("dead station 2 for 20 s", r);
  expect_exact_accounting(r);
  const auto changes = uplink_changes(r);
  for (const auto& c : changes) {
    std::printf("route change at %.3f s: station %d uplink %d -> %d\n",
                static_cast<double>(c.at_ns) * 1e-9, c.station, c.from, c.to);
  }
  // Station 1 leaves station 2 for station 3 soon after it dies (two frames without ACK at
  // 2.5 packets/s), and comes back after the restart at the next probe (1 s interval).
  ASSERT_GE(changes.size(), 2u);
  EXPECT_EQ(changes[0].station, 1);
  EXPECT_EQ(changes[0].from, 2);
  EXPECT_EQ(changes[0].to, 3);
  EXPECT_GT(changes[0].at_ns, down);
  EXPECT_LT(changes[0].at_ns, down + 2'000'000'000);
  EXPECT_EQ(changes[1].station, 1);
  EXPECT_EQ(changes[1].from, 3);
  EXPECT_EQ(changes[1].to, 2);
  EXPECT_GT(changes[1].at_ns, up);
  EXPECT_LT(changes[1].at_ns, up + 2'000'000'000);
  EXPECT_EQ(changes.size(), 2u);
  // Nothing was lost with the dead station (it held nothing at 5 Hz when it died, or if it
  // did, the ledger says so) and no packet reached the surface twice.
  EXPECT_EQ(r.stream.duplicates, 0u);
  EXPECT_EQ(r.stream.undetected_corrupted, 0u);
  EXPECT_EQ(r.stream.sent, 150u);
  EXPECT_GE(r.stream.delivered + r.uplink_lost_in_dead_stations + 2, r.stream.sent);
  // Traffic really went around: station 3 heard data from station 1 during the outage.
  EXPECT_GT(r.stations[3].rx_ok, 0u);
  EXPECT_GT(air.station(3).receive_stats().at(1).data_ok, 0u);
}

TEST(VirtualAir, LivelinessReportReroutesAtOnce) {
  auto cfgs = derive_station_configs(pipe_string(5));
  VirtualAirOptions o = stream_options(5.0, 30.0);
  o.liveliness_lease_ns = 500'000'000;  // a DDS liveliness lease
  VirtualAir air(cfgs, o);
  air.schedule_outage({2, 10'000'000'000, 20'000'000'000});
  const VirtualAirReport r = air.run();
  print("dead station 2, liveliness", r);
  expect_exact_accounting(r);
  const auto changes = uplink_changes(r);
  ASSERT_GE(changes.size(), 2u);
  EXPECT_EQ(changes[0].station, 1);
  EXPECT_EQ(changes[0].to, 3);
  EXPECT_LE(changes[0].at_ns, 10'500'000'000);  // no later than the lease
  EXPECT_EQ(changes[1].station, 1);
  EXPECT_EQ(changes[1].to, 2);
  EXPECT_EQ(changes[1].at_ns, 20'000'000'000);  // liveliness regained: back at once
  EXPECT_EQ(r.stream.duplicates, 0u);
}

TEST(VirtualAir, WhereTheBudgetDoesNotReachAroundTheStringHoldsAndResumes) {
  auto cfgs = derive_station_configs(pipe_string(5));
  // Make station 2 the only way up from 1: nobody below it reaches past it.
  add_link_loss(cfgs, 1, 3, 200.0);
  add_link_loss(cfgs, 1, 4, 200.0);
  add_link_loss(cfgs, 0, 3, 200.0);
  add_link_loss(cfgs, 0, 4, 200.0);
  ASSERT_FALSE(cfgs[1].neighbour(3)->reachable);
  VirtualAir air(cfgs, stream_options(5.0, 40.0));
  air.schedule_outage({2, 10'000'000'000, 14'000'000'000});
  const VirtualAirReport r = air.run();
  print("dead station 2, no way around", r);
  expect_exact_accounting(r);
  // Station 1 declares its only hop down, holds its queue (32 packets = 12.8 s of 2.5/s, longer
  // than the 4 s outage), probes, and delivers the backlog once station 2 is back.
  const auto changes = uplink_changes(r);
  ASSERT_GE(changes.size(), 2u);
  EXPECT_EQ(changes[0].station, 1);
  EXPECT_EQ(changes[0].to, -1);
  EXPECT_EQ(changes.back().station, 1);
  EXPECT_EQ(changes.back().to, 2);
  EXPECT_EQ(r.stream.duplicates, 0u);
  EXPECT_EQ(r.stream.in_flight, 0u);
  // What is lost is lost with a reason: the frames whose MAC gave up before the hop was
  // declared down, and channel-access failures while the backlog bursts out (XBee RN = 0).
  EXPECT_EQ(r.stream.missing, r.uplink_drops_total() + r.uplink_lost_in_dead_stations);
  EXPECT_LE(r.stream.missing, r.stream.sent / 20);
}

}  // namespace
}  // namespace ridanet::relay

namespace ridanet::relay {
namespace {

TEST(VirtualAir, DownlinkCommandsShareTheAirWithTheUplink) {
  VirtualAirOptions o = stream_options(5.0, 60.0);
  o.downlink_period_ns = 1'000'000'000;  // one 16-octet motor command a second
  VirtualAir air(derive_station_configs(pipe_string(5)), o);
  const VirtualAirReport r = air.run();
  print("uplink 5 Hz + downlink 1 Hz", r);
  expect_exact_accounting(r);
  EXPECT_EQ(r.downlink_sent, 59u);
  // Both directions lose a few frames to channel-access failures where the flows meet (XBee
  // RN = 0, 5 CCAs within ~4 ms of backoff); each is counted.
  EXPECT_EQ(r.downlink_delivered + r.downlink_drops, r.downlink_sent);
  EXPECT_GE(r.downlink_delivered, r.downlink_sent * 9 / 10);
  EXPECT_EQ(r.stream.missing, r.uplink_drops_total());
  EXPECT_GE(r.stream.delivered, r.stream.sent * 95 / 100);
  // The relays carried both: their downlink next hop is the station below.
  EXPECT_EQ(r.stations[2].next_hop_down, 1);
}

TEST(VirtualAir, ChargeUsedFollowsTheXbeeProCurrents) {
  // BHA of a clean 5-station string: 150 data frames of 105 octets on air (99 PSDU + 6), no
  // retries, in 65 s. XBee-PRO S1 datasheet: 215 mA transmitting, 55 mA receiving or idle.
  VirtualAir air(derive_station_configs(pipe_string(5)), stream_options(5.0, 60.0));
  const VirtualAirReport r = air.run();
  const StationCounters& bha = r.stations[0];
  ASSERT_EQ(bha.data_tx, 150u);
  ASSERT_EQ(bha.acks_tx, 0u);
  const double tx_s = 150 * 105 * 32e-6;
  const double total_s = 65.0;
  const double expected_c = tx_s * 0.215 + (total_s - tx_s) * 0.055;
  EXPECT_NEAR(bha.charge_used_c, expected_c, 1e-6 * expected_c);
}

}  // namespace
}  // namespace ridanet::relay

namespace ridanet::relay {
namespace {

std::string scenario_path(const char* name) {
  return std::string(RIDANET_SOURCE_DIR) + "/deploy/scenarios/" + name;
}

TEST(VirtualAir, ShippedFourAndAHalfInchScenarioCarriesItsStream) {
  // 11 stations, 27.42 m (three joints) apart, as `ridanet linkbudget` evaluates it.
  const Scenario s = load_scenario_file(scenario_path("drill-pipe-4.5in.toml"));
  const ChainBudget budget = evaluate_chain(s);
  ASSERT_TRUE(budget.connected);
  VirtualAirOptions o = stream_options(s.sample_rate_hz, 60.0);
  VirtualAir air(derive_station_configs(s), o);
  const VirtualAirReport r = air.run();
  print("drill-pipe-4.5in.toml", r);
  expect_exact_accounting(r);
  // The budget's end-to-end delivery probability (product over hops within the MAC retries).
  EXPECT_GE(static_cast<double>(r.stream.delivered),
            0.95 * budget.end_to_end_delivery * static_cast<double>(r.stream.sent));
}

TEST(VirtualAir, BelowCutoffPipeCarriesNothingAndSaysWhy) {
  // 3.5" drill pipe: below TE11 cutoff at 2.4 GHz, the link budget does not close one joint.
  const Scenario s = load_scenario_file(scenario_path("drill-pipe-3.5in.toml"));
  ASSERT_FALSE(evaluate_chain(s).connected);
  const auto cfgs = derive_station_configs(s);
  EXPECT_EQ(cfgs[0].neighbour(1), nullptr);  // not even heard
  VirtualAir air(cfgs, stream_options(5.0, 10.0));
  const VirtualAirReport r = air.run();
  expect_exact_accounting(r);
  EXPECT_EQ(r.stream.delivered, 0u);
  EXPECT_EQ(r.uplink_drops[static_cast<std::size_t>(DropReason::no_route)], r.stream.sent);
}

}  // namespace
}  // namespace ridanet::relay

namespace ridanet::relay {
namespace {

TEST(VirtualAir, SameSeedsSameRunOtherSeedsOtherRun) {
  auto run = [](std::uint64_t seed) {
    StationConfigOptions so;
    so.seed = seed;
    VirtualAirOptions o = stream_options(5.0, 10.0);
    o.saturate = true;
    VirtualAir air(derive_station_configs(pipe_string(4), so), o);
    return air.run();
  };
  const VirtualAirReport a = run(11);
  const VirtualAirReport b = run(11);
  const VirtualAirReport c = run(12);
  EXPECT_EQ(a.stream.delivered, b.stream.delivered);
  EXPECT_EQ(a.frames_on_air, b.frames_on_air);
  EXPECT_DOUBLE_EQ(a.stream.latency.p99_ms, b.stream.latency.p99_ms);
  for (std::size_t i = 0; i < a.stations.size(); ++i) {
    EXPECT_EQ(a.stations[i].cca_busy, b.stations[i].cca_busy);
    EXPECT_EQ(a.stations[i].retries, b.stations[i].retries);
  }
  // A saturated string is chaotic: another seed gives another realisation.
  EXPECT_NE(a.frames_on_air, c.frames_on_air);
}

}  // namespace
}  // namespace ridanet::relay
