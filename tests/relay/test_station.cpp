// One or two Station engines driven by hand: the timing of ACKs, ACK waits and retries against
// the constants of IEEE 802.15.4-2006 written out here, duplicate detection, half duplex, and
// the settlement contract (a guard and late delivery give the same outcome as instant air).
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "relay/mac_frame.hpp"
#include "relay/station.hpp"
#include "relay/station_config.hpp"
#include "relay/virtual_air.hpp"

namespace ridanet::relay {
namespace {

// Values from the standard (clause numbers in relay/phy_constants.hpp), in ns, not taken from
// the library: symbol 16 us, CCA 8 symbols, turnaround 12, ACK wait 54, octet 2 symbols.
constexpr TimeNs kSymbol = 16'000;
constexpr TimeNs kCca = 8 * kSymbol;
constexpr TimeNs kTurnaround = 12 * kSymbol;
constexpr TimeNs kAckWait = 54 * kSymbol;
constexpr TimeNs kOctet = 2 * kSymbol;

struct Recorder : StationSink {
  std::vector<AirFrame> frames;
  std::vector<std::pair<std::vector<std::uint8_t>, TimeNs>> delivered;
  std::vector<StationEvent> events;
  void transmit(const AirFrame& f) override { frames.push_back(f); }
  void deliver(Direction, std::span<const std::uint8_t> p, TimeNs t) override {
    delivered.emplace_back(std::vector<std::uint8_t>(p.begin(), p.end()), t);
  }
  void event(const StationEvent& e) override { events.push_back(e); }
};

// n stations of the default scenario, the radio alone (no UART): timings are pure 802.15.4.
std::vector<StationConfig> radio_only_stations(int n) {
  Scenario s = default_scenario();
  s.stations = n;
  StationConfigOptions o;
  o.uart = false;
  return derive_station_configs(s, o);
}

std::vector<StationConfig> two_stations() {
  return radio_only_stations(2);
}

// Runs a station alone until it has nothing left to do before `until`.
void run_alone(Station& st, Recorder& rec, TimeNs until) {
  while (st.next_event_ns() <= until) {
    const TimeNs t = st.next_event_ns();
    st.advance(t, t, rec);
  }
}

TEST(Station, DataFrameAckAndTimingFollowTheStandard) {
  auto cfgs = two_stations();
  Station bha(cfgs[0]);
  Station surface(cfgs[1]);
  Recorder rb;
  Recorder rs;
  const std::vector<std::uint8_t> payload(40, 0x5A);
  ASSERT_TRUE(bha.submit_uplink(0, payload));
  // A real-time caller with a 1 ms guard: the MAC starts at once (no air involved) ...
  constexpr TimeNs kGuard = 1'000'000;
  EXPECT_EQ(bha.next_wake_ns(kGuard), 0);
  EXPECT_FALSE(bha.next_event_needs_settlement());
  {
    Station probe = bha;  // a copy, so the run below starts from the same state
    Recorder scratch;
    probe.advance(0, -kGuard, scratch);
    // ... and the CCA ending at 128 us is decided once the air up to then is settled.
    EXPECT_EQ(probe.next_event_ns(), kCca);
    EXPECT_TRUE(probe.next_event_needs_settlement());
    EXPECT_EQ(probe.next_wake_ns(kGuard), kCca + kGuard);
    probe.advance(kCca + kGuard - 1, kCca - 1, scratch);
    EXPECT_TRUE(scratch.frames.empty());
    probe.advance(kCca + kGuard, kCca, scratch);
    ASSERT_EQ(scratch.frames.size(), 1u);
    EXPECT_EQ(scratch.frames[0].start_ns, kCca + kTurnaround);  // in the past by 808 us
  }
  // XBee RN = 0: macMinBE 0, so the first backoff is 0 units: CCA [0, 128 us), then turnaround.
  run_alone(bha, rb, 400'000);
  ASSERT_EQ(rb.frames.size(), 1u);
  const AirFrame& data = rb.frames[0];
  EXPECT_EQ(data.start_ns, kCca + kTurnaround);
  // 9 octets MHR (FC 2, seq 1, PAN 2, dst 2, src 2) + payload + 2 FCS, plus 6 of SHR/PHR.
  EXPECT_EQ(data.psdu.size(), 9u + payload.size() + 2u);
  EXPECT_EQ(data.airtime_ns, static_cast<TimeNs>(6 + data.psdu.size()) * kOctet);
  const MacDecodeResult d = decode_mac_frame(data.psdu);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.frame.dst_address, station_address(1));
  EXPECT_TRUE(d.frame.ack_request);

  surface.on_frame_heard(data);
  run_alone(surface, rs, data.end_ns());
  ASSERT_EQ(rs.delivered.size(), 1u);
  EXPECT_EQ(rs.delivered[0].first, payload);
  EXPECT_EQ(rs.delivered[0].second, data.end_ns());
  ASSERT_EQ(rs.frames.size(), 1u);
  const AirFrame& ack = rs.frames[0];
  EXPECT_EQ(ack.start_ns, data.end_ns() + kTurnaround);
  EXPECT_EQ(ack.airtime_ns, 11 * kOctet);  // 5-octet ACK MPDU + SHR/PHR
  const MacDecodeResult a = decode_mac_frame(ack.psdu);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a.frame.type, MacFrameType::ack);
  EXPECT_EQ(a.frame.sequence, d.frame.sequence);

