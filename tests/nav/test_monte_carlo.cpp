// The thesis experiment (section 3.1.4-3.1.5) on the shared IMU simulator. The thesis' numbers
// (R-IDA 0.9802 deg, ZUPT 1.6720 deg mean azimuth error) are reported in docs/nav-results.md,
// not asserted: what is asserted is physics --
//  * R-IDA's final azimuth sigma is below ZUPT's (rotation + encoder vs static drift);
//  * with the ADIS16488A (0.2 deg/s turn-on bias) ZUPT's azimuth drifts by tens of degrees in
//    2 min (0.2 deg/s x 120 s = 24 deg, 1 sigma), R-IDA's does not;
//  * the filter's azimuth sigma is honest within a factor: mean (error/sigma)^2 below 4;
//  * same seed, same numbers.
#include <gtest/gtest.h>

#include <cmath>

#include <random>

#include "nav/attitude.hpp"
#include "nav/monte_carlo.hpp"

using namespace ridanet::nav;

namespace {
MonteCarloResult run(const char* imu, int runs, std::uint64_t seed) {
  MonteCarloConfig c;
  c.preset = imu_preset_by_name(imu);
  c.runs = runs;
  c.seed = seed;
  c.thesis_metric_runs = 0;  // the replica is tested in test_thesis_replica.cpp
  return run_thesis_monte_carlo(c);
}
}  // namespace

TEST(MonteCarlo, FilterNoiseFoldsShortGaussMarkovIntoWhiteNoise) {
  ImuErrorParams e;
  e.gyro.white_noise_density = 1e-3;
  e.gyro.gauss_markov_sigma = 2e-4;
  e.gyro.gauss_markov_correlation_time_s = 5.0;  // Memsense, thesis App. C
  e.accel.gauss_markov_sigma = 1e-3;
  e.accel.gauss_markov_correlation_time_s = 100.0;
  const FilterNoise n = filter_noise_for(e, 1.0 / 150.0);
  EXPECT_NEAR(n.gyro_arw_rad_per_sqrt_s, std::sqrt(1e-6 + 2.0 * 4e-8 * 5.0), 1e-15);
  EXPECT_EQ(n.gyro_bias_rw_radps_per_sqrt_s, 0.0);
  EXPECT_NEAR(n.accel_bias_rw_mps2_per_sqrt_s, 1e-3 * std::sqrt(2.0 / 100.0), 1e-15);
}

TEST(MonteCarlo, MemsenseRidaEndsMoreCertainThanZupt) {
  const MonteCarloResult r = run("memsense", 12, 3);
  ASSERT_EQ(r.rida.azimuth_error_deg.size(), 12u);
  EXPECT_LT(r.rida.mean_sigma_deg, r.zupt.mean_sigma_deg);
  EXPECT_LT(r.rida.mean_nees_azimuth, 4.0);
  EXPECT_LT(r.zupt.mean_nees_azimuth, 4.0);
  RecordProperty("rida_mean_abs_deg", std::to_string(r.rida.mean_abs_error_deg));
  RecordProperty("zupt_mean_abs_deg", std::to_string(r.zupt.mean_abs_error_deg));
}

TEST(MonteCarlo, Adis16488aZuptDriftsRidaDoesNot) {
  const MonteCarloResult r = run("adis16488a", 12, 4);
  EXPECT_GT(r.zupt.rms_error_deg, 10.0);
  EXPECT_LT(r.rida.rms_error_deg, 4.0);
  EXPECT_LT(r.rida.mean_abs_error_deg, 0.25 * r.zupt.mean_abs_error_deg);
  EXPECT_LT(r.rida.mean_nees_azimuth, 4.0);
}

TEST(MonteCarlo, SameSeedSameNumbers) {
  const MonteCarloResult a = run("memsense", 2, 9);
  const MonteCarloResult b = run("memsense", 2, 9);
  EXPECT_EQ(a.rida.azimuth_error_deg, b.rida.azimuth_error_deg);
  EXPECT_EQ(a.zupt.azimuth_error_deg, b.zupt.azimuth_error_deg);
  const MonteCarloResult c = run("memsense", 2, 10);
  EXPECT_NE(a.rida.azimuth_error_deg, c.rida.azimuth_error_deg);
}

