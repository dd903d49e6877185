// Partitions isolate (air.3 never sees air.5), liveliness is lost within its lease after
// kill -9 of a writer process, one reader over several partitions tells which writer (by its
// partition) matched, wrote or lost liveliness, a missed deadline is reported. Each vendor, and
// across vendors.
#include <gtest/gtest.h>

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "ridanet_test_gen/sample_factory.hpp"
#include "tests/bus/bus_test_support.hpp"
#include "tests/support/child_process.hpp"

using namespace ridanet;
using namespace std::chrono_literals;
using test_support::in;

namespace {

struct Pair {
  bus::Vendor writer, reader;
};
std::string pair_name(const ::testing::TestParamInfo<Pair>& i) {
  return std::string(bus::to_string(i.param.writer)) + "_to_" +
         std::string(bus::to_string(i.param.reader));
}
const auto kPairs = ::testing::Values(Pair{bus::Vendor::cyclonedds, bus::Vendor::cyclonedds},
                                      Pair{bus::Vendor::fastdds, bus::Vendor::fastdds},
                                      Pair{bus::Vendor::fastdds, bus::Vendor::cyclonedds},
                                      Pair{bus::Vendor::cyclonedds, bus::Vendor::fastdds});

class QosEvents : public ::testing::TestWithParam<Pair> {};

TEST_P(QosEvents, PartitionsIsolate) {
  auto pw = bus::Participant::create(GetParam().writer, 0);
  auto pr = bus::Participant::create(GetParam().reader, 0);
  const auto q = bus::Qos::reliable_keep_all();
  auto r3 = pr->reader<RadioFrame>("air", bus::Qos(q).in_partitions({"air.3"}));
  auto w5 = pw->writer<RadioFrame>("air", bus::Qos(q).in_partitions({"air.5"}));
  auto w3 = pw->writer<RadioFrame>("air", bus::Qos(q).in_partitions({"air.3"}));
  ASSERT_TRUE(w3.wait_for_readers(1, in(20s)));
  // Both sides must have matched: across vendors the reader can match ~1 s after the writer,
  // and a volatile reader never gets what was written before.
  ASSERT_TRUE(r3.wait_for_writers(1, in(20s)));
  EXPECT_EQ(w5.matched().current_count, 0) << "a writer in air.5 matched a reader in air.3";
  RadioFrame f5;
  f5.station_id = 5;
  RadioFrame f3;
  f3.station_id = 3;
  for (int i = 0; i < 20; ++i) w5.write(f5);
  // The air.3 frame is written after the air.5 ones: once it arrives, any air.5 frame that
  // could leak would have arrived before it (same writer participant, reliable, in order).
  w3.write(f3);
  ASSERT_TRUE(r3.wait_for_samples(1, in(10s)));
  for (const auto& f : r3.take())
    EXPECT_EQ(f.station_id, 3u) << "air.3 reader saw a frame of air.5";
  EXPECT_EQ(w5.matched().current_count, 0);
}

TEST_P(QosEvents, LivelinessLostWithinLeaseAfterKill9) {
  constexpr auto kLease = 1000ms;
  auto pr = bus::Participant::create(GetParam().reader, 0);
  auto r = pr->reader<StationStats>("test/StationStats",
                                    bus::Qos::reliable_keep_all().with_liveliness(kLease));
  const std::string out =
      ::testing::TempDir() + "liveliness_" + pair_name({GetParam(), 0}) + ".log";
  test_support::ChildProcess peer(
      {test_support::bus_peer_path(), "--vendor", std::string(bus::to_string(GetParam().writer)),
       "--types", "StationStats", "--liveliness-ms", "1000", "--period-ms", "100"},
      out);
  ASSERT_TRUE(r.wait_for_liveliness([](const auto& s) { return s.alive_count == 1; }, in(30s)))
      << "writer never became alive\n"
      << test_support::slurp(out);
  peer.signal(SIGKILL);
  const auto killed = bus::Clock::now();
  ASSERT_TRUE(peer.wait_exit(5s));
  // Lease plus one announcement interval of slack (lease/3) and 500 ms for scheduling.
  ASSERT_TRUE(r.wait_for_liveliness([](const auto& s) { return s.alive_count == 0; },
                                    killed + kLease + kLease / 3 + 500ms))
      << "liveliness not lost within the lease after kill -9";
  const double ms = std::chrono::duration<double, std::milli>(bus::Clock::now() - killed).count();
  RecordProperty("liveliness_lost_after_ms", std::to_string(ms));
  std::printf("%s: liveliness lost %.0f ms after kill -9 (lease %lld ms)\n",
              pair_name({GetParam(), 0}).c_str(), ms, static_cast<long long>(kLease.count()));
}

// What a station's single air reader relies on: events and samples carry the writer's handle,
// and the handle resolves to the writer's partition, also after that writer was killed.
TEST_P(QosEvents, OneReaderOverSeveralPartitionsNamesTheWriter) {
  constexpr auto kLease = 1000ms;
  struct Seen {
    std::mutex mu;
    std::condition_variable cv;
    std::vector<bus::EndpointHandle> matched, lost;
    std::set<bus::EndpointHandle> samples_from;
  };
  auto seen = std::make_shared<Seen>();
  auto note = [seen](auto&& f) {
    {
      std::lock_guard lk(seen->mu);
      f(*seen);
    }
    seen->cv.notify_all();
  };
  bus::Reader<RadioFrame>::Handlers hs;
  hs.on_match = [note](const bus::MatchStatus& s) {
    if (s.current_count_change > 0) note([&](Seen& x) { x.matched.push_back(s.last_handle); });
  };
  hs.on_liveliness = [note](const bus::LivelinessStatus& s) {
    if (s.alive_count_change < 0)
      note([&](Seen& x) { x.lost.push_back(s.last_publication_handle); });
  };
  hs.on_data = [note](const RadioFrame&, const bus::SampleInfo& i) {
    note([&](Seen& x) { x.samples_from.insert(i.publication_handle); });
  };
  auto pr = bus::Participant::create(GetParam().reader, 0);
  auto r = pr->reader<RadioFrame>(
      "test/RadioFrame",
      bus::Qos::best_effort(64).with_liveliness(kLease).in_partitions({"air.1", "air.2"}),
      std::move(hs));
  const auto vendor = std::string(bus::to_string(GetParam().writer));
  const std::string dir = ::testing::TempDir() + "names_" + pair_name({GetParam(), 0});
  // air.1 keeps writing; air.2 writes once and then only lives (an idle station).
  test_support::ChildProcess one(
      {test_support::bus_peer_path(), "--vendor", vendor, "--types", "RadioFrame", "--reliability",
       "best_effort", "--partition", "air.1", "--liveliness-ms", "1000", "--period-ms", "100"},
      dir + "_1.log");
  test_support::ChildProcess two(
      {test_support::bus_peer_path(), "--vendor", vendor, "--types", "RadioFrame", "--reliability",
       "best_effort", "--partition", "air.2", "--liveliness-ms", "1000", "--period-ms", "0"},
      dir + "_2.log");
  std::vector<bus::EndpointHandle> matched;
  {
    std::unique_lock lk(seen->mu);
    ASSERT_TRUE(seen->cv.wait_for(
        lk, 30s, [&] { return seen->matched.size() >= 2 && !seen->samples_from.empty(); }))
        << "matched " << seen->matched.size() << " writers";
    matched = seen->matched;
  }
  ASSERT_TRUE(r.wait_for_liveliness([](const auto& s) { return s.alive_count == 2; }, in(30s)));
  std::map<std::string, bus::EndpointHandle> by_partition;
  for (const auto& h : matched) {
    const auto parts = r.publication_partitions(h);
    ASSERT_TRUE(parts.has_value()) << "a matched writer's partitions are unknown";
    ASSERT_EQ(parts->size(), 1u);
    by_partition[parts->front()] = h;
  }
  ASSERT_EQ(by_partition.size(), 2u);
  ASSERT_TRUE(by_partition.count("air.1") && by_partition.count("air.2"));
  {
    std::lock_guard lk(seen->mu);
    for (const auto& h : seen->samples_from)
      EXPECT_TRUE(h == by_partition["air.1"] || h == by_partition["air.2"])
          << "a sample's writer handle is neither matched writer";
  }
  two.signal(SIGKILL);
  const auto killed = bus::Clock::now();
  ASSERT_TRUE(two.wait_exit(5s));
  // Fast DDS 2.9 keeps a killed writer alive as long as a writer of another participant with
  // the same liveliness kind is alive (eProsima/Fast-DDS#4373; fixed upstream by #4501 in 2024,
  // backported to 2.6/2.10/2.12/2.13, not in Debian's 2.9.1): a Fast reader learns of it only
  // when the writer's participant lease (10 s) ends and the writer is unmatched, which also
  // comes as alive_count_change -1. Measured here: 1.0 s with a Cyclone reader, 10.0 s with a
  // Fast reader, whichever vendor wrote. One reader per writer does not avoid it: the lease
  // bookkeeping is per participant.
  const bool fast_reader = GetParam().reader == bus::Vendor::fastdds;
  const auto bound = fast_reader ? killed + std::chrono::seconds(11) + 500ms
                                 : killed + kLease + kLease / 3 + 500ms;
  bus::EndpointHandle lost;
  {
    std::unique_lock lk(seen->mu);
    ASSERT_TRUE(seen->cv.wait_until(lk, bound, [&] { return !seen->lost.empty(); }))
        << "no liveliness lost after kill -9";
    lost = seen->lost.front();
  }
  const double ms = std::chrono::duration<double, std::milli>(bus::Clock::now() - killed).count();
  RecordProperty("liveliness_lost_after_ms", std::to_string(ms));
  std::printf("%s: the killed writer of air.2 was reported not alive %.0f ms after kill -9\n",
              pair_name({GetParam(), 0}).c_str(), ms);
  EXPECT_EQ(lost, by_partition["air.2"]) << "liveliness lost named the wrong writer";
  const auto parts = r.publication_partitions(lost);
  ASSERT_TRUE(parts.has_value());
  EXPECT_EQ(parts->front(), "air.2");
  EXPECT_EQ(r.liveliness().alive_count, 1);
  one.signal(SIGTERM);
  EXPECT_TRUE(one.wait_exit(10s));
}

// The stations' air liveliness: manual by topic, asserted by writing. Both vendors and across:
// a killed writer is named within the lease (no Fast 2.9 participant-level bookkeeping in the
// way, see above), and a writer that stopped writing for longer than the lease (SIGSTOP) is
// alive again as soon as it writes (SIGCONT).
TEST_P(QosEvents, ManualLivelinessNamesTheKilledWriterAndReturnsWithWrites) {
  constexpr auto kLease = 1000ms;
  struct Seen {
    std::mutex mu;
    std::condition_variable cv;
    std::vector<bus::EndpointHandle> lost;
  };
  auto seen = std::make_shared<Seen>();
  bus::Reader<RadioFrame>::Handlers hs;
  hs.on_liveliness = [seen](const bus::LivelinessStatus& s) {
    if (s.alive_count_change >= 0) return;
    {
      std::lock_guard lk(seen->mu);
      seen->lost.push_back(s.last_publication_handle);
    }
    seen->cv.notify_all();
  };
  auto pr = bus::Participant::create(GetParam().reader, 0);
  auto r = pr->reader<RadioFrame>("test/RadioFrame",
                                  bus::Qos::best_effort(64)
                                      .with_liveliness(kLease, bus::Liveliness::manual_by_topic)
                                      .in_partitions({"air.1", "air.2", "air.3"}),
                                  std::move(hs));
  const auto vendor = std::string(bus::to_string(GetParam().writer));
  const std::string dir = ::testing::TempDir() + "manual_" + pair_name({GetParam(), 0});
  auto peer = [&](const char* partition) {
    return std::make_unique<test_support::ChildProcess>(
        std::vector<std::string>{test_support::bus_peer_path(), "--vendor", vendor, "--types",
                                 "RadioFrame", "--reliability", "best_effort", "--partition",
                                 partition, "--liveliness-ms", "1000", "--manual-liveliness",
                                 "--count", "1", "--period-ms", "250"},
        dir + "_" + partition + ".log");
  };
  auto one = peer("air.1");
  auto two = peer("air.2");
  auto three = peer("air.3");
  ASSERT_TRUE(r.wait_for_liveliness([](const auto& s) { return s.alive_count == 3; }, in(30s)))
      << "alive " << r.liveliness().alive_count;
  two->signal(SIGKILL);
  const auto killed = bus::Clock::now();
  ASSERT_TRUE(two->wait_exit(5s));
  bus::EndpointHandle lost;
  {
    std::unique_lock lk(seen->mu);
    ASSERT_TRUE(seen->cv.wait_until(lk, killed + kLease + kLease / 3 + 500ms, [&] {
      return !seen->lost.empty();
    })) << "no liveliness lost after kill -9";
    lost = seen->lost.front();
    seen->lost.clear();
  }
  const double ms = std::chrono::duration<double, std::milli>(bus::Clock::now() - killed).count();
  std::printf("%s: killed writer of air.2 not alive %.0f ms after kill -9\n",
              pair_name({GetParam(), 0}).c_str(), ms);
  auto parts = r.publication_partitions(lost);
  ASSERT_TRUE(parts.has_value());
  EXPECT_EQ(parts->front(), "air.2") << "liveliness lost named the wrong writer";
  // air.3 stops writing for 2 leases, then writes again.
  three->signal(SIGSTOP);
  {
    std::unique_lock lk(seen->mu);
    ASSERT_TRUE(seen->cv.wait_for(lk, kLease + kLease / 3 + 500ms, [&] {
      return !seen->lost.empty();
    })) << "a writer that stopped writing stayed alive";
    parts = r.publication_partitions(seen->lost.front());
    ASSERT_TRUE(parts.has_value());
    EXPECT_EQ(parts->front(), "air.3");
  }
  // Held stopped one lease more: while it is silent it must not come back.
  EXPECT_FALSE(
      r.wait_for_liveliness([](const auto& st) { return st.alive_count == 2; }, in(kLease)))
      << "a stopped writer became alive";
  three->signal(SIGCONT);
  const auto resumed = bus::Clock::now();
  ASSERT_TRUE(r.wait_for_liveliness([](const auto& s) { return s.alive_count == 2; }, in(5s)))
      << "the writer did not come back with its writes";
  std::printf("%s: stopped writer of air.3 alive again %.0f ms after SIGCONT\n",
              pair_name({GetParam(), 0}).c_str(),
              std::chrono::duration<double, std::milli>(bus::Clock::now() - resumed).count());
  one->signal(SIGTERM);
  three->signal(SIGTERM);
  EXPECT_TRUE(one->wait_exit(10s));
  EXPECT_TRUE(three->wait_exit(10s));
}

// A station idle on air keeps its liveliness by asserting it (services/relay_station/
// station_air.cpp), not by writing keep-alive samples its neighbours must read: the reader
// stays alive through four leases of assertions alone and loses the writer within a lease when
// they stop (SIGSTOP); when they resume (SIGCONT) a Fast reader takes it back, a Cyclone one
// only with a sample. The air's QoS: reliable, manual by topic.
TEST_P(QosEvents, ManualLivelinessIsKeptByAssertionsWithoutSamples) {
  constexpr auto kLease = 1000ms;
  auto pr = bus::Participant::create(GetParam().reader, 0);
  auto r = pr->reader<RadioFrame>(
      "test/RadioFrame",
      bus::Qos::reliable_keep_last(16).with_liveliness(kLease, bus::Liveliness::manual_by_topic));
  const auto vendor = std::string(bus::to_string(GetParam().writer));
  test_support::ChildProcess peer(
      {test_support::bus_peer_path(), "--vendor", vendor, "--types", "RadioFrame", "--reliability",
       "reliable", "--liveliness-ms", "1000", "--manual-liveliness", "--assert-liveliness",
       "--count", "1", "--period-ms", "250"},
      ::testing::TempDir() + "assert_" + pair_name({GetParam(), 0}) + ".log");
  ASSERT_TRUE(r.wait_for_liveliness([](const auto& s) { return s.alive_count == 1; }, in(30s)));
  ASSERT_TRUE(r.wait_for_samples(1, in(10s)));
  std::size_t samples = r.take().size();
  // Four leases of assertions alone: never lost, and no sample beyond the first.
  EXPECT_FALSE(
      r.wait_for_liveliness([](const auto& s) { return s.not_alive_count > 0; }, in(4 * kLease)))
      << "liveliness lost while the writer asserted it every 250 ms";
  EXPECT_EQ(r.liveliness().alive_count, 1);
  samples += r.take().size();
  EXPECT_EQ(samples, 1u) << "assertions delivered samples";
  peer.signal(SIGSTOP);
  ASSERT_TRUE(r.wait_for_liveliness([](const auto& s) { return s.alive_count == 0; },
                                    in(kLease + kLease / 3 + 500ms)))
      << "a writer that stopped asserting stayed alive";
  peer.signal(SIGCONT);
  const auto resumed = bus::Clock::now();
  const auto back = [](const auto& s) { return s.alive_count == 1; };
  if (GetParam().reader == bus::Vendor::fastdds) {
    ASSERT_TRUE(r.wait_for_liveliness(back, in(5s)))
        << "the writer did not come back with its assertions";
  } else {
    // A Cyclone 0.10 reader takes a writer it declared not alive back only with a sample:
    // why a station silent for two thirds of a lease writes one (station_air.cpp). A Fast 2.9
    // writer may refuse to assert after SIGCONT ("Error when restarting liveliness timer",
    // RETCODE_ERROR) and then writes a sample (bus_peer, as the station does), so only a
    // Cyclone writer is sure to have sent assertions alone here.
    if (GetParam().writer == bus::Vendor::cyclonedds) {
      EXPECT_FALSE(r.wait_for_liveliness(back, in(2s)))
          << "a Cyclone reader took the writer back on assertions alone: the station could "
             "assert instead of writing after a long silence";
    }
    peer.signal(SIGUSR1);  // one sample
    ASSERT_TRUE(r.wait_for_liveliness(back, in(5s)))
        << "the writer did not come back with a sample";
    // The liveliness event may come before the sample reaches the queue.
    ASSERT_TRUE(r.wait_for_samples(1, in(5s))) << "the sample that brought it back never came";
  }
  std::printf("%s: alive again %.0f ms after SIGCONT\n", pair_name({GetParam(), 0}).c_str(),
              std::chrono::duration<double, std::milli>(bus::Clock::now() - resumed).count());
  samples += r.take().size();
  const std::size_t expected = GetParam().reader == bus::Vendor::fastdds ? 1u : 2u;
  if (GetParam().writer == bus::Vendor::cyclonedds)
    EXPECT_EQ(samples, expected);
  else
    EXPECT_GE(samples, expected);  // a refused assertion became a sample
  peer.signal(SIGTERM);
  EXPECT_TRUE(peer.wait_exit(10s));
}

TEST_P(QosEvents, DeadlineMissedIsReported) {
  auto pw = bus::Participant::create(GetParam().writer, 0);
  auto pr = bus::Participant::create(GetParam().reader, 0);
  const auto q = bus::Qos::reliable_keep_last(1).with_deadline(200ms);
  auto r = pr->reader<NavState>("test/deadline", q);
  auto w = pw->writer<NavState>("test/deadline", q);
  ASSERT_TRUE(w.wait_for_readers(1, in(20s)));
  ASSERT_TRUE(r.wait_for_writers(1, in(20s)));
  // Written until one arrives: a Cyclone 0.10 reader drops a Fast writer's sample that reaches
  // it before the writer's first heartbeat does, and then starts after that heartbeat's last
  // sequence number (DDS-NOTES, "Interop"); under load the match races the heartbeat.
  const auto first_by = in(10s);
  bool got = false;
  for (int n = 1; !got && bus::Clock::now() < first_by; ++n) {
    w.write(samples::make_sample<NavState>(n));
    got = r.wait_for_samples(1, in(200ms));
  }
  ASSERT_TRUE(got) << "no sample in 10 s of writes every 200 ms";
  EXPECT_EQ(r.deadline_missed().total_count, 0);
  // No more samples: the reader must report the missed deadline.
  ASSERT_TRUE(r.wait_for_deadline_missed(1, in(3s))) << "no deadline-missed report";
}

INSTANTIATE_TEST_SUITE_P(Vendors, QosEvents, kPairs, pair_name);

// ridanet-relay --participant process: several stations' air writers and readers on one
// participant. A reader matches the writers of its own participant, resolves their partitions
// (Fast: a participant does not discover its own writers) and sees one of them lose manual
// liveliness when it stops writing, by name.
class SharedParticipant : public ::testing::TestWithParam<bus::Vendor> {};

TEST_P(SharedParticipant, StationsOnOneParticipantMatchAndNameEachOther) {
  constexpr auto kLease = 1000ms;
  auto p = bus::Participant::create(GetParam(), 0);
  const auto q =
      bus::Qos::best_effort(64).with_liveliness(kLease, bus::Liveliness::manual_by_topic);
  std::vector<bus::Writer<RadioFrame>> writers;
  for (const char* part : {"air.1", "air.2", "air.3"})
    writers.push_back(p->writer<RadioFrame>("test/RadioFrame", bus::Qos(q).in_partitions({part})));
  struct Seen {
    std::mutex mu;
    std::condition_variable cv;
    std::vector<bus::EndpointHandle> matched, lost;
  };
  auto seen = std::make_shared<Seen>();
  bus::Reader<RadioFrame>::Handlers hs;
  hs.on_match = [seen](const bus::MatchStatus& s) {
    if (s.current_count_change <= 0) return;
    {
      std::lock_guard lk(seen->mu);
      seen->matched.push_back(s.last_handle);
    }
    seen->cv.notify_all();
  };
  hs.on_liveliness = [seen](const bus::LivelinessStatus& s) {
    if (s.alive_count_change >= 0) return;
    {
      std::lock_guard lk(seen->mu);
      seen->lost.push_back(s.last_publication_handle);
    }
    seen->cv.notify_all();
  };
  // Station 2's ear: it hears 1 and 3, not itself.
  auto r = p->reader<RadioFrame>("test/RadioFrame", bus::Qos(q).in_partitions({"air.1", "air.3"}),
                                 std::move(hs));
  {
    std::unique_lock lk(seen->mu);
    ASSERT_TRUE(seen->cv.wait_for(lk, 20s, [&] { return seen->matched.size() >= 2; }))
        << "matched " << seen->matched.size() << " of the participant's own writers";
  }
  std::set<std::string> names;
  for (const auto& h : seen->matched) {
    const auto parts = r.publication_partitions(h);
    ASSERT_TRUE(parts.has_value()) << "partitions of a writer of the same participant unknown";
    ASSERT_EQ(parts->size(), 1u);
    names.insert(parts->front());
  }
  EXPECT_EQ(names, (std::set<std::string>{"air.1", "air.3"}));
  RadioFrame f;
  const auto until_alive = bus::Clock::now() + 20s;
  while (r.liveliness().alive_count < 2 && bus::Clock::now() < until_alive) {
    writers[0].write(f);
    writers[2].write(f);
    r.wait_for_liveliness([](const auto& st) { return st.alive_count >= 2; }, in(100ms));
  }
  ASSERT_EQ(r.liveliness().alive_count, 2);
  // Station 3 goes silent, station 1 keeps writing.
  const auto silent = bus::Clock::now();
  bus::EndpointHandle lost;
  for (;;) {
    writers[0].write(f);
    {
      std::unique_lock lk(seen->mu);
      if (seen->cv.wait_for(lk, 100ms, [&] { return !seen->lost.empty(); })) {
        lost = seen->lost.front();
        break;
      }
    }
    ASSERT_LT(bus::Clock::now() - silent, kLease + kLease / 3 + 500ms)
        << "a silent writer of the same participant stayed alive";
  }
  const auto parts = r.publication_partitions(lost);
  ASSERT_TRUE(parts.has_value());
  EXPECT_EQ(parts->front(), "air.3");
  std::printf("%s: silent writer of air.3 on the shared participant not alive after %.0f ms\n",
              std::string(bus::to_string(GetParam())).c_str(),
              std::chrono::duration<double, std::milli>(bus::Clock::now() - silent).count());
}

INSTANTIATE_TEST_SUITE_P(Vendors, SharedParticipant,
                         ::testing::Values(bus::Vendor::cyclonedds, bus::Vendor::fastdds),
                         [](const auto& i) { return std::string(bus::to_string(i.param)); });

}  // namespace
