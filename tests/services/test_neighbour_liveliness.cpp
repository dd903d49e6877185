// A neighbour's liveliness against its samples (services/relay_station/neighbour_liveliness.hpp),
// with the 1 s lease of topics::kStationLease and a neighbour writing a sample at least every
// 2/3 s (station_air.hpp: liveliness assertions in between), judged within 5/6 s. The first case is
// what the Fast DDS freeze run showed (BENCHMARKS.md section 10): the thawed relay got "neighbour 1
// not alive" with its last sample 0.000 s before, and no "alive again" for the rest of the run
// while neighbour 1's samples kept coming.
#include <gtest/gtest.h>

#include "services/relay_station/neighbour_liveliness.hpp"

using ridanet::station::NeighbourLiveliness;

namespace {
constexpr int64_t kMs = 1'000'000;
constexpr int64_t kLease = 1000 * kMs;
constexpr int64_t kWindow = 833'333'333;  // five sixths of the lease
}  // namespace

TEST(NeighbourLiveliness, AStaleLossWhileSamplesComeIsOverruledUntilTheyStop) {
  NeighbourLiveliness j(kLease);
  ASSERT_EQ(j.window_ns(), kWindow);
  j.begin();
  EXPECT_TRUE(j.judge(1, true, true, 0, 0).alive);
  // DDS reports it not alive for good at 5 s; its samples keep coming every 300 ms.
  for (int64_t t = 5000 * kMs; t < 9000 * kMs; t += 300 * kMs) {
    j.begin();
    const auto v = j.judge(1, true, false, t - 1 * kMs, t);
    EXPECT_TRUE(v.alive) << "a neighbour whose samples come counted dead at " << t;
    EXPECT_TRUE(v.overruled);
    EXPECT_EQ(v.newly_overruled, t == 5000 * kMs);
    EXPECT_EQ(j.next_check_ns(), t - 1 * kMs + kWindow);
  }
  EXPECT_EQ(j.overruled(), 1u);
  // They stop (last at 8.9 s): dead five sixths of a lease later, when the check is due.
  j.begin();
  EXPECT_FALSE(j.judge(1, true, false, 8899 * kMs, 8899 * kMs + kWindow).alive);
  EXPECT_EQ(j.next_check_ns(), std::numeric_limits<int64_t>::max());
}

TEST(NeighbourLiveliness, ARealLossIsNeitherOverruledNorDelayed) {
  NeighbourLiveliness j(kLease);
  j.begin();
  EXPECT_TRUE(j.judge(2, true, true, 0, 0).alive);
  // DDS says not alive a lease after the last sample (at 3 s): believed at once.
  j.begin();
  const auto v = j.judge(2, true, false, 3000 * kMs, 4000 * kMs);
  EXPECT_FALSE(v.alive);
  EXPECT_FALSE(v.overruled);
  EXPECT_EQ(j.overruled(), 0u);
}

TEST(NeighbourLiveliness, AThawedStationsLossesStandUntilTheBacklogComes) {
  NeighbourLiveliness j(kLease);
  j.begin();
  EXPECT_TRUE(j.judge(3, true, true, 0, 0).alive);
  // Frozen 3 s: on waking DDS reports the loss before the backlog is delivered.
  j.begin();
  EXPECT_FALSE(j.judge(3, true, false, 0, 3058 * kMs).alive);
  // The backlog's first sample 1 ms later: alive again, whatever DDS says.
  j.begin();
  EXPECT_TRUE(j.judge(3, true, false, 3059 * kMs, 3059 * kMs).alive);
  // Unmatched (its writer gone) is never alive by samples.
  j.begin();
  EXPECT_FALSE(j.judge(3, false, false, 3100 * kMs, 3100 * kMs).alive);
}