  bha.on_frame_heard(ack);
  run_alone(bha, rb, 1'000'000'000);
  const StationCounters c = bha.counters(1'000'000'000);
  EXPECT_EQ(c.acks_rx, 1u);
  EXPECT_EQ(c.sent_ok, 1u);
  EXPECT_EQ(c.data_tx, 1u);
  EXPECT_EQ(c.drops_total(), 0u);
  EXPECT_EQ(surface.counters(1'000'000'000).acks_tx, 1u);
}

TEST(Station, NoAckMeansMacRetriesThenADropWithItsReason) {
  auto cfgs = two_stations();
  Station bha(cfgs[0]);
  Recorder rb;
  ASSERT_TRUE(bha.submit_uplink(0, std::vector<std::uint8_t>(20, 1)));
  run_alone(bha, rb, 10'000'000'000);
  // macMaxFrameRetries = 3 (XBee default): four transmissions of the same sequence.
  ASSERT_EQ(rb.frames.size(), 4u);
  for (std::size_t i = 1; i < rb.frames.size(); ++i) {
    EXPECT_EQ(rb.frames[i].psdu, rb.frames[0].psdu);
    // After each: the ACK wait (54 symbols), then a new CSMA (backoff >= 0, CCA, turnaround).
    EXPECT_GE(rb.frames[i].start_ns, rb.frames[i - 1].end_ns() + kAckWait + kCca + kTurnaround);
  }
  const StationCounters c = bha.counters(10'000'000'000);
  EXPECT_EQ(c.retries, 3u);
  EXPECT_EQ(c.drops[static_cast<std::size_t>(DropReason::retries_exhausted)], 1u);
  bool reported = false;
  for (const auto& e : rb.events) {
    reported |= e.kind == StationEventKind::drop && e.reason == DropReason::retries_exhausted;
  }
  EXPECT_TRUE(reported);
}

TEST(Station, RetransmissionAfterALostAckIsAckedButDeliveredOnce) {
  auto cfgs = two_stations();
  Station surface(cfgs[1]);
  Recorder rs;
  const MacFrame f =
      make_short_data_frame(StationConfig::kDefaultPanId, station_address(0), station_address(1),
                            77, true, std::vector<std::uint8_t>(30, 9));
  AirFrame air;
  air.station = 0;
  air.start_ns = 1'000'000;
  air.psdu = encode_mac_frame(f);
  air.airtime_ns = static_cast<TimeNs>(6 + air.psdu.size()) * kOctet;
  air.tx_power_dbm = cfgs[0].radio.tx_power_dbm;
  air.channel = cfgs[0].channel;
  surface.on_frame_heard(air);
  AirFrame again = air;
  again.start_ns = air.end_ns() + kAckWait + kCca + kTurnaround;  // the sender's retry
  surface.on_frame_heard(again);
  run_alone(surface, rs, 100'000'000);
  EXPECT_EQ(rs.delivered.size(), 1u);
  EXPECT_EQ(rs.frames.size(), 2u);  // both copies ACKed (the first ACK was "lost")
  EXPECT_EQ(surface.counters(100'000'000).duplicates_mac, 1u);
  // The same sequence long after the window is a new frame (e.g. the sender restarted).
  AirFrame later = air;
  later.start_ns = air.start_ns + 2 * cfgs[1].duplicate_window_ns;
  surface.on_frame_heard(later);
  run_alone(surface, rs, later.end_ns() + 1);
  EXPECT_EQ(rs.delivered.size(), 2u);
}

TEST(Station, NothingIsReceivedWhileTransmitting) {
  auto cfgs = two_stations();
  Station bha(cfgs[0]);
  Recorder rb;
  ASSERT_TRUE(bha.submit_uplink(0, std::vector<std::uint8_t>(60, 3)));
  run_alone(bha, rb, kCca + kTurnaround);  // its data frame is now on the air
  ASSERT_EQ(rb.frames.size(), 1u);
  // The surface "sends" a frame to the BHA overlapping the BHA's own transmission.
  const MacFrame f =
      make_short_data_frame(StationConfig::kDefaultPanId, station_address(1), station_address(0), 5,
                            true, std::vector<std::uint8_t>(10, 4));
  AirFrame air;
  air.station = 1;
  air.start_ns = rb.frames[0].start_ns + 100'000;
  air.psdu = encode_mac_frame(f);
  air.airtime_ns = static_cast<TimeNs>(6 + air.psdu.size()) * kOctet;
  air.tx_power_dbm = cfgs[1].radio.tx_power_dbm;
  air.channel = cfgs[1].channel;
  bha.on_frame_heard(air);
  run_alone(bha, rb, air.end_ns() + 1);
  const StationCounters c = bha.counters(air.end_ns() + 1);
  EXPECT_EQ(c.rx_half_duplex, 1u);
  EXPECT_EQ(c.rx_ok, 0u);
  EXPECT_TRUE(rb.delivered.empty());
}

// A caller like the DDS wiring: wall clock in ticks, each station advanced with settled =
// now - guard, every transmitted frame handed to the hearers `delay` after it was emitted.
struct GuardedString {
  std::vector<Station> stations;
  std::vector<StationConfig> cfgs;
  std::vector<Recorder> sinks;
  struct InTransit {
    TimeNs due;
    int to;
    AirFrame frame;
  };
  std::vector<InTransit> transit;
  StreamAccounting accounting;
  SyntheticSource source;
  explicit GuardedString(std::vector<StationConfig> c, const SyntheticStreamParams& p,
                         TimeNs loss_timeout)
      : cfgs(std::move(c)), sinks(cfgs.size()), accounting(p.stream_id, loss_timeout), source(p) {
    for (const auto& cfg : cfgs) stations.emplace_back(cfg, 0);
  }
  void run(TimeNs until, TimeNs source_until, TimeNs tick, TimeNs guard, TimeNs delay) {
    for (TimeNs now = 0; now <= until; now += tick) {
      for (std::size_t k = 0; k < transit.size();) {
        if (transit[k].due <= now) {
          stations[static_cast<std::size_t>(transit[k].to)].on_frame_heard(transit[k].frame);
          transit.erase(transit.begin() + static_cast<std::ptrdiff_t>(k));
        } else {
          ++k;
        }
      }
      while (source.next_ready_ns() <= now && source.next_ready_ns() < source_until) {
        SourcePacket p = source.take();
        accounting.on_sent(p.sequence, p.ready_ns);
        stations[0].submit_uplink(p.ready_ns, std::move(p.bytes));
      }
      for (std::size_t i = 0; i < stations.size(); ++i) {
        Recorder& r = sinks[i];
        const std::size_t before = r.frames.size();
        stations[i].advance(now, now - guard, r);
        for (std::size_t f = before; f < r.frames.size(); ++f) {
          for (const Neighbour& n : cfgs[i].neighbours) {
            transit.push_back({now + delay, n.index, r.frames[f]});
          }
        }
      }
      for (auto& [payload, t] : sinks.back().delivered) accounting.on_received(payload, t);
      sinks.back().delivered.clear();
    }
  }
};

TEST(Station, GuardAndLateDeliveryWithinTheTurnaroundGiveTheInstantAirOutcome) {
  Scenario s = default_scenario();
  s.stations = 4;
  const auto cfgs = derive_station_configs(s);
  VirtualAirOptions o;
  o.stream.sample_rate_hz = 40.0;
  o.source_duration_ns = 5'000'000'000;
  o.drain_ns = 1'000'000'000;
  VirtualAir air(cfgs, o);
  const VirtualAirReport instant = air.run();

  GuardedString g(cfgs, o.stream, o.loss_timeout_ns);
  // 1 ms guard; frames reach the other stations 150 us after they are emitted (less than the
  // 192 us turnaround between a CCA decision and the frame's first symbol: the lookahead).
  g.run(6'000'000'000 + 1'000'000, 5'000'000'000, 10'000, 1'000'000, 150'000);
  const StreamStats gs = g.accounting.stats(6'000'000'000);
  EXPECT_EQ(gs.sent, instant.stream.sent);
  EXPECT_EQ(gs.delivered, instant.stream.delivered);
  EXPECT_DOUBLE_EQ(gs.latency.p50_ms, instant.stream.latency.p50_ms);
  EXPECT_DOUBLE_EQ(gs.latency.max_ms, instant.stream.latency.max_ms);
  for (std::size_t i = 0; i < cfgs.size(); ++i) {
    const StationCounters a = g.stations[i].counters(6'000'000'000);
    const StationCounters& b = instant.stations[i];
    EXPECT_EQ(a.frames_tx, b.frames_tx) << "station " << i;
    EXPECT_EQ(a.retries, b.retries) << "station " << i;
    EXPECT_EQ(a.cca_busy, b.cca_busy) << "station " << i;
    EXPECT_EQ(a.rx_ok, b.rx_ok) << "station " << i;
    EXPECT_EQ(a.rx_late, 0u) << "station " << i;
  }
}

TEST(Station, FramesLaterThanTheLookaheadAreCountedAndStillReceived) {
  Scenario s = default_scenario();
  s.stations = 3;
  const auto cfgs = derive_station_configs(s);
  SyntheticStreamParams p;
  p.sample_rate_hz = 10.0;
  GuardedString g(cfgs, p, 5'000'000'000);
  // 1 ms guard, 800 us delivery: frames arrive after their start was settled.
  g.run(4'000'000'000, 3'000'000'000, 10'000, 1'000'000, 800'000);
  const StreamStats st = g.accounting.stats(4'000'000'000);
  std::uint64_t late = 0;
  for (const auto& station : g.stations) late += station.counters(4'000'000'000).rx_late;
  EXPECT_GT(late, 0u);
  EXPECT_EQ(st.sent, 15u);
  EXPECT_EQ(st.delivered, 15u);  // a light stream: no CCA ever needed the late frames
}

TEST(Station, GarbageFromTheAirNeverCrashesAndIsCounted) {
  auto cfgs = two_stations();
  Station surface(cfgs[1]);
  Recorder rs;
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<std::size_t> len(0, 127);
  TimeNs t = 0;
  for (int i = 0; i < 2000; ++i) {
    AirFrame f;
    f.station = 0;
    f.psdu.resize(len(rng));
    for (auto& b : f.psdu) b = static_cast<std::uint8_t>(byte(rng));
    f.start_ns = t;
    f.airtime_ns = static_cast<TimeNs>(6 + f.psdu.size()) * kOctet;
    f.tx_power_dbm = cfgs[0].radio.tx_power_dbm;
    f.channel = cfgs[0].channel;
    surface.on_frame_heard(f);
    t = f.end_ns() + 1'000'000;
    run_alone(surface, rs, t);
  }
  AirFrame impossible;
  impossible.station = 0;
  impossible.channel = cfgs[0].channel;
  impossible.psdu.assign(200, 0);
  impossible.airtime_ns = 1;
  surface.on_frame_heard(impossible);
  const StationCounters c = surface.counters(t);
  EXPECT_EQ(c.rx_malformed, 1u);
  // Random bytes almost never carry a valid CRC-16 FCS (2^-16 each): each is an FCS error,
  // too short, or filtered out by its destination field; nothing is delivered.
  EXPECT_EQ(c.rx_fcs_error + c.rx_sync_lost + c.overheard + c.rx_ok, 2000u);
  EXPECT_LE(c.rx_ok, 1u);
  EXPECT_TRUE(rs.delivered.empty());
}

TEST(Station, CorruptionTheFcsMissesIsCaughtByTheSurfaceCrc) {
  // A data frame whose MAC FCS is valid but whose IMU packet was corrupted before the FCS was
  // computed (what a 1-in-65536 FCS miss, or a relay MCU fault, looks like to the surface).
  auto cfgs = two_stations();
  Station surface(cfgs[1]);
  Recorder rs;
  SyntheticStreamParams p;
  const SyntheticSource src(p);
  std::vector<std::uint8_t> packet = src.packet_bytes(0);
  packet[30] ^= 0x04;
  const MacFrame f = make_short_data_frame(StationConfig::kDefaultPanId, station_address(0),
                                           station_address(1), 1, true, packet);
  AirFrame air;
  air.station = 0;
  air.start_ns = 0;
  air.psdu = encode_mac_frame(f);
  air.airtime_ns = static_cast<TimeNs>(6 + air.psdu.size()) * kOctet;
  air.tx_power_dbm = cfgs[0].radio.tx_power_dbm;
  air.channel = cfgs[0].channel;
  surface.on_frame_heard(air);
  run_alone(surface, rs, 1'000'000'000);
  ASSERT_EQ(rs.delivered.size(), 1u);  // the radio layer passed it up...
  StreamAccounting acc(p.stream_id, 1'000'000'000,
                       [&](std::uint32_t seq) { return src.packet_bytes(seq); });
  acc.on_sent(0, 0);
  acc.on_received(rs.delivered[0].first, rs.delivered[0].second);
  const StreamStats st = acc.stats(rs.delivered[0].second);
  EXPECT_EQ(st.corrupted_detected, 1u);  // ...the end-to-end CRC-32 did not
  EXPECT_EQ(st.delivered, 0u);
  EXPECT_EQ(st.undetected_corrupted, 0u);
}

// With every next hop's liveliness lost there is nothing to probe: the station holds its queue
// and sleeps (no event) until a neighbour's liveliness returns, then sends at once. (It used to
// reschedule its MAC 1 ns ahead for ever: a host spinning at 100 % CPU.)
TEST(Station, AllHopsWithoutLivelinessHoldTheQueueWithoutSpinning) {
  auto cfgs = two_stations();
  Station bha(cfgs[0]);
  Recorder rb;
  bha.set_neighbour_alive(1, false, 0);
  ASSERT_TRUE(bha.submit_uplink(0, std::vector<std::uint8_t>(40, 0x11)));
  int steps = 0;
  for (TimeNs t = 0; t <= 5'000'000'000 && steps < 1000; ++steps) {
    bha.advance(t, t, rb);
    const TimeNs next = bha.next_event_ns();
    if (next == kNever) break;
    t = std::max(t + 1, next);
  }
  EXPECT_LT(steps, 10) << "the MAC kept waking with nothing it could do";
  EXPECT_EQ(bha.next_event_ns(), kNever);
  EXPECT_TRUE(rb.frames.empty());
  EXPECT_EQ(bha.counters(5'000'000'000).queue_depth, 1u);
  bha.set_neighbour_alive(1, true, 5'000'000'000);
  run_alone(bha, rb, 5'100'000'000);
  ASSERT_FALSE(rb.frames.empty());
  EXPECT_GE(rb.frames.front().start_ns, 5'000'000'000);
}

// Derived promises tell a neighbour other than the next hop that no data frame reaches it before
// a route change, and none comes sooner than PromiseShape::reroute_ns after the first attempt
// to the hop in use (every transmission of a frame unanswered: airtime, ACK wait, CCA and
// turnaround, 802.15.4-2006 7.5.6.4). A BHA whose nearest hop never answers: its frames go to
// station 1 until two of them have failed (failures_before_reroute), then to station 2.
TEST(Station, ARouteChangeComesNoSoonerThanThePromisedReroute) {
  const auto cfgs = radio_only_stations(3);
  ASSERT_EQ(cfgs[0].route.failures_before_reroute, 2);
  Station bha(cfgs[0]);
  const PromiseShape before = bha.promise_shape(kNever, kNever);
  ASSERT_EQ(before.uplink_hop, 1);
  // Independent: 4 transmissions (macMaxFrameRetries 3), each the shortest data frame (11-octet
  // PSDU with the 6-octet PHY header: 17 octets), its ACK wait, a CCA and the turnaround.
  EXPECT_EQ(before.reroute_ns, 4 * (17 * kOctet + kAckWait + kCca + kTurnaround));
  Recorder rec;
  ASSERT_TRUE(bha.submit_uplink(0, std::vector<std::uint8_t>(20, 1)));
  ASSERT_TRUE(bha.submit_uplink(0, std::vector<std::uint8_t>(20, 2)));
  run_alone(bha, rec, 1'000'000'000);
  auto to = [&](const AirFrame& f) {
    return static_cast<std::uint16_t>(f.psdu[5] | (f.psdu[6] << 8));
  };
  std::vector<AirFrame> to_1;
  const AirFrame* to_2 = nullptr;
  for (const AirFrame& f : rec.frames) {
    if (to(f) == cfgs[1].address) to_1.push_back(f);
    if (to(f) == cfgs[2].address && !to_2) to_2 = &f;
  }
  ASSERT_EQ(to_1.size(), 8u) << "two frames, four transmissions each, to the silent hop";
  ASSERT_NE(to_2, nullptr) << "never routed around the silent hop";
  // The second frame's first attempt is the fifth transmission.
  EXPECT_GE(to_2->start_ns - to_1[4].start_ns, before.reroute_ns);
  EXPECT_EQ(bha.promise_shape(kNever, kNever).uplink_hop, -1)
      << "with a hop down a probe may go to it: any neighbour";
}

// The ACK a data frame on the air awaits, as the shape publishes it (relay/promise.hpp,
// AckExpectation): from the next hop, a turnaround after the frame's end (802.15.4-2006 7.5.6.4),
// with the frame's sequence number; once decoded the retry (the ACK wait, a CCA and the
// turnaround after the frame) is gone from the sender's own bounds, and what stays is the next
// queued frame's CSMA after the ACK, if there is one.
TEST(Station, ADataFrameOnTheAirPublishesTheAckItAwaits) {
  const auto cfgs = radio_only_stations(2);
  for (const int queued : {1, 2}) {
    Station bha(cfgs[0]);
    EXPECT_EQ(bha.promise_shape(kNever, kNever).ack.from, -1) << "nothing on the air yet";
    for (int k = 0; k < queued; ++k)
      ASSERT_TRUE(
          bha.submit_uplink(0, std::vector<std::uint8_t>(20, static_cast<std::uint8_t>(k))));
    Recorder rec;
    for (TimeNs t = 0; rec.frames.empty() && t < 1'000'000'000;) {
      bha.advance(t, t, rec);
      t = std::max(t + 1, bha.next_event_ns());
    }
    ASSERT_EQ(rec.frames.size(), 1u);
    const AirFrame& f = rec.frames.front();
    const PromiseShape s = bha.promise_shape(kNever, kNever);
    ASSERT_EQ(s.ack.from, 1) << queued;
    EXPECT_EQ(s.ack.start_ns, f.end_ns() + kTurnaround);
    EXPECT_EQ(s.ack.sequence, f.psdu[2]);
    EXPECT_EQ(s.ack.channel, cfgs[0].channel);
    EXPECT_LT(s.ack.min_tx_power_dbm, cfgs[1].radio.tx_power_dbm) << "the hop's ACK is certain";
    EXPECT_EQ(s.own.uplink_ns, f.end_ns() + kAckWait + kCca + kTurnaround) << "the retry";
    const TimeNs ack_end = s.ack.start_ns + 11 * kOctet;  // 5-octet ACK, 6-octet PHY header
    if (queued == 1) {
      EXPECT_FALSE(s.ack.in_flight);
      EXPECT_EQ(s.ack.own.uplink_ns, kNever);
    } else {
      EXPECT_TRUE(s.ack.in_flight);
      EXPECT_EQ(s.ack.own.uplink_ns, ack_end + kCca + kTurnaround);
    }
  }
}

}  // namespace
}  // namespace ridanet::relay
