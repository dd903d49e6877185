// Conservative synchronisation without DDS: N ConservativeStations that see each other only
// through per-sender FIFO channels, delivered and stepped in a random order with random delays,
// must give exactly what the in-process virtual air gives (relay/virtual_air.hpp, where every
// frame is known the instant it is sent) - every counter of every station and the surface's
// stream - and no station may ever break a promise it published. The virtual air is the
// second implementation here: it has no promises, no settlement beyond "now".
#include <gtest/gtest.h>

#include <deque>
#include <optional>
#include <random>
#include <variant>

#include "relay/chain_budget.hpp"
#include "relay/conservative_station.hpp"
#include "relay/scenario.hpp"
#include "relay/station_config.hpp"
#include "relay/stream_accounting.hpp"
#include "relay/synthetic_source.hpp"
#include "relay/virtual_air.hpp"

namespace ridanet::relay {
namespace {

// The BHA's synthetic stream, handed in at each packet's ready time (as the virtual air does).
class SourceSubmitter final : public Submitter {
 public:
  SourceSubmitter(const SyntheticStreamParams& p, TimeNs duration_ns, StreamAccounting& acc)
      : source_(p), duration_ns_(duration_ns), acc_(acc) {}
  TimeNs earliest_submit_ns() const override {
    const TimeNs t = source_.next_ready_ns();
    return t < duration_ns_ ? t : kNever;
  }
  void submit_due(TimeNs at_ns, Station& engine) override {
    SourcePacket p = source_.take();
    ASSERT_EQ(p.ready_ns, at_ns);
    acc_.on_sent(p.sequence, p.ready_ns, p.bytes.size());
    engine.submit_uplink(at_ns, std::move(p.bytes));
  }
  Direction direction() const override { return Direction::uplink; }
  std::size_t min_payload_octets() const override { return source_.packet_octets(); }

