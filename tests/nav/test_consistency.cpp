// Chi-square band of a per-state mean NEES (nav/consistency.hpp) against tabulated values.
#include <gtest/gtest.h>

#include <random>

#include "nav/consistency.hpp"

using namespace ridanet::nav;

TEST(Consistency, WilsonHilfertyMatchesTabulatedChiSquare) {
  // NIST/SEMATECH e-Handbook table 1.3.6.7.4, k = 100: 2.5 % 74.222, 97.5 % 129.561.
  EXPECT_NEAR(chi_square_quantile_wh(100, -1.959964), 74.222, 0.04);
  EXPECT_NEAR(chi_square_quantile_wh(100, 1.959964), 129.561, 0.06);
}

TEST(Consistency, StandardNormalQuantileMatchesTables) {
  // NIST/SEMATECH e-Handbook table 1.3.6.7.1: z(0.975) = 1.96, z(0.995) = 2.576; Abramowitz &
  // Stegun 26.2: z(0.999) = 3.090232.
  EXPECT_NEAR(standard_normal_quantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(standard_normal_quantile(0.995), 2.575829, 1e-6);
  EXPECT_NEAR(standard_normal_quantile(0.999), 3.090232, 1e-6);
  EXPECT_NEAR(standard_normal_quantile(0.5), 0.0, 1e-9);
  // 28 tests at 5 % family-wise: z(1 - 0.05 / 56) = 3.123735 (Python statistics.NormalDist,
  // an independent implementation).
  EXPECT_NEAR(bonferroni_z(0.05, 28), 3.1237, 1e-3);
  EXPECT_THROW(standard_normal_quantile(1.0), std::invalid_argument);
}

TEST(Consistency, BandFor200RunsIsTheIssuesBand) {
  // chi2_0.025(200) = 162.728, chi2_0.975(200) = 241.058 (e.g. R qchisq): [0.814, 1.205].
  const NeesBand b = nees_band_95(200);
  EXPECT_NEAR(b.low, 162.728 / 200, 1e-3);
  EXPECT_NEAR(b.high, 241.058 / 200, 1e-3);
}

TEST(Consistency, PerStateNeesOfDrawsFromPIsInBandAndOffWhenPIsWrong) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  StateMatrix p = StateMatrix::Zero();
  for (int i = 0; i < kStateCount - 1; ++i) p(i, i) = (i + 1) * 1e-3;  // last state: unused
  PerStateNees good, over;
  for (int r = 0; r < 400; ++r) {
    StateVector e = StateVector::Zero();
    for (int i = 0; i < kStateCount - 1; ++i) e(i) = std::sqrt(p(i, i)) * n01(rng);
    good.add(e, p);
    StateMatrix p_small = p;
    p_small(kAttitude + 2, kAttitude + 2) *= 0.5;  // claims twice the information it has
    over.add(e, p_small);
  }
  // 13 states tested at once: z = 3.5 per state keeps the family-wise false alarm below 0.7 %.
  const NeesBand b = nees_band(400, 1, 3.5);
  for (int i = 0; i < kStateCount - 1; ++i) {
    EXPECT_TRUE(good.used(i));
    EXPECT_TRUE(b.contains(good.mean(i))) << state_name(i) << " " << good.mean(i);
  }
  EXPECT_FALSE(good.used(kStateCount - 1));
  EXPECT_GT(over.mean(kAttitude + 2), b.high);
  EXPECT_NEAR(good.pooled_mean(), kStateCount - 1, 1.0);
  EXPECT_EQ(state_name(kAttitude + 2), "att_d");
}

// The per-state median tells heavy tails from a too-small variance. The chi-square(1) median is
// the square of the normal distribution's upper quartile, 0.67449^2 = 0.4549 (P(|Z| < 0.67449)
// = 0.5; 0.6745 in any normal table).
TEST(Consistency, PerStateMedianSeparatesHeavyTailsFromATooSmallVariance) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  StateMatrix p = StateMatrix::Identity() * 1e-4;
  PerStateNees good, small, tails;
  for (int r = 0; r < 2000; ++r) {
    StateVector e;
    for (int i = 0; i < kStateCount; ++i) e(i) = 1e-2 * n01(rng);
    good.add(e, p);
    small.add(e, p * 0.5);         // the variance is half the truth's: mean and median x2
    if (r % 40 == 0) e(0) *= 5.0;  // 2.5 % of the runs 5 sigma out: the mean grows, not
    tails.add(e, p);               // the median
  }
  // Sampling sigma of a median of 2000 chi-square(1) draws ~0.02.
  EXPECT_NEAR(good.median(0), 0.4549, 0.07);
  EXPECT_NEAR(small.median(0), 2.0 * 0.4549, 0.14);
  EXPECT_GT(tails.mean(0), 1.4);
  EXPECT_NEAR(tails.median(0), 0.4549, 0.07);
}