TEST(MonteCarlo, RejectsZeroRuns) {
  MonteCarloConfig c;
  c.runs = 0;
  EXPECT_THROW(run_thesis_monte_carlo(c), std::invalid_argument);
}

// ---- Bounds and consistency (issue 12) -------------------------------------------------------

TEST(MonteCarlo, GyrocompassBoundMatchesAnIndependentEstimatorSimulation) {
  // Independent computation: the least-squares gyrocompass of two horizontal gyros averaged over
  // T, psi = atan2(-w_y, w_x), each average carrying white noise N / sqrt(T). Its spread over
  // many draws is the Cramer-Rao bound when the bound is small.
  const double lat = 51.0794278 * kDegToRad;
  const double arw = 0.15 * kDegToRad / 60.0;  // STIM300, 0.15 deg/sqrt(h)
  const double t = 1800.0;
  const double w = 7.292115e-5 * std::cos(lat);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  const double psi = 70.0 * kDegToRad;
  double sum_sq = 0.0;
  const int draws = 20000;
  for (int i = 0; i < draws; ++i) {
    const double wx = w * std::cos(psi) + arw / std::sqrt(t) * n01(rng);
    const double wy = -w * std::sin(psi) + arw / std::sqrt(t) * n01(rng);
    const double e = wrap_pi(std::atan2(-wy, wx) - psi);
    sum_sq += e * e;
  }
  const double spread = std::sqrt(sum_sq / draws);
  EXPECT_NEAR(gyrocompass_azimuth_bound_rad(arw, lat, t) / spread, 1.0, 0.03);
}

TEST(MonteCarlo, BoundReproducesThePublishedTwoMinuteFigures) {
  // Issue 12 (computed outside the project): one 2-minute stop at the thesis lab,
  // ~112 deg (Memsense, effective ARW with its 5 s drift folded in), 8.6 deg (ADIS16488A),
  // 5.0 deg (STIM300).
  const double lat = 51.0794278 * kDegToRad;
  const std::pair<const char*, double> cases[] = {
      {"memsense", 112.0}, {"adis16488a", 8.6}, {"stim300", 5.0}};
  for (const auto& [name, published] : cases) {
    const FilterNoise n = filter_noise_for(imu_error_params(imu_preset_by_name(name)), 1.0 / 150);
    const double bound_deg =
        gyrocompass_azimuth_bound_rad(n.gyro_arw_rad_per_sqrt_s, lat, 120.0) * kRadToDeg;
    EXPECT_NEAR(bound_deg / published, 1.0, 0.02) << name << ": " << bound_deg;
  }
}

TEST(MonteCarlo, EveryStateNeesOfRidaIsInItsBandForAdis16488a) {
  // 24 runs: each state's mean NEES is tested against its chi-square(24)/24 band, widened
  // (Bonferroni) for the 2 x 14 states tested together: z = 2.91 (5 % family-wise).
  constexpr int kRuns = 24;
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("adis16488a");
  c.runs = kRuns;
  c.seed = 21;
  c.thesis_metric_runs = 0;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  const NeesBand band = nees_band(kRuns, 1, 2.91);
  for (const MethodSummary* s : {&r.rida}) {
    for (int i = 0; i < kStateCount; ++i) {
      if (!s->nees.used(i)) continue;
      // Velocity is left out, knowingly: the simulated capsule is perfectly still, so every
      // ZUPT is noise-free while the filter (rightly, for a real tool) assumes 1 cm/s of
      // residual motion; its velocity NEES is then ~R/P < 1 for any R > 0. See
      // docs/nav-results.md, "what is still open".
      if (i < kAttitude) continue;
      EXPECT_TRUE(band.contains(s->nees.mean(i)))
          << (s == &r.rida ? "rida " : "zupt ") << state_name(i) << ": " << s->nees.mean(i)
          << " outside [" << band.low << ", " << band.high << "]";
    }
  }
}