 private:
  SyntheticSource source_;
  TimeNs duration_ns_;
  StreamAccounting& acc_;
};

// One sample on the air topic: a frame, a promise alone, or a frame with the promise that
// follows it (the last frame of a step carries it, as the DDS host sends them).
struct FrameWithPromise {
  AirFrame frame;
  PromiseMessage promise;
};
using Message = std::variant<AirFrame, PromiseMessage, FrameWithPromise>;

struct Collect final : StationSink {
  std::vector<AirFrame> frames;
  StreamAccounting* acc = nullptr;
  void transmit(const AirFrame& f) override { frames.push_back(f); }
  void deliver(Direction d, std::span<const std::uint8_t> payload, TimeNs t) override {
    if (d == Direction::uplink && acc) acc->on_received(payload, t);
  }
  void event(const StationEvent&) override {}
};

struct Outcome {
  StreamStats stream;
  std::vector<StationCounters> stations;
  std::uint64_t promise_messages = 0;
  std::uint64_t for_need = 0;  // of them: a need, a waiting neighbour, a leap (the rest: first)
  std::uint64_t for_waiter = 0;
  std::uint64_t for_leap = 0;
  std::uint64_t frames = 0;
  std::uint64_t violations = 0;
  std::uint64_t acks_assumed = 0;  // ConservativeCounters::acks_assumed, over the stations
};

// A station killed and restarted into the running string (paced runs only): dead from
// kill_ns on (nothing more from it, nothing to it), its neighbours told a lease later (after
// everything it sent has reached them, as DDS's reliable air delivers it within the lease),
// started again at restart_ns as the relay host does: two join horizons and a delivery margin
// past the pace. `discovered`: its neighbours are present to it from its start (matched while
// it waited), else only once their first message (a keep-alive: each sends one at the restart)
// reaches it, and it takes no step before it has heard every one (the host's rejoin wait).
struct Restart {
  std::size_t victim = 2;
  TimeNs kill_ns = 0;
  TimeNs lease_ns = 0;
  TimeNs restart_ns = 0;
  bool discovered = true;
};
constexpr TimeNs kJoinDeliveryMargin_ns = 50'000'000;  // station_host.cpp's, at time scale 1

// Liveliness that flaps (a starved process whose samples stop for a lease, then come again): now
// and then a station counts a live neighbour gone, and takes it back with that neighbour's next
// message, as the DDS host does. Outcomes then differ from the virtual air (decisions go ahead
// without the neighbour), but no promise may break and no frame may come late.
// A freeze (SIGSTOP, a starved process) is one station that takes no step and whose messages
// stay in their channels for `freeze_rounds` rounds: its neighbours count it gone at the start,
// and it counts every neighbour gone when it thaws (its own leases ran out meanwhile).
struct Flaps {
  std::uint64_t seed = 0;
  unsigned one_in = 0;         // a loss on about one round in this many
  unsigned freeze_one_in = 0;  // a freeze on about one round in this many (0: none)
  int freeze_rounds = 2000;
};

// Runs the string with every station its own ConservativeStation; `pace_step_ns` > 0 paces
// them like a wall clock (pace real), 0 lets them run as fast as promises allow (pace max).
// `saturate_packets`: instead of the stream's schedule, the BHA's engine takes that many
// packets whenever its MCU queue has room (Station::set_uplink_feed), as Digi's throughput test.
Outcome run_conservative(const std::vector<StationConfig>& cfgs, const SyntheticStreamParams& sp,
                         TimeNs duration_ns, std::uint64_t shuffle_seed, TimeNs pace_step_ns,
                         std::optional<std::uint64_t> saturate_packets = std::nullopt,
                         const Restart* restart = nullptr, const Flaps* flaps = nullptr) {
  const std::size_t n = cfgs.size();
  StreamAccounting acc(
      sp.stream_id, saturate_packets ? duration_ns : 5'000'000'000,
      [expected = SyntheticSource(sp)](std::uint32_t seq) { return expected.packet_bytes(seq); });
  SourceSubmitter bha(sp, duration_ns, acc);
  std::vector<std::unique_ptr<ConservativeStation>> st;
  for (std::size_t i = 0; i < n; ++i) {
    st.push_back(std::make_unique<ConservativeStation>(
        cfgs[i], 0, duration_ns, i == 0 && !saturate_packets ? &bha : nullptr));
    for (const Neighbour& nb : cfgs[i].neighbours) st[i]->set_present(nb.index, true, 0);
  }
  SyntheticSource feed_source(sp);
  if (saturate_packets)
    st[0]->engine().set_uplink_feed(
        [&](TimeNs at_ns) -> std::optional<std::vector<std::uint8_t>> {
          if (at_ns >= duration_ns || feed_source.next_sequence() >= *saturate_packets)
            return std::nullopt;
          SourcePacket p = feed_source.take();
          acc.on_sent(p.sequence, at_ns, p.bytes.size());
          return std::move(p.bytes);
        },
        0);
  // channel[from][to]: what `to` has not been handed yet of what `from` sent, in order.
  std::vector<std::vector<std::deque<Message>>> ch(n, std::vector<std::deque<Message>>(n));
  std::vector<Collect> sinks(n);
  sinks[n - 1].acc = &acc;
  std::mt19937_64 rng(shuffle_seed);
  Outcome out;
  // The restart's course: 0 alive, 1 dead, 2 dead and its neighbours told, 3 restarted.
  int phase = 0;
  std::vector<bool> told_back(n, false);   // neighbour j has heard the restarted station
  std::vector<bool> heard_back(n, false);  // the restarted station has heard neighbour j
  std::unique_ptr<ConservativeStation> retired;
  std::vector<std::vector<bool>> lost(n, std::vector<bool>(n, false));  // lost[to][from]
  std::mt19937_64 flap_rng(flaps ? flaps->seed : 0);
  auto dead = [&](std::size_t i) { return restart && i == restart->victim && phase == 1; };
  auto send = [&](std::size_t i, bool force) {
    auto& s = *st[i];
    const bool frames = !sinks[i].frames.empty();
    auto m = s.take_message(force || frames);
    for (const Neighbour& nb : cfgs[i].neighbours) {
      if (restart && phase >= 1 && phase <= 2 &&
          static_cast<std::size_t>(nb.index) == restart->victim)
        continue;  // a dead station hears nothing
      auto& q = ch[i][static_cast<std::size_t>(nb.index)];
      const std::size_t nf = sinks[i].frames.size();
      for (std::size_t k = 0; k < nf; ++k) {
        if (k + 1 == nf && m)
          q.emplace_back(FrameWithPromise{sinks[i].frames[k], *m});
        else
          q.emplace_back(sinks[i].frames[k]);
      }
      if (m && nf == 0) q.emplace_back(*m);
    }
    if (m && frames) s.note_attached();
    sinks[i].frames.clear();
  };
  TimeNs pace = pace_step_ns > 0 ? 0 : kNever;
  std::size_t frozen = 0;
  int freeze_left = 0;
  auto frozen_for = [&](std::size_t i) { return freeze_left > 0 && i == frozen; };
  auto lose = [&](std::size_t to, std::size_t from) {
    if (lost[to][from]) return;
    lost[to][from] = true;
    st[to]->set_present(static_cast<int>(from), false, pace);
  };
  for (std::size_t i = 0; i < n; ++i) send(i, true);
  auto hand = [&](std::size_t from, std::size_t to, const Message& msg) {
    std::visit(
        [&](const auto& m) {
          using T = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<T, AirFrame>) {
            st[to]->on_frame(m);
          } else if constexpr (std::is_same_v<T, PromiseMessage>) {
            st[to]->on_promise(m);
          } else {
            st[to]->on_frame(m.frame);
            st[to]->on_promise(m.promise);
          }
        },
        msg);
    if (flaps && lost[to][from] && !std::holds_alternative<AirFrame>(msg)) {
      lost[to][from] = false;
      st[to]->set_present(static_cast<int>(from), true, pace);
    }
    // Its liveliness comes back with its first message (the host's DDS event).
    if (restart && phase == 3 && from == restart->victim && !told_back[to]) {
      told_back[to] = true;
      st[to]->set_present(static_cast<int>(from), true, pace);
    }
    if (restart && phase == 3 && to == restart->victim) heard_back[from] = true;
  };
  auto waits_to_hear = [&](std::size_t i) {
    if (!restart || phase != 3 || i != restart->victim || restart->discovered) return false;
    for (const Neighbour& nb : cfgs[i].neighbours)
      if (!heard_back[static_cast<std::size_t>(nb.index)]) return true;
    return false;
  };
  auto follow_restart = [&] {
    if (!restart) return;
    const std::size_t v = restart->victim;
    if (phase == 0 && pace >= restart->kill_ns) {
      phase = 1;
      for (std::size_t j = 0; j < n; ++j) ch[j][v].clear();
    } else if (phase == 1 && pace >= restart->kill_ns + restart->lease_ns) {
      phase = 2;
      for (const Neighbour& nb : cfgs[v].neighbours) {
        const auto j = static_cast<std::size_t>(nb.index);
        for (; !ch[v][j].empty(); ch[v][j].pop_front()) hand(v, j, ch[v][j].front());
        st[j]->set_present(static_cast<int>(v), false, pace);
      }
    } else if (phase == 2 && pace >= restart->restart_ns) {
      phase = 3;
      const TimeNs t0 = pace + 2 * kJoinHorizon_ns + kJoinDeliveryMargin_ns;
      retired = std::move(st[v]);
      st[v] = std::make_unique<ConservativeStation>(cfgs[v], t0, duration_ns);
      // Its first message follows what it knows: at once when it knows its neighbours, after
      // its first step (which waits to hear them) when it does not.
      if (restart->discovered) {
        for (const Neighbour& nb : cfgs[v].neighbours) st[v]->set_present(nb.index, true, t0);
        send(v, true);
      }
      for (const Neighbour& nb : cfgs[v].neighbours) send(static_cast<std::size_t>(nb.index), true);
    }
  };
  for (std::uint64_t round = 0; round < 50'000'000; ++round) {
    follow_restart();
    if (flaps && flap_rng() % flaps->one_in == 0) {
      const std::size_t to = flap_rng() % n;
      const auto& nbs = cfgs[to].neighbours;
      lose(to, static_cast<std::size_t>(nbs[flap_rng() % nbs.size()].index));
    }
    if (freeze_left > 0 && --freeze_left == 0) {
      for (const Neighbour& nb : cfgs[frozen].neighbours)
        lose(frozen, static_cast<std::size_t>(nb.index));
    }
    if (flaps && flaps->freeze_one_in > 0 && freeze_left == 0 &&
        flap_rng() % flaps->freeze_one_in == 0) {
      frozen = flap_rng() % n;
      freeze_left = flaps->freeze_rounds;
      for (const Neighbour& nb : cfgs[frozen].neighbours)
        lose(static_cast<std::size_t>(nb.index), frozen);
    }
    bool all_done = true;
    for (auto& s : st) all_done = all_done && s->finished();
    if (all_done) break;
    // Pick a random non-empty channel and hand over a random number of its messages, or step a
    // random station.
    const std::size_t from = rng() % n;
    const std::size_t to = rng() % n;
    auto& q = ch[from][to];
    if (!q.empty() && rng() % 2 == 0 && !frozen_for(from) && !frozen_for(to)) {
      const std::size_t k = 1 + rng() % q.size();
      for (std::size_t j = 0; j < k; ++j) {
        hand(from, to, q.front());
        q.pop_front();
      }
      continue;
    }
    if (frozen_for(to)) continue;
    if (dead(to) || (restart && phase == 2 && to == restart->victim) || waits_to_hear(to)) continue;
    st[to]->step(pace, sinks[to]);
    send(to, false);
    if (pace_step_ns > 0 && rng() % 64 == 0) pace = std::min(duration_ns, pace + pace_step_ns);
  }
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(st[i]->finished())
        << "station " << i << " stalled at " << st[i]->decided_ns() << " ns, waiting for "
        << st[i]->own_need_ns() << " ns, held back by " << st[i]->holding_back().value_or(-1);
    out.stations.push_back(st[i]->engine().counters(duration_ns));
    out.promise_messages += st[i]->counters().promise_messages;
    out.for_need += st[i]->counters().messages_for_need;
    out.for_waiter += st[i]->counters().messages_for_waiter;
    out.for_leap += st[i]->counters().messages_for_leap;
    out.frames += st[i]->counters().frames_sent;
    out.violations += st[i]->counters().promise_violations;
    out.acks_assumed += st[i]->counters().acks_assumed;
  }
  if (retired) out.violations += retired->counters().promise_violations;
  out.stream = acc.stats(duration_ns);
  return out;
}

