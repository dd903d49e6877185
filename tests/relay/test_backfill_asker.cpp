// The surface's re-ask timer for backfill (relay/backfill_asker.hpp): a lost request is asked
// again after the string's own round trip (RFC 6298's RTO from measured request -> answer
// times), not after a fixed hold; an answer in progress is not interrupted; further attempts
// back off; floor and cap are RFC 6298's. Round trips here are the campaign's: 7 radios, a
// request answered in 0.3-0.6 s (BENCHMARKS.md section 10).
#include <gtest/gtest.h>

#include "relay/backfill_asker.hpp"

using namespace ridanet::relay;

namespace {

constexpr TimeNs kMs = 1'000'000;
constexpr TimeNs kS = 1'000'000'000;

// Samples every 200 ms (5 Hz) up to `last`, without those in [gap_first, gap_last].
void live(SampleLedger& l, std::uint32_t from, std::uint32_t last, std::uint32_t gap_first,
          std::uint32_t gap_last) {
  for (std::uint32_t s = from; s <= last; ++s)
    if (s < gap_first || s > gap_last)
      l.on_sample(s, s * 200 * kMs, s * 200 * kMs + 80 * kMs, false);
}

// Runs the surface's 2 s search, and every re-ask deadline, until `until`; returns when (model
// time) each ask was made.
std::vector<std::pair<TimeNs, BackfillAsk>> run(BackfillAsker& a, SampleLedger& l, TimeNs from,
                                                TimeNs until) {
  std::vector<std::pair<TimeNs, BackfillAsk>> asks;
  TimeNs next_search = from;
  while (true) {
    const TimeNs t = std::min(next_search, a.next_reask_ns());
    if (t > until) break;
    for (const auto& k : a.due(t, l)) asks.push_back({t, k});
    if (t == next_search) next_search += 2 * kS;
  }
  return asks;
}

}  // namespace

TEST(BackfillAsker, InitialTimeoutIsTheHopBudgetBothWaysWithinRfc6298Bounds) {
  // 6 hops at the launcher's 50 ms per hop: 0.6 s both ways, raised to RFC 6298's 1 s floor.
  EXPECT_EQ(initial_backfill_rto_ns(6, 50 * kMs), 1 * kS);
  // 400 hops: 40 s; 1000 hops: capped at 60 s.
  EXPECT_EQ(initial_backfill_rto_ns(400, 50 * kMs), 40 * kS);
  EXPECT_EQ(initial_backfill_rto_ns(1000, 50 * kMs), 60 * kS);
}

TEST(BackfillAsker, ALostRequestIsAskedAgainAfterTheMeasuredRoundTripNotAfter15s) {
  SampleLedger l;
  BackfillAskerParams p;
  p.initial_rto_ns = initial_backfill_rto_ns(6, 50 * kMs);
  BackfillAsker a(p);
  // A first gap, 10-12, asked at 8 s and answered 0.4 s later: one round trip measured.
  live(l, 0, 40, 10, 12);
  const auto first = a.due(8 * kS, l);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].range.first, 10u);
  for (std::uint32_t s = 10; s <= 12; ++s) {
    a.on_backfilled(s, 8 * kS + 400 * kMs + (s - 10) * 100 * kMs);
    l.on_sample(s, s * 200 * kMs, 8 * kS + 400 * kMs + (s - 10) * 100 * kMs, true);
  }
  ASSERT_TRUE(a.srtt_ns().has_value());
  EXPECT_EQ(*a.srtt_ns(), 400 * kMs);
  // RTO = SRTT + 4 RTTVAR = 0.4 + 4 * 0.2 = 1.2 s.
  EXPECT_EQ(a.rto_ns(), 1200 * kMs);
  // A second gap, 50-51, asked at 16 s; the request is lost (nothing comes back).
  live(l, 41, 80, 50, 51);
  auto asks = run(a, l, 16 * kS, 16 * kS);
  ASSERT_EQ(asks.size(), 1u);
  EXPECT_EQ(asks[0].second.range.first, 50u);
  EXPECT_EQ(asks[0].second.attempt, 1u);
  // The run ends at 20 s (4 s after the ask): by then it must have been asked again, once the
  // measured timeout (1.2 s) had passed and not before.
  asks = run(a, l, 16 * kS + 1, 20 * kS);
  ASSERT_FALSE(asks.empty()) << "a lost request was not asked again within 4 s";
  EXPECT_EQ(asks[0].second.range.first, 50u);
  EXPECT_EQ(asks[0].second.attempt, 2u);
  EXPECT_GE(asks[0].first, 16 * kS + 1200 * kMs);
  EXPECT_LE(asks[0].first, 16 * kS + 1200 * kMs + 1 * kMs);
  // Backoff: the third attempt 2.4 s after the second.
  ASSERT_GE(asks.size(), 2u);
  EXPECT_EQ(asks[1].second.attempt, 3u);
  EXPECT_EQ(asks[1].first - asks[0].first, 2400 * kMs);
  EXPECT_EQ(a.reasks(), asks.size());
}

