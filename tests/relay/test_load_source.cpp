// Source timing (relay/load_source.hpp): drift, jitter and Poisson gaps against their
// definitions (moments of the normal and exponential distributions, with 4-sigma sampling
// tolerances), and the virtual air with jittered sources: loss against offered rate is
// monotonic within the spread over seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "relay/load_source.hpp"
#include "relay/station_config.hpp"
#include "relay/virtual_air.hpp"

namespace ridanet::relay {
namespace {

constexpr TimeNs kPeriod_ns = 10'000'000;  // 100 packets/s

std::vector<TimeNs> schedule(LoadTiming t, int n) {
  LoadSchedule s(t, kPeriod_ns, kPeriod_ns);
  std::vector<TimeNs> out;
  for (int i = 0; i < n; ++i) out.push_back(s.pop_ns());
  return out;
}

TEST(LoadSource, PeriodicClockDriftScalesThePeriodByThePpm) {
  // A crystal 50 ppm fast (CTS SA324 stability code 5): 1e6 periods end 50 periods early.
  LoadTiming t;
  t.clock_ppm = 50.0;
  const auto v = schedule(t, 1'000'001);
  const double span = static_cast<double>(v.back() - v.front());
  EXPECT_NEAR(span, 1e6 * kPeriod_ns / (1.0 + 50e-6), 1.0);
  EXPECT_NEAR(1e6 * kPeriod_ns - span, 50.0 * kPeriod_ns, 0.01 * kPeriod_ns);
  t.clock_ppm = 0.0;
  const auto ideal = schedule(t, 3);
  EXPECT_EQ(ideal, (std::vector<TimeNs>{kPeriod_ns, 2 * kPeriod_ns, 3 * kPeriod_ns}));
}

TEST(LoadSource, JitterHasTheGivenRmsAndNoDrift) {
  LoadTiming t;
  t.kind = LoadKind::jittered;
  t.jitter_rms_ns = 200'000;
  t.seed = 7;
  constexpr int kN = 20'000;
  const auto v = schedule(t, kN);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double d = static_cast<double>(v[static_cast<std::size_t>(i)] - (i + 1) * kPeriod_ns);
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / kN;
  const double rms = std::sqrt(sum2 / kN - mean * mean);
  // Normal: the sample mean has sigma/sqrt(N) spread, the sample sd about sigma/sqrt(2N).
  EXPECT_NEAR(mean, 0.0, 4.0 * 200'000 / std::sqrt(kN));
  EXPECT_NEAR(rms, 200'000, 4.0 * 200'000 / std::sqrt(2.0 * kN));
  EXPECT_TRUE(std::is_sorted(v.begin(), v.end()));
  EXPECT_EQ(v, schedule(t, kN));  // a pure function of the seed
  t.seed = 8;
  EXPECT_NE(v, schedule(t, kN));
}

TEST(LoadSource, PoissonGapsAreExponentialWithTheNominalMean) {
  LoadTiming t;
  t.kind = LoadKind::poisson;
  t.seed = 3;
  constexpr int kN = 40'000;
  const auto v = schedule(t, kN + 1);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double g =
        static_cast<double>(v[static_cast<std::size_t>(i) + 1] - v[static_cast<std::size_t>(i)]);
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / kN;
  const double sd = std::sqrt(sum2 / kN - mean * mean);
  // Exponential: sd = mean; the sample mean's spread is mean/sqrt(N).
  EXPECT_NEAR(mean, kPeriod_ns, 4.0 * kPeriod_ns / std::sqrt(kN));
  EXPECT_NEAR(sd / mean, 1.0, 0.03);
}

TEST(LoadSource, NamesRoundTrip) {
  for (LoadKind k : {LoadKind::periodic, LoadKind::jittered, LoadKind::poisson}) {
    EXPECT_EQ(parse_load_kind(load_kind_name(k)), k);
  }
  EXPECT_FALSE(parse_load_kind("bursty"));
}

// Loss over seeds of a 4-hop string in 5" drill pipe (one station per 9.14 m joint), fixed
// routes, with a jittered source (1 ms rms, a crystal 20 ppm fast).
struct Spread {
  double min = 1e9, median = 0.0, max = -1e9;
};
Spread loss_over_seeds(double packets_per_s, int seeds) {
  Scenario s = default_scenario();
  s.stations = 5;
  std::vector<double> loss;
  for (int k = 1; k <= seeds; ++k) {
    StationConfigOptions so;
    so.route = RoutePolicy::fixed();
    so.seed = static_cast<std::uint64_t>(k);
    VirtualAirOptions o;
    o.stream.sample_rate_hz = 2.0 * packets_per_s;  // 2 samples per packet
    o.source_duration_ns = 20'000'000'000;
    o.drain_ns = 5'000'000'000;
    LoadTiming t;
    t.kind = LoadKind::jittered;
    t.jitter_rms_ns = 1'000'000;
    t.clock_ppm = kCrystalTolerancePpm;
    t.seed = 100 + static_cast<std::uint64_t>(k);
    o.load = t;
    VirtualAir air(derive_station_configs(s, so), o);
    const VirtualAirReport r = air.run();
    if (std::getenv("LOSS_DEBUG")) {
      std::printf("  seed %d drops:", k);
      for (auto d : r.uplink_drops) std::printf(" %llu", static_cast<unsigned long long>(d));
      std::printf(" held %llu\n", static_cast<unsigned long long>(r.uplink_held_at_end));
    }
    loss.push_back(100.0 * static_cast<double>(r.stream.sent - r.stream.delivered) /
                   static_cast<double>(r.stream.sent));
  }
  std::sort(loss.begin(), loss.end());
  return {loss.front(), loss[loss.size() / 2], loss.back()};
}

TEST(LoadSource, JitteredLossAgainstRateIsMonotonicWithinTheSeedSpread) {
  const std::vector<double> rates{10, 15, 20, 25, 30, 35, 40};
  std::vector<Spread> s;
  for (double r : rates) {
    s.push_back(loss_over_seeds(r, 5));
    std::printf("4 hops, %.0f packets/s jittered: loss min %.2f median %.2f max %.2f %%\n", r,
                s.back().min, s.back().median, s.back().max);
  }
  for (std::size_t i = 1; i < s.size(); ++i) {
    // A higher offered rate never loses less than the lower rate's best seed.
    EXPECT_GE(s[i].max, s[i - 1].min) << rates[i] << " vs " << rates[i - 1];
    // ... and its median is not below the lower rate's spread.
    EXPECT_GE(s[i].median + 1e-9, s[i - 1].min) << rates[i];
  }
  EXPECT_EQ(s.front().max, 0.0);    // well below capacity: nothing lost
  EXPECT_GT(s.back().median, 1.0);  // far above it: loss
}

}  // namespace
}  // namespace ridanet::relay