void expect_equal(const VirtualAirReport& v, const Outcome& c) {
  EXPECT_EQ(c.violations, 0u);
  EXPECT_EQ(c.stream.sent, v.stream.sent);
  EXPECT_EQ(c.stream.delivered, v.stream.delivered);
  EXPECT_EQ(c.stream.missing, v.stream.missing);
  EXPECT_EQ(c.stream.in_flight, v.stream.in_flight);
  EXPECT_EQ(c.stream.corrupted_detected, v.stream.corrupted_detected);
  EXPECT_DOUBLE_EQ(c.stream.latency.p50_ms, v.stream.latency.p50_ms);
  EXPECT_DOUBLE_EQ(c.stream.latency.p99_ms, v.stream.latency.p99_ms);
  ASSERT_EQ(c.stations.size(), v.stations.size());
  for (std::size_t i = 0; i < c.stations.size(); ++i) {
    const StationCounters& a = c.stations[i];
    const StationCounters& b = v.stations[i];
    EXPECT_EQ(a.frames_tx, b.frames_tx) << "station " << i;
    EXPECT_EQ(a.retries, b.retries) << "station " << i;
    EXPECT_EQ(a.rx_ok, b.rx_ok) << "station " << i;
    EXPECT_EQ(a.rx_fcs_error, b.rx_fcs_error) << "station " << i;
    EXPECT_EQ(a.cca_busy, b.cca_busy) << "station " << i;
    EXPECT_EQ(a.heard, b.heard) << "station " << i;
    EXPECT_EQ(a.rx_late, 0u) << "station " << i;
    EXPECT_EQ(a.drops_total(), b.drops_total()) << "station " << i;
    EXPECT_EQ(a.delivered, b.delivered) << "station " << i;
    EXPECT_EQ(a.tx_time_ns, b.tx_time_ns) << "station " << i;
  }
}

