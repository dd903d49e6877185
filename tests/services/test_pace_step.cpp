// Pace real in steps (services/relay_station/pace_step.hpp): where a station may decide up to,
// and when the wall clock lets a pending decision be taken.
#include "services/relay_station/pace_step.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace {

using ridanet::station::PaceStep;
constexpr int64_t kMs = 1'000'000;

TEST(PaceStep, DecidesUpToTheLastBoundaryTheWallClockPassed) {
  const PaceStep s(100 * kMs);
  EXPECT_EQ(s.pace_at(0), 0);
  EXPECT_EQ(s.pace_at(99 * kMs), 0);
  EXPECT_EQ(s.pace_at(100 * kMs), 100 * kMs);
  EXPECT_EQ(s.pace_at(250 * kMs + 7), 200 * kMs);
  // Before the epoch (a host whose clock is behind): the wall clock itself, nothing decided.
  EXPECT_EQ(s.pace_at(-30 * kMs), -30 * kMs);
}

TEST(PaceStep, APendingDecisionWaitsForTheNextBoundary) {
  const PaceStep s(100 * kMs);
  EXPECT_EQ(s.decidable_from(100 * kMs), 100 * kMs);
  EXPECT_EQ(s.decidable_from(100 * kMs + 1), 200 * kMs);
  EXPECT_EQ(s.decidable_from(199 * kMs), 200 * kMs);
  // The wake it gives lets the decision be taken: the pace there reaches it, and not sooner.
  for (int64_t t : {1LL, 99'999'999LL, 100'000'001LL, 1'234'567'891LL}) {
    EXPECT_GE(s.pace_at(s.decidable_from(t)), t) << t;
    EXPECT_LT(s.pace_at(s.decidable_from(t) - 1), t) << t;
  }
}

TEST(PaceStep, NoStepIsTheWallClockItself) {
  const PaceStep s(0);
  EXPECT_EQ(s.pace_at(123'456'789), 123'456'789);
  EXPECT_EQ(s.decidable_from(123'456'789), 123'456'789);
  EXPECT_EQ(PaceStep(-5).step_ns(), 0);
}

TEST(PaceStep, NeverStaysNever) {
  const PaceStep s(100 * kMs);
  constexpr int64_t never = std::numeric_limits<int64_t>::max();
  EXPECT_EQ(s.decidable_from(never), never);
  EXPECT_EQ(s.decidable_from(never - 1), never - 1);
}

}  // namespace