TEST(BackfillAsker, AnAnswerInProgressIsNotAskedAgain) {
  SampleLedger l;
  BackfillAskerParams p;
  BackfillAsker a(p);       // RTO 1 s: no round trip measured yet
  live(l, 0, 100, 10, 39);  // 30 samples missing: their answer takes 3 s at 10 a second
  ASSERT_EQ(a.due(14 * kS, l).size(), 1u);  // the gap is dated by sample 40 (8 s)
  // The answer starts 0.5 s later and goes on at 0.1 s a sample: never a gap of 1 s.
  std::vector<std::pair<TimeNs, BackfillAsk>> asks;
  for (std::uint32_t s = 10; s <= 39; ++s) {
    const TimeNs t = 14 * kS + 500 * kMs + (s - 10) * 100 * kMs;
    for (const auto& k : run(a, l, t - 100 * kMs + 1, t)) asks.push_back(k);
    a.on_backfilled(s, t);
    l.on_sample(s, s * 200 * kMs, t, true);
  }
  EXPECT_TRUE(asks.empty()) << "asked again at " << asks[0].first << " while being answered";
  EXPECT_EQ(a.due(30 * kS, l).size(), 0u);
  EXPECT_EQ(a.next_reask_ns(), std::numeric_limits<TimeNs>::max()) << "a done request stays";
  EXPECT_EQ(l.stats().redundant_backfill, 0u);
}

TEST(BackfillAsker, AnAnswerCutShortIsAskedAgainForWhatIsStillMissing) {
  SampleLedger l;
  BackfillAsker a(BackfillAskerParams{});
  live(l, 0, 100, 10, 19);
  ASSERT_EQ(a.due(10 * kS, l).size(), 1u);
  // 10-14 come back, then the answer's packets are lost.
  for (std::uint32_t s = 10; s <= 14; ++s) {
    a.on_backfilled(s, 10 * kS + 300 * kMs + (s - 10) * 100 * kMs);
    l.on_sample(s, s * 200 * kMs, 10 * kS + 300 * kMs + (s - 10) * 100 * kMs, true);
  }
  const auto asks = run(a, l, 10 * kS + 1, 14 * kS);
  ASSERT_FALSE(asks.empty());
  EXPECT_EQ(asks[0].second.range.first, 15u);
  EXPECT_EQ(asks[0].second.range.last, 19u);
  // The last re-sent sample came at 10.7 s; the timeout runs from there.
  EXPECT_GE(asks[0].first, 10 * kS + 700 * kMs + a.rto_ns());
}

TEST(BackfillAsker, CapAndFloorHoldUnderBackoff) {
  SampleLedger l;
  BackfillAskerParams p;
  p.initial_rto_ns = initial_backfill_rto_ns(400, 50 * kMs);  // 40 s
  BackfillAsker a(p);
  live(l, 0, 2000, 10, 10);
  ASSERT_EQ(a.due(10 * kS, l).size(), 1u);
  const auto asks = run(a, l, 10 * kS + 1, 400 * kS);
  ASSERT_GE(asks.size(), 3u);
  EXPECT_EQ(asks[0].first, 50 * kS);                  // 40 s
  EXPECT_EQ(asks[1].first - asks[0].first, 60 * kS);  // 80 s, capped at 60
  EXPECT_EQ(asks[2].first - asks[1].first, 60 * kS);
}