// Promise-only messages per air frame below `bound`, printed with their reasons (`what` names
// the string and the pacing).
void expect_promises_per_frame_below(const Outcome& c, std::uint64_t min_frames, double bound,
                                     const std::string& what) {
  ASSERT_GE(c.frames, min_frames) << what;
  const double per_frame = static_cast<double>(c.promise_messages) / static_cast<double>(c.frames);
  EXPECT_LT(per_frame, bound) << what;
  std::printf("%s: %llu frames, %llu promise-only messages (%llu need, %llu waiter, %llu leap)\n",
              what.c_str(), static_cast<unsigned long long>(c.frames),
              static_cast<unsigned long long>(c.promise_messages),
              static_cast<unsigned long long>(c.for_need),
              static_cast<unsigned long long>(c.for_waiter),
              static_cast<unsigned long long>(c.for_leap));
}

VirtualAirReport run_virtual(const std::vector<StationConfig>& cfgs,
                             const SyntheticStreamParams& sp, TimeNs duration_ns,
                             std::optional<std::uint64_t> saturate_packets = std::nullopt) {
  VirtualAirOptions o;
  o.stream = sp;
  o.source_duration_ns = duration_ns;
  o.drain_ns = 0;
  if (saturate_packets) {
    o.saturate = true;
    o.packet_limit = saturate_packets;
    o.loss_timeout_ns = duration_ns;
  }
  VirtualAir air(cfgs, o);
  return air.run();
}

Scenario pipe_string(int stations) {
  Scenario s = default_scenario();
  s.stations = stations;
  return s;
}

TEST(ConservativeStation, FiveHertzStringEqualsTheVirtualAirAtPaceMax) {
  const Scenario s = pipe_string(6);
  const auto cfgs = derive_station_configs(s);
  auto sp = synthetic_stream_for(s);
  const TimeNs d = 10'000'000'000;
  const auto v = run_virtual(cfgs, sp, d);
  ASSERT_GT(v.stream.delivered, 20u);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto c = run_conservative(cfgs, sp, d, seed, 0);
    expect_equal(v, c);
    std::printf(
        "seed %llu: %llu frames, %llu promise-only messages (%llu need, %llu waiter, "
        "%llu leap)\n",
        static_cast<unsigned long long>(seed), static_cast<unsigned long long>(c.frames),
        static_cast<unsigned long long>(c.promise_messages),
        static_cast<unsigned long long>(c.for_need), static_cast<unsigned long long>(c.for_waiter),
        static_cast<unsigned long long>(c.for_leap));
  }
}

TEST(ConservativeStation, PacedRunEqualsTheVirtualAir) {
  const Scenario s = pipe_string(5);
  const auto cfgs = derive_station_configs(s);
  auto sp = synthetic_stream_for(s);
  sp.sample_rate_hz = 40.0;
  const TimeNs d = 3'000'000'000;
  const auto v = run_virtual(cfgs, sp, d);
  const auto c = run_conservative(cfgs, sp, d, 7, 1'000'000);
  expect_equal(v, c);
  std::printf("paced: %llu frames, %llu promise-only messages\n",
              static_cast<unsigned long long>(c.frames),
              static_cast<unsigned long long>(c.promise_messages));
}

