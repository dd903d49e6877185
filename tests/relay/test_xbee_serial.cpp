// The MCU <-> XBee serial link as a resource (relay/xbee_serial.hpp, relay/station.cpp). Every
// expected figure is written out here from the XBee 802.15.4 manual (90000982: API frame
// layout, escaping, DI buffer 202 bytes, CTS 17 bytes from full / 34 bytes free) and 8N1 at the
// baud rate, not taken from the code under test.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

#include "relay/station.hpp"
#include "relay/station_config.hpp"
#include "relay/virtual_air.hpp"
#include "relay/xbee_serial.hpp"

namespace ridanet::relay {
namespace {

constexpr double kBaud = 115200.0;
// 8N1: 10 bits an octet -> 86 806 ns at 115 200 baud (rounded to the ns, as the engine keeps it).
constexpr TimeNs kOctet115k_ns = 86'806;
// TX16 request (manual, "TX Request: 16-bit address"): 0x7E, length (2), API id 0x01, frame
// id, destination (2), options, RF data, checksum.
constexpr std::size_t kTx16Overhead = 1 + 2 + 1 + 1 + 2 + 1 + 1;
// IEEE 802.15.4-2006: CCA 8 symbols, turnaround 12 symbols, 16 us a symbol.
constexpr TimeNs kCcaPlusTurnaround_ns = (8 + 12) * 16'000;

struct Recorder : StationSink {
  std::vector<AirFrame> frames;
  std::vector<TimeNs> delivered_at;
  std::vector<StationEvent> events;
  void transmit(const AirFrame& f) override { frames.push_back(f); }
  void deliver(Direction, std::span<const std::uint8_t>, TimeNs t) override {
    delivered_at.push_back(t);
  }
  void event(const StationEvent& e) override { events.push_back(e); }
};

std::vector<StationConfig> two_stations(double baud, XbeeApiMode mode = XbeeApiMode::unescaped) {
  Scenario s = default_scenario();
  s.stations = 2;
  s.uart_baud = static_cast<int>(baud);
  StationConfigOptions o;
  o.serial.api_mode = mode;
  o.queue_capacity = 64;
  auto cfgs = derive_station_configs(s, o);
  for (auto& c : cfgs) c.ack = false;  // no ACK wait: the air side is a fixed cycle
  return cfgs;
}

void run_alone(Station& st, Recorder& rec, TimeNs until) {
  while (st.next_event_ns() <= until) {
    const TimeNs t = st.next_event_ns();
    st.advance(t, t, rec);
  }
}

TEST(XbeeSerial, OctetTimeIsTenBitsAtTheBaudRate) {
  EXPECT_EQ(uart_octet_ns(kBaud), kOctet115k_ns);
  EXPECT_EQ(uart_octet_ns(9600.0), 1'041'667);
  EXPECT_EQ(two_stations(kBaud)[0].uart_octet_ns, kOctet115k_ns);
}

TEST(XbeeSerial, BackToBackFramesTakeNTimesTheirSerialTime) {
  // 10 TX16 requests of 88 octets handed to the BHA's MCU at once. The radio drains a frame
  // (CCA + turnaround + 105 octets on air, ~3.7 ms) faster than the UART writes the next
  // (97 octets, 8.42 ms), so CTS never holds and frame k reaches the air at
  // (k + 1) x 97 octet times + CCA + turnaround (RN = 0: first backoff 0).
  auto cfgs = two_stations(kBaud);
  Station bha(cfgs[0]);
  Recorder rec;
  constexpr int kFrames = 10;
  const std::vector<std::uint8_t> payload(88, 0x55);  // nothing to escape
  for (int k = 0; k < kFrames; ++k) ASSERT_TRUE(bha.submit_uplink(0, payload));
  run_alone(bha, rec, 1'000'000'000);
  ASSERT_EQ(rec.frames.size(), static_cast<std::size_t>(kFrames));
  const TimeNs frame_ns = static_cast<TimeNs>(kTx16Overhead + payload.size()) * kOctet115k_ns;
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(rec.frames[static_cast<std::size_t>(k)].start_ns,
              (k + 1) * frame_ns + kCcaPlusTurnaround_ns)
        << "frame " << k;
  }
  const StationCounters c = bha.counters(1'000'000'000);
  EXPECT_EQ(c.uart_in_frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(c.uart_in_octets, static_cast<std::uint64_t>(kFrames) * (kTx16Overhead + 88));
  EXPECT_EQ(c.uart_in_busy_ns, kFrames * frame_ns);
  EXPECT_EQ(c.cts_holds, 0u);
  // Every TX request got its TX status (7 octets: 7E 00 03 89 id status checksum) back.
  EXPECT_EQ(c.tx_status_frames, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(c.uart_out_octets, static_cast<std::uint64_t>(kFrames) * 7u);
}

TEST(XbeeSerial, FlowControlledSenderNeverOverflowsTheDiBuffer) {
  // At 1 Mbaud the MCU writes a 97-octet frame in 0.97 ms, faster than the radio sends one, so
  // the DI buffer fills: the MCU must stop at CTS (202 - 17 = 185 octets in the buffer) and
  // resume once 34 octets are free. The engine throws if the buffer ever held more than 202.
  auto cfgs = two_stations(1'000'000.0);
  Station bha(cfgs[0]);
  Recorder rec;
  constexpr int kFrames = 40;
  const std::vector<std::uint8_t> payload(88, 0x55);
  for (int k = 0; k < kFrames; ++k) ASSERT_TRUE(bha.submit_uplink(0, payload));
  std::size_t max_fill = 0;
  bool saw_cts_low = false;
  EXPECT_NO_THROW({
    while (bha.next_event_ns() <= 2'000'000'000) {
      const TimeNs t = bha.next_event_ns();
      bha.advance(t, t, rec);
      max_fill = std::max(max_fill, bha.di_fill_octets());
      saw_cts_low = saw_cts_low || !bha.cts_asserted();
      ASSERT_LE(bha.di_fill_octets(), 202u);
      // CTS low exactly while the buffer is within 17 octets of full, or not yet 34 free.
      if (bha.di_fill_octets() >= 202 - 17) {
        ASSERT_FALSE(bha.cts_asserted());
      }
      if (bha.di_fill_octets() <= 202 - 34) {
        ASSERT_TRUE(bha.cts_asserted());
      }
    }
  });
  const StationCounters c = bha.counters(2'000'000'000);
  std::printf("DI high water %zu octets, CTS holds %llu\n", c.di_high_water_octets,
              static_cast<unsigned long long>(c.cts_holds));
  EXPECT_EQ(rec.frames.size(), static_cast<std::size_t>(kFrames));  // nothing lost
  EXPECT_TRUE(saw_cts_low);
  EXPECT_GT(c.cts_holds, 0u);
  EXPECT_EQ(c.di_high_water_octets, 202u - 17u);  // the sender stopped at the threshold
  EXPECT_EQ(max_fill, 202u - 17u);
}

// Octets of a TX16 request on the wire in API mode 2, counted from the manual's rule: every
// byte after the delimiter that is 0x7E, 0x7D, 0x11 or 0x13 becomes two.
std::size_t escaped_tx16_octets(std::uint8_t frame_id, std::uint16_t dst,
                                const std::vector<std::uint8_t>& rf) {
  const std::size_t len = 5 + rf.size();
  std::vector<std::uint8_t> after{
      static_cast<std::uint8_t>(len >> 8), static_cast<std::uint8_t>(len & 0xFF), 0x01, frame_id,
      static_cast<std::uint8_t>(dst >> 8), static_cast<std::uint8_t>(dst & 0xFF), 0x00};
  after.insert(after.end(), rf.begin(), rf.end());
  unsigned sum = 0;
  for (std::size_t i = 2; i < after.size(); ++i) sum += after[i];
  after.push_back(static_cast<std::uint8_t>(0xFFu - (sum & 0xFFu)));
  std::size_t n = 1;
  for (std::uint8_t b : after) n += (b == 0x7E || b == 0x7D || b == 0x11 || b == 0x13) ? 2 : 1;
  return n;
}

TEST(XbeeSerial, EscapingLengthensTheFrameOnTheWireAsTheManualSays) {
  // A payload of 20 x 0x7E, 20 x 0x7D, 20 x 0x11, 20 x 0x13 and 8 x 0x00.
  std::vector<std::uint8_t> rf;
  for (int b : {0x7E, 0x7D, 0x11, 0x13}) rf.insert(rf.end(), 20, static_cast<std::uint8_t>(b));
  rf.insert(rf.end(), 8, 0x00);
  XbeeTx16Request req;
  req.frame_id = 1;
  req.destination = 2;
  req.rf_data = rf;
  const XbeeApiFrame f = to_api_frame(req);
  EXPECT_EQ(api_frame_wire_octets(f, XbeeApiMode::unescaped), kTx16Overhead + 88);
  EXPECT_EQ(api_frame_wire_octets(f, XbeeApiMode::escaped), escaped_tx16_octets(1, 2, rf));
  EXPECT_GE(api_frame_wire_octets(f, XbeeApiMode::escaped), kTx16Overhead + 88 + 80);

  // ... and the station's UART takes that much longer per frame: the first frame reaches the
  // air after its escaped length in octet times (frame id 1, destination = station 1's 0x0002).
  auto cfgs = two_stations(kBaud, XbeeApiMode::escaped);
  Station bha(cfgs[0]);
  Recorder rec;
  ASSERT_TRUE(bha.submit_uplink(0, rf));
  run_alone(bha, rec, 1'000'000'000);
  ASSERT_EQ(rec.frames.size(), 1u);
  const auto octets = static_cast<TimeNs>(escaped_tx16_octets(1, 0x0002, rf));
  EXPECT_EQ(rec.frames[0].start_ns, octets * kOctet115k_ns + kCcaPlusTurnaround_ns);
}

TEST(XbeeSerial, ReceivedPacketsLeaveTheModuleOneAfterAnotherAtTheBaudRate) {
  // One hop, 20 packets handed in at once: the surface's RX16 indicators (0x7E, length 2,
  // 0x81, source 2, RSSI, options, data, checksum = 9 + 88 octets) queue on its line out, so
  // deliveries are spaced by at least 97 octet times, and the BHA's line in spaces frames the
  // same way (both ends at 115 200 baud). No packet is lost in a serial buffer.
  Scenario s = default_scenario();
  s.stations = 2;
  VirtualAirOptions o;
  o.saturate = true;
  o.source_duration_ns = 2'000'000'000;
  o.drain_ns = 0;
  VirtualAir air(derive_station_configs(s), o);
  const VirtualAirReport r = air.run();
  ASSERT_GT(r.stream.delivered, 100u);
  EXPECT_EQ(r.uplink_drops_total(), 0u);
  const StationCounters& surface = r.stations[1];
  EXPECT_EQ(surface.uart_out_frames, r.stream.delivered);
  EXPECT_EQ(surface.uart_out_octets, r.stream.delivered * 97u);
  // Goodput cannot exceed what one UART carries: 88 payload octets per 97 octet times.
  const double uart_limit_bps = 88.0 * 8.0 / (97.0 * static_cast<double>(kOctet115k_ns) * 1e-9);
  const double goodput =
      static_cast<double>(r.stream.delivered_payload_octets) * 8.0 / 2.0;  // over the 2 s source
  std::printf("one hop saturated: %.0f b/s, UART limit %.0f b/s\n", goodput, uart_limit_bps);
  EXPECT_LE(goodput, uart_limit_bps * 1.001);
  EXPECT_GE(goodput, uart_limit_bps * 0.95);
}

TEST(XbeeSerial, TransparentModeCarriesThePayloadAloneWithNoTxStatus) {
  // AP = 0 (manuals 90000982 / 90000991, "Transparent operation"): the UART carries the RF data
  // as it is, with no API framing and no TX status. 10 packets of 88 octets: frame k reaches
  // the air after (k + 1) x 88 octet times + CCA + turnaround, against (k + 1) x 97 in API mode.
  Scenario s = default_scenario();
  s.stations = 2;
  s.uart_baud = static_cast<int>(kBaud);
  StationConfigOptions o;
  ASSERT_TRUE(set_xbee_ap(o.serial, 0));
  EXPECT_FALSE(set_xbee_ap(o.serial, 3));
  o.queue_capacity = 64;
  auto cfgs = derive_station_configs(s, o);
  for (auto& c : cfgs) c.ack = false;
  Station bha(cfgs[0]);
  Recorder rec;
  constexpr int kFrames = 10;
  const std::vector<std::uint8_t> payload(88, 0x7E);  // a delimiter byte: nothing is escaped
  for (int k = 0; k < kFrames; ++k) ASSERT_TRUE(bha.submit_uplink(0, payload));
  run_alone(bha, rec, 1'000'000'000);
  ASSERT_EQ(rec.frames.size(), static_cast<std::size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    EXPECT_EQ(rec.frames[static_cast<std::size_t>(k)].start_ns,
              (k + 1) * 88 * kOctet115k_ns + kCcaPlusTurnaround_ns)
        << "frame " << k;
  }
  const StationCounters c = bha.counters(1'000'000'000);
  EXPECT_EQ(c.uart_in_octets, static_cast<std::uint64_t>(kFrames) * 88u);
  EXPECT_EQ(c.tx_status_frames, 0u);
  EXPECT_EQ(c.uart_out_octets, 0u);
}

TEST(XbeeSerial, DigiMeshCtsFollowsTheFlowControlThreshold) {
  // DigiMesh 2.4 (90000991, FT): CTS goes high with FT = 0xBE = 190 bytes in the serial receive
  // buffer and low again once fewer than FT - 16 = 174 are. At 1 Mbaud the MCU outruns the air,
  // so the BHA's buffer reaches the threshold and no further.
  Scenario s = default_scenario();
  s.stations = 2;
  s.uart_baud = 1'000'000;
  StationConfigOptions o;
  o.firmware = Firmware::digimesh;
  o.queue_capacity = 64;
  fit_scenario_to_firmware(s, o.firmware);
  auto cfgs = derive_station_configs(s, o);
  EXPECT_EQ(cfgs[0].serial.cts_high_fill(), 190u);
  EXPECT_EQ(cfgs[0].serial.cts_resume_fill(), 173u);
  Station bha(cfgs[0]);
  Recorder rec;
  const std::vector<std::uint8_t> payload(70, 0x55);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(bha.submit_uplink(0, payload));
  bool saw_cts_low = false;
  while (bha.next_event_ns() <= 200'000'000) {
    const TimeNs t = bha.next_event_ns();
    bha.advance(t, t, rec);
    saw_cts_low = saw_cts_low || !bha.cts_asserted();
    ASSERT_LE(bha.di_fill_octets(), 190u);
    if (bha.di_fill_octets() >= 190) {
      ASSERT_FALSE(bha.cts_asserted());
    }
    if (bha.di_fill_octets() < 174) {
      ASSERT_TRUE(bha.cts_asserted());
    }
  }
  EXPECT_TRUE(saw_cts_low);
  EXPECT_EQ(bha.counters(200'000'000).di_high_water_octets, 190u);
}

// A submission's promise (relay/conservative_station.hpp, Submitter::min_payload_octets):
// with its size known, no frame can follow it before its TX16 request (the manual's 9 octets
// around the payload) has crossed the UART, then a CCA and the turnaround; unknown, before an
// empty request has. The engine's first frame after the submission keeps that bound, and with
// nothing else going on it starts exactly there when the backoff draws no slot.
TEST(XbeeSerial, SubmissionOfAKnownSizePromisesItsSerialTime) {
  const auto cfgs = two_stations(kBaud);
  const TimeNs at = 1'000'000;
  const std::size_t n = 88;
  Station idle(cfgs[0], 0);
  const TimeNs known = idle.promise_shape(at, kNever, n).own.uplink_ns;
  EXPECT_EQ(known,
            at + static_cast<TimeNs>(kTx16Overhead + n) * kOctet115k_ns + kCcaPlusTurnaround_ns);
  EXPECT_EQ(idle.promise_shape(at, kNever).own.uplink_ns,
            at + static_cast<TimeNs>(kTx16Overhead) * kOctet115k_ns + kCcaPlusTurnaround_ns);
  int exact = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    StationConfig c = cfgs[0];
    c.seed = seed;
    Station st(c, 0);
    Recorder rec;
    ASSERT_TRUE(st.submit_uplink(at, std::vector<std::uint8_t>(n, 0x5A)));
    run_alone(st, rec, at + 50'000'000);
    ASSERT_FALSE(rec.frames.empty());
    EXPECT_GE(rec.frames.front().start_ns, known) << "seed " << seed;
    exact += rec.frames.front().start_ns == known;
  }
  // macMinBE 3: no backoff slot with probability 1/8 (802.15.4-2006 7.5.1.4).
  EXPECT_GT(exact, 0) << "the bound is never reached: it may be too low to be useful";
}

}  // namespace
}  // namespace ridanet::relay
