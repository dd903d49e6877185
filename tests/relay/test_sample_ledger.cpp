// The surface's per-sample ledger: first copies delivered, later ones duplicates, backfilled
// copies and live copies their backfill overtook counted apart, gaps reported (for backfill
// requests) only once the samples after them are old enough, and latency taken from live first
// copies only.
#include <gtest/gtest.h>

#include "relay/sample_ledger.hpp"

using namespace ridanet::relay;

namespace {
constexpr TimeNs kMs = 1'000'000;
}

TEST(SampleLedger, CountsGapsDuplicatesAndBackfill) {
  SampleLedger l;
  // Samples 0..9 every 200 ms; 3, 4 and 7 lost; 5 arrives twice.
  for (std::uint32_t s = 0; s < 10; ++s) {
    if (s == 3 || s == 4 || s == 7) continue;
    EXPECT_EQ(l.on_sample(s, s * 200 * kMs, s * 200 * kMs + 50 * kMs, false),
              SampleLedger::Outcome::delivered);
  }
  EXPECT_EQ(l.on_sample(5, 1000 * kMs, 1300 * kMs, false), SampleLedger::Outcome::duplicate);
  auto st = l.stats();
  EXPECT_EQ(st.known_sent, 10u);
  EXPECT_EQ(st.delivered, 7u);
  EXPECT_EQ(st.missing, 3u);
  EXPECT_EQ(st.duplicates, 1u);
  EXPECT_EQ(st.latency.count, 7u);
  EXPECT_NEAR(st.latency.p50_ms, 50.0, 1e-9);
  // Gap 3-4 is dated by sample 5 (1.0 s), gap 7 by sample 8 (1.6 s).
  auto gaps = l.missing_ranges(1200 * kMs, 10);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_EQ(gaps[0].first, 3u);
  EXPECT_EQ(gaps[0].last, 4u);
  gaps = l.missing_ranges(2000 * kMs, 10);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[1].first, 7u);
  EXPECT_EQ(gaps[1].size(), 1u);
  EXPECT_EQ(l.missing_ranges(2000 * kMs, 1).size(), 1u);
  // Backfill fills 3 and 4; a late live copy of 4 (a relay held it past the gap's age) is then
  // overtaken, and only a second live copy of it is a duplicate.
  EXPECT_EQ(l.on_sample(3, 600 * kMs, 5000 * kMs, true), SampleLedger::Outcome::delivered);
  EXPECT_EQ(l.on_sample(4, 800 * kMs, 5000 * kMs, true), SampleLedger::Outcome::delivered);
  EXPECT_EQ(l.on_sample(4, 800 * kMs, 5100 * kMs, false), SampleLedger::Outcome::overtaken_live);
  EXPECT_EQ(l.on_sample(4, 800 * kMs, 5150 * kMs, false), SampleLedger::Outcome::duplicate);
  // A second answer re-sending 3 (the range was asked again) is redundant, not a duplicate.
  EXPECT_EQ(l.on_sample(3, 600 * kMs, 5200 * kMs, true), SampleLedger::Outcome::redundant_backfill);
  st = l.stats();
  EXPECT_EQ(st.delivered, 9u);
  EXPECT_EQ(st.delivered_backfill, 2u);
  EXPECT_EQ(st.missing, 1u);
  EXPECT_EQ(st.duplicates, 2u);
  EXPECT_EQ(st.redundant_backfill, 1u);
  EXPECT_EQ(st.overtaken_live, 1u);
  EXPECT_EQ(st.latency.count, 7u) << "backfilled copies must not count as latency";
  EXPECT_TRUE(l.delivered(3));
  EXPECT_FALSE(l.delivered(7));
}

TEST(SampleLedger, EmptyLedgerKnowsNothing) {
  SampleLedger l;
  EXPECT_EQ(l.stats().known_sent, 0u);
  EXPECT_TRUE(l.missing_ranges(1'000 * kMs, 4).empty());
  EXPECT_FALSE(l.highest().has_value());
}