// A marginal hop (bit errors, FCS failures, retries) and a source above the chain's capacity
// (queue-full drops): the draws of every station must still come in the same order.
TEST(ConservativeStation, MarginalHopAndSaturatingSourceEqualTheVirtualAir) {
  const Scenario s = pipe_string(5);
  auto cfgs = derive_station_configs(s);
  const StationConfig& c2 = cfgs[2];
  // 2 dB over the noise floor's sensitivity margin: a lossy hop 2 -> 3.
  add_link_loss(cfgs, 2, 3, c2.neighbour(3)->rx_power_dbm - (c2.noise_floor_dbm + 2.5));
  auto sp = synthetic_stream_for(s);
  sp.sample_rate_hz = 400.0;  // 200 packets/s offered: more than 4 hops carry
  const TimeNs d = 3'000'000'000;
  const auto v = run_virtual(cfgs, sp, d);
  std::uint64_t retries = 0, drops = 0;
  for (const auto& st : v.stations) {
    retries += st.retries;
    drops += st.drops_total();
  }
  ASSERT_GT(retries, 20u) << "the hop is not marginal: the test would prove nothing";
  ASSERT_GT(drops, 10u) << "the source does not saturate: the test would prove nothing";
  for (std::uint64_t seed : {11u, 12u}) expect_equal(v, run_conservative(cfgs, sp, d, seed, 0));
}

// The DigiMesh preset: network ACKs travel back down the string in answer to data going up,
// route requests are broadcasts from any side, so every data promise follows every
// neighbour's. With a marginal hop (MAC retries, network resends) the runs must still be equal
// and no promise broken.
TEST(ConservativeStation, DigiMeshStringEqualsTheVirtualAir) {
  Scenario s = pipe_string(5);
  s.radio.max_rf_payload_bytes = 73;
  s.packing.encoding = SampleEncoding::adis16488a_16;
  StationConfigOptions o;
  o.firmware = Firmware::digimesh;
  auto cfgs = derive_station_configs(s, o);
  // Hop 2 -> 3 exactly at the sensitivity: still the route (reachable), but a 124-octet frame
  // fails several % of the time. The hops beyond it are cut, so the route cannot skip it.
  const StationConfig& c2 = cfgs[2];
  add_link_loss(cfgs, 2, 3, c2.neighbour(3)->rx_power_dbm - c2.radio.sensitivity_dbm);
  for (int a = 0; a < 5; ++a) {
    for (int b = a + 2; b < 5; ++b) add_link_loss(cfgs, a, b, 200.0);
  }
  auto sp = synthetic_stream_for(s);
  sp.sample_rate_hz = 90.0;  // 30 packets/s
  const TimeNs d = 3'000'000'000;
  const auto v = run_virtual(cfgs, sp, d);
  std::uint64_t retries = 0;
  for (const auto& st : v.stations) retries += st.retries;
  ASSERT_GT(v.stream.delivered, 20u);
  ASSERT_GT(retries, 5u) << "the hop is not marginal: the test would prove nothing";
  for (std::uint64_t seed : {21u, 22u}) {
    const auto c = run_conservative(cfgs, sp, d, seed, 0);
    expect_equal(v, c);
    for (std::size_t i = 0; i < c.stations.size(); ++i) {
      EXPECT_EQ(c.stations[i].nwk_acks_tx, v.stations[i].nwk_acks_tx) << "station " << i;
      EXPECT_EQ(c.stations[i].nwk_acks_rx, v.stations[i].nwk_acks_rx) << "station " << i;
      EXPECT_EQ(c.stations[i].nwk_retries, v.stations[i].nwk_retries) << "station " << i;
    }
    std::printf("digimesh seed %llu: %llu frames, %llu promise-only messages\n",
                static_cast<unsigned long long>(seed), static_cast<unsigned long long>(c.frames),
                static_cast<unsigned long long>(c.promise_messages));
  }
}

// A relay killed and restarted into a running paced string (the DDS KillMiddle case, here
// without DDS): nobody may break a promise it published, whether the restarted station knows
// its neighbours from its start or learns them from their first promises, and the string must
// take it back (the station below forwards through it again).
// Twice: in the pipe's own string (station 1 hears 3, so 3 stays bound from below) and in a
// strict chain (links past the next station cut): without station 2 the stations above it have
// no input from below and would promise without bound.
void restart_keeps_promises(const std::vector<StationConfig>& cfgs,
                            const SyntheticStreamParams& sp) {
  const TimeNs d = 6'000'000'000;
  for (bool discovered : {true, false}) {
    for (std::uint64_t seed : {31u, 32u, 33u}) {
      Restart r;
      r.victim = 2;
      r.kill_ns = 1'000'000'000;
      r.lease_ns = 1'000'000'000;
      r.restart_ns = 2'500'000'000;
      r.discovered = discovered;
      const auto c = run_conservative(cfgs, sp, d, seed, 1'000'000, std::nullopt, &r);
      EXPECT_EQ(c.violations, 0u) << "discovered " << discovered << " seed " << seed;
      for (std::size_t i = 0; i < c.stations.size(); ++i)
        EXPECT_EQ(c.stations[i].rx_late, 0u) << "station " << i << " seed " << seed;
      // The restarted station 2 carried traffic again: it forwarded what station 1 sent it.
      EXPECT_GT(c.stations[2].forwarded, 5u) << "discovered " << discovered << " seed " << seed;
      EXPECT_GE(c.stream.delivered, 10u);
    }
  }
}

// Flapping liveliness and freezes (Flaps above) on the main job's string and a 30 m string where
// stations do not all hear each other, paced and at pace max: promises hold and nothing comes
// late.
TEST(ConservativeStation, FlappingLivelinessBreaksNoPromise) {
  Scenario spaced = default_scenario();
  spaced.stations = 8;
  spaced.spacing_m = 30.0;
  for (const Scenario& sc : {pipe_string(5), spaced}) {
    const auto cfgs = derive_station_configs(sc);
    const auto sp = synthetic_stream_for(sc);
    std::uint64_t assumed = 0;
    for (std::uint64_t seed : {41u, 42u, 43u, 44u, 45u, 46u, 47u, 48u}) {
      for (TimeNs pace_step : {TimeNs{0}, TimeNs{1'000'000}}) {
        const Flaps f{seed, 200, 4000};
        const auto c =
            run_conservative(cfgs, sp, 3'000'000'000, seed, pace_step, std::nullopt, nullptr, &f);
        assumed += c.acks_assumed;
        EXPECT_EQ(c.violations, 0u)
            << sc.stations << " stations, seed " << seed << ", pace step " << pace_step;
        for (std::size_t i = 0; i < c.stations.size(); ++i)
          EXPECT_EQ(c.stations[i].rx_late, 0u) << "station " << i << " seed " << seed;
        EXPECT_GE(c.stream.sent, 5u);
      }
    }
    std::printf("%d stations: %llu ACKs assumed after their sender went void\n", sc.stations,
                static_cast<unsigned long long>(assumed));
  }
}

// Digi's throughput test (a saturating source behind the BHA's UART, relay/
// serial_throughput.hpp) with both firmwares: the engine refills its MCU queue whenever an
// event frees room, so the refills must land at the same model times under promises as in the
// virtual air, and the promises must hold with payloads that no schedule announced.
TEST(ConservativeStation, SaturatingFeedEqualsTheVirtualAir) {
  // Both firmwares in API mode, and the 802.15.4 firmware in Transparent mode (AP = 0), whose
  // relays' forwarding bound has no API framing in it.
  for (const auto& [fw, ap] :
       {std::pair{Firmware::xbee_802154, 1}, std::pair{Firmware::digimesh, 1},
        std::pair{Firmware::xbee_802154, 0}}) {
    Scenario s = pipe_string(4);
    StationConfigOptions o;
    o.firmware = fw;
    ASSERT_TRUE(set_xbee_ap(o.serial, ap));
    o.route = RoutePolicy::fixed();
    fit_scenario_to_firmware(s, fw);
    if (fw == Firmware::digimesh) s.packing.encoding = SampleEncoding::adis16488a_16;
    const auto cfgs = derive_station_configs(s, o);
    const auto sp = synthetic_stream_for(s);
    const TimeNs d = 2'000'000'000;
    const std::uint64_t packets = 120;
    const auto v = run_virtual(cfgs, sp, d, packets);
    ASSERT_GT(v.stream.delivered, 20u) << firmware_name(fw) << " AP " << ap;
    for (std::uint64_t seed : {31u, 32u}) {
      const auto c = run_conservative(cfgs, sp, d, seed, 0, packets);
      expect_equal(v, c);
      std::printf("%s AP %d saturated, seed %llu: %llu delivered, %llu frames, %llu promise-only\n",
                  std::string(firmware_name(fw)).c_str(), ap, static_cast<unsigned long long>(seed),
                  static_cast<unsigned long long>(c.stream.delivered),
                  static_cast<unsigned long long>(c.frames),
                  static_cast<unsigned long long>(c.promise_messages));
    }
  }
}

// The main job's string (deploy/scenarios/drill-pipe-5in.toml: 11 radios, every one hearing
// every other, 5 Hz synthetic stream), paced as at pace real and at pace max: equal to the
// virtual air, and few promise-only messages per air frame. The previous protocol (every need
// asked every neighbour whose published promise was not beyond it) sent 34.0 (Cyclone, pace
// real) and 44.8 (pace max) per frame for this string over DDS (BENCHMARKS.md, section 5);
// derived promises sent 2.27 and 3.84 here, and since needs that wait on a frame the named
// station has not handled go unsent (docs/station.md, "What the needs wait on") 1.19
// and 2.08; since neighbours vouch for ACKs (docs/station.md, "The ACK a neighbour can vouch
// for") 1.05 and 0.95, of which unasked leaps 0.008 and 0.045 (before: 0.31 paced, one per
// acknowledged data frame, the sender saying it got its ACK). The bounds (1.6 and 1.3 per
// frame, 0.05 leaps per frame paced) fail for the protocol before each of those.
TEST(ConservativeStation, MainJobsStringSendsFewPromises) {
  const Scenario s =
      load_scenario_file(std::string(RIDANET_SOURCE_DIR) + "/deploy/scenarios/drill-pipe-5in.toml");
  const auto cfgs = derive_station_configs(s);
  const auto sp = synthetic_stream_for(s);
  const TimeNs d = 20'000'000'000;
  const auto v = run_virtual(cfgs, sp, d);
  ASSERT_GT(v.stream.delivered, 40u);
  for (const TimeNs pace_step : {TimeNs{1'000'000}, TimeNs{0}}) {
    const auto c = run_conservative(cfgs, sp, d, 41, pace_step);
    expect_equal(v, c);
    expect_promises_per_frame_below(
        c, 900u, pace_step ? 1.6 : 1.3,
        std::string("main job's string, ") + (pace_step ? "paced" : "pace max"));
    if (pace_step) {
      EXPECT_LT(static_cast<double>(c.for_leap), 0.05 * static_cast<double>(c.frames))
          << "leaps: " << c.for_leap << " for " << c.frames << " frames";
    }
  }
}

// Thirty stations 30 m apart (the 100-station benchmark's spacing, CI-sized): each hears ~14
// on either side, so its neighbours' inputs beyond its range are known only as they listed them.
// Equal to the virtual air at pace max and paced, and fewer promise-only messages per frame than
// the protocol before handled-reaction announcements sent here (seed 5: 14.9 at pace max, 12.3
// paced at 0.1 ms steps; now 10.2 and 9.0; seeds 1-3 within 0.3 of that).
TEST(ConservativeStation, ThirtyStationsAt30mSendFewerPromises) {
  Scenario s = default_scenario();
  s.stations = 30;
  s.spacing_m = 30.0;
  const auto cfgs = derive_station_configs(s);
  ASSERT_GE(cfgs[15].neighbours.size(), 20u) << "not the dense neighbourhood this test is about";
  const auto sp = synthetic_stream_for(s);
  const TimeNs d = 2'000'000'000;
  const auto v = run_virtual(cfgs, sp, d);
  ASSERT_GE(v.stream.delivered, 3u);
  for (const TimeNs pace_step : {TimeNs{0}, TimeNs{100'000}}) {
    const auto c = run_conservative(cfgs, sp, d, 5, pace_step);
    expect_equal(v, c);
    expect_promises_per_frame_below(
        c, 200u, pace_step ? 11.0 : 12.5,
        std::string("30 stations at 30 m, ") + (pace_step ? "paced" : "pace max"));
  }
}

TEST(ConservativeStation, RestartedRelayJoinsWithoutBrokenPromises) {
  const Scenario s = pipe_string(5);
  restart_keeps_promises(derive_station_configs(s), synthetic_stream_for(s));
}

TEST(ConservativeStation, RestartedRelayJoinsAStrictChainWithoutBrokenPromises) {
  const Scenario s = pipe_string(5);
  auto cfgs = derive_station_configs(s);
  for (int a = 0; a < 5; ++a)
    for (int b = a + 2; b < 5; ++b) add_link_loss(cfgs, a, b, 200.0);
  restart_keeps_promises(cfgs, synthetic_stream_for(s));
}

}  // namespace
}  // namespace ridanet::relay

namespace ridanet::relay {
namespace {

// A neighbour counted gone (liveliness lost: a relay frozen by SIGSTOP, not dead) whose frames
// of that window come in once it thaws: the decisions taken without it stand, so those frames
// are not heard (counted frames_in_void) - handed in, they would be receptions and ACKs in the
// decided past. A frame after what was decided without it is heard as usual.
TEST(ConservativeStation, FramesOfANeighbourFromItsVoidAreNotHeard) {
  const auto cfgs = derive_station_configs(pipe_string(3));
  ConservativeStation st(cfgs[1], 0, 10'000'000'000);
  for (const Neighbour& nb : cfgs[1].neighbours) st.set_present(nb.index, true, 0);
  Collect sink;
  const auto promise = [&](int from, TimeNs t) {
    PromiseMessage m;  // a keep-alive: the promise alone counts (derived false)
    m.station = from;
    m.promise = Promise{t, t, t};
    st.on_promise(m);
  };
  promise(0, 500'000'000);  // then station 0 freezes
  promise(2, 9'000'000'000);
  st.step(2'000'000'000, sink);
  ASSERT_LT(st.decided_ns(), 500'000'000) << "held back by station 0's promise";
  st.set_present(0, false, 1'500'000'000);  // its lease ran out
  st.step(2'000'000'000, sink);
  const TimeNs without_it = st.decided_ns();
  ASSERT_GE(without_it, 1'900'000'000) << "goes ahead without station 0";
  AirFrame f;
  f.station = 0;
  f.airtime_ns = 1'000'000;
  f.start_ns = 1'000'000'000;  // sent while frozen, heard after the thaw
  st.on_frame(f);
  EXPECT_EQ(st.counters().frames_in_void, 1u);
  promise(0, 2'500'000'000);  // back
  f.start_ns = without_it;
  st.on_frame(f);
  EXPECT_EQ(st.counters().frames_in_void, 2u) << "still inside what was decided without it";
  f.start_ns = without_it + 1;
  st.on_frame(f);
  EXPECT_EQ(st.counters().frames_in_void, 2u) << "a frame after the void is heard";
  st.step(2'000'000'000, sink);
  EXPECT_EQ(st.counters().promise_violations, 0u);
  EXPECT_EQ(st.engine().counters(st.decided_ns()).rx_late, 0u);
}

// The mirror of the rule above: what a station decided while it counted a neighbour gone names
// that neighbour (AirFrame::deaf_stations), which does not hear it; once the neighbour is back,
// frames past the horizon that return fixes are heard again. The BHA's station 0 sends its
// packets to station 1, which freezes (its last promise 300 ms) and comes back.
TEST(ConservativeStation, FramesDecidedWhileItCountedANeighbourGoneAreNotHeardByIt) {
  const Scenario sc = pipe_string(3);
  const auto cfgs = derive_station_configs(sc);
  const auto sp = synthetic_stream_for(sc);
  const TimeNs d = 4'000'000'000;
  StreamAccounting acc(
      sp.stream_id, 5'000'000'000,
      [expected = SyntheticSource(sp)](std::uint32_t seq) { return expected.packet_bytes(seq); });
  SourceSubmitter bha(sp, d, acc);
  ConservativeStation st(cfgs[0], 0, d, &bha);
  for (const Neighbour& nb : cfgs[0].neighbours) st.set_present(nb.index, true, 0);
  const auto promise = [&](int from, TimeNs t) {
    PromiseMessage m;  // a keep-alive: the promise alone counts
    m.station = from;
    m.promise = Promise{t, t, t};
    st.on_promise(m);
  };
  constexpr TimeNs kFrozen = 300'000'000;
  promise(1, kFrozen);
  promise(2, d);
  Collect sink;
  st.step(d, sink);
  ASSERT_LT(st.decided_ns(), kFrozen) << "held back by station 1's promise";
  const std::size_t before = sink.frames.size();
  st.set_present(1, false, kFrozen);  // its lease ran out
  st.step(2'000'000'000, sink);
  ASSERT_GE(st.decided_ns(), 1'900'000'000) << "goes ahead without station 1";
  ASSERT_GT(sink.frames.size(), before) << "it sent nothing without station 1: proves nothing";
  for (std::size_t i = 0; i < sink.frames.size(); ++i) {
    const AirFrame& f = sink.frames[i];
    const bool deaf = f.start_ns >= kFrozen;
    EXPECT_EQ(f.deaf_stations, deaf ? std::vector<int>{1} : std::vector<int>{})
        << "frame " << i << " at " << f.start_ns;
  }
  // Station 1, thawed, hears none of them (it receives no frame, so it sends no ACK).
  ConservativeStation thawed(cfgs[1], 0, d);
  for (const Neighbour& nb : cfgs[1].neighbours) thawed.set_present(nb.index, true, 0);
  for (std::size_t i = before; i < sink.frames.size(); ++i) thawed.on_frame(sink.frames[i]);
  EXPECT_EQ(thawed.counters().frames_deaf, sink.frames.size() - before);
  // Back: its frames after the returned horizon are heard again.
  promise(1, d);
  const TimeNs back_at = st.decided_ns();
  const std::size_t after_return = sink.frames.size();
  st.step(d, sink);
  std::size_t heard_again = 0;
  for (std::size_t i = after_return; i < sink.frames.size(); ++i) {
    const AirFrame& f = sink.frames[i];
    if (f.start_ns > back_at + kJoinHorizon_ns * 3) {
      EXPECT_TRUE(f.deaf_stations.empty()) << "frame " << i << " at " << f.start_ns;
      ++heard_again;
    }
  }
  EXPECT_GT(heard_again, 0u) << "no frame after the return: proves nothing";
}

}  // namespace
}  // namespace ridanet::relay
