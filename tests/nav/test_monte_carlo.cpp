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

#include <functional>
#include <initializer_list>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "nav/attitude.hpp"
#include "nav/consistency.hpp"
#include "nav/imu_error_model.hpp"
#include "nav/imu_preset.hpp"
#include "nav/monte_carlo.hpp"
#include "nav/navigator.hpp"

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

TEST(MonteCarlo, FilterNoiseGivesShortGaussMarkovDriftsTheirOwnStates) {
  ImuErrorParams e;
  e.gyro.white_noise_density = 1e-3;
  e.gyro.gauss_markov_sigma = 2e-4;
  e.gyro.gauss_markov_correlation_time_s = 5.0;  // Memsense, thesis App. C
  e.accel.gauss_markov_sigma = 1e-3;
  e.accel.gauss_markov_correlation_time_s = 100.0;
  const FilterNoise n = filter_noise_for(e, 1.0 / 150.0);
  // The 5 s drift is a drift state with the unit's sigma and tau, not white noise...
  EXPECT_EQ(n.gyro_arw_rad_per_sqrt_s, 1e-3);
  EXPECT_EQ(n.gyro_drift_sigma_radps, 2e-4);
  EXPECT_EQ(n.gyro_drift_tau_s, 5.0);
  EXPECT_EQ(n.gyro_bias_rw_radps_per_sqrt_s, 0.0);
  // ... and the bound still sees its long-term density 2 sigma^2 tau.
  EXPECT_NEAR(effective_arw_rad_per_sqrt_s(n), std::sqrt(1e-6 + 2.0 * 4e-8 * 5.0), 1e-15);
  // A 100 s drift stays a bias random walk (no drift state).
  EXPECT_FALSE(n.has_accel_drift());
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
        gyrocompass_azimuth_bound_rad(effective_arw_rad_per_sqrt_s(n), lat, 120.0) * kRadToDeg;
    EXPECT_NEAR(bound_deg / published, 1.0, 0.02) << name << ": " << bound_deg;
  }
}

namespace {

// Every state's mean NEES of both methods against its chi-square(runs)/runs band, widened
// (Bonferroni) for the number of states tested together at 5 % family-wise: the band is
// computed from chi-square, not typed in. `open` lists states known to be outside their band
// at 200 runs (docs/nav-results.md, "what is still open"), each with its reason; they are
// listed in the test's properties, not tested.
struct OpenState {
  AidingMethod method;
  int index;
  const char* reason;
};

MonteCarloResult expect_every_state_in_band(
    const char* imu, int runs, std::uint64_t seed, const std::vector<OpenState>& open,
    const std::function<void(MonteCarloConfig&)>& change = {}) {
  MonteCarloConfig c;
  c.preset = imu_preset_by_name(imu);
  c.runs = runs;
  c.seed = seed;
  c.thesis_metric_runs = 0;
  if (change) change(c);
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  auto is_open = [&open](AidingMethod m, int i) {
    for (const OpenState& o : open) {
      if (o.method == m && o.index == i) return true;
    }
    return false;
  };
  int tests = 0;
  for (const auto& [m, s] :
       {std::pair{AidingMethod::kRida, &r.rida}, {AidingMethod::kZupt, &r.zupt}}) {
    for (int i = 0; i < kStateCount; ++i) tests += s->nees.used(i) && !is_open(m, i) ? 1 : 0;
  }
  const NeesBand band = nees_band(runs, 1, bonferroni_z(0.05, tests));
  ::testing::Test::RecordProperty("band",
                                  std::to_string(band.low) + " " + std::to_string(band.high));
  for (const OpenState& o : open) {
    ::testing::Test::RecordProperty(
        std::string(to_string(o.method)) + "_" + std::string(state_name(o.index)), o.reason);
  }
  for (const auto& [m, s] :
       {std::pair{AidingMethod::kRida, &r.rida}, {AidingMethod::kZupt, &r.zupt}}) {
    EXPECT_EQ(s->nees.runs(), runs);
    if (s->nees.runs() != runs) return r;
    for (int i = 0; i < kStateCount; ++i) {
      if (!s->nees.used(i) || is_open(m, i)) continue;
      EXPECT_TRUE(band.contains(s->nees.mean(i)))
          << imu << " " << to_string(m) << " " << state_name(i) << ": " << s->nees.mean(i)
          << " outside [" << band.low << ", " << band.high << "] (" << runs << " runs, " << tests
          << " states)";
    }
  }
  return r;
}

constexpr const char* kGyroScaleUnobservable =
    "spin-axis gyro scale never excited without rotation; the simulated unit has no scale "
    "spread (truth 0) against the 1 % prior of thesis Table 3.4";

}  // namespace

TEST(MonteCarlo, EveryStateNeesIsInItsBandForAdis16488a) {
  expect_every_state_in_band(
      "adis16488a", 24, 21,
      {{AidingMethod::kZupt, kGyroScaleZ, kGyroScaleUnobservable},
       {AidingMethod::kZupt, kAccelBias + 2,
        "vertical channel: the estimated tilt couples db_h into db_z to first order, the true "
        "coupling is second order (0.52 over 200 runs; docs/nav-results.md item 7)"}});
}

TEST(MonteCarlo, EveryStateNeesIsInItsBandForStim300) {
  expect_every_state_in_band("stim300", 24, 22, {});
}

TEST(MonteCarlo, EveryStateNeesIsInItsBandForMemsense) {
  // With the 5 s gyro / 15 s accelerometer drifts as drift states (they were folded into white
  // noise: velocity and R-IDA tilt under-confident, 0.27-0.74 over 200 runs).
  expect_every_state_in_band("memsense", 24, 23,
                             {{AidingMethod::kZupt, kGyroScaleZ, kGyroScaleUnobservable},
                              {AidingMethod::kZupt, kAccelBias + 2,
                               "vertical channel, as for the ADIS16488A (0.49 over 200 runs)"}});
}

namespace {
// One state of one method's summary, for the tests that check a chosen set of states.
struct Case {
  const MethodSummary* s;
  const char* method;
  int index;
};
// Each state's mean NEES in the chi-square band for `runs`, Bonferroni over the set.
void expect_cases_in_band(const std::vector<Case>& cases, int runs) {
  const NeesBand band = nees_band(runs, 1, bonferroni_z(0.05, static_cast<int>(cases.size())));
  ::testing::Test::RecordProperty("band",
                                  std::to_string(band.low) + " " + std::to_string(band.high));
  for (const Case& k : cases) {
    ASSERT_TRUE(k.s->nees.used(k.index)) << state_name(k.index);
    EXPECT_TRUE(band.contains(k.s->nees.mean(k.index)))
        << k.method << " " << state_name(k.index) << ": " << k.s->nees.mean(k.index) << " outside ["
        << band.low << ", " << band.high << "]";
  }
}
}  // namespace

TEST(MonteCarlo, MemsenseVelocityAndTiltAreConsistentWithDriftStates) {
  // The states the folded drifts left under-confident (200 runs before: velocity 0.50-0.74,
  // R-IDA tilt 0.27-0.42; nav-trust section 5), and the drift states themselves, against the
  // chi-square band for these runs (Bonferroni for the states tested together). Before the
  // drift states the R-IDA tilt was below this band's low end.
  constexpr int kRuns = 60;
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("memsense");
  c.runs = kRuns;
  c.seed = 24;
  c.thesis_metric_runs = 0;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  std::vector<Case> cases;
  for (int k = 0; k < 3; ++k) {
    cases.push_back({&r.rida, "rida", kVelocity + k});
    cases.push_back({&r.zupt, "zupt", kVelocity + k});
    cases.push_back({&r.rida, "rida", kGyroDrift + k});
    cases.push_back({&r.rida, "rida", kAccelDrift + k});
  }
  cases.push_back({&r.rida, "rida", kAttitude + 0});
  cases.push_back({&r.rida, "rida", kAttitude + 1});
  expect_cases_in_band(cases, kRuns);
}

TEST(MonteCarlo, SpinAxisScaleDrawnFromItsPriorIsInBandWithoutTheSpinUpOutage) {
  // Truth drawn from the filter's 1 % spin-axis scale prior (the preset gives no spread): the
  // ZUPT stop's never-excited scale state then scores about 1 instead of 0 (its prior is tested),
  // and R-IDA with the encoder from the start of the rotation is in band too.
  expect_every_state_in_band("adis16488a", 24, 21,
                             {{AidingMethod::kZupt, kAccelBias + 2, "vertical channel (item 7)"}},
                             [](MonteCarloConfig& c) {
                               c.scale_from_prior = true;
                               c.outage = {c.static_s, c.static_s};
                             });
}

TEST(MonteCarlo, SpinAxisScaleFromItsPriorBreaksRidaAcrossTheSpinUpOutage) {
  // The same truth with the thesis' 15 s reference outage at the start of the rotation:
  // 1 % x 4.9 rad/s x 15 s = 0.74 rad of spin-axis angle goes unobserved before the first
  // encoder update, beyond the small-angle error state (40 runs: tilt NEES 130-160). Asserted so
  // that a filter that survives it is noticed (and the 1 % prior revisited).
  constexpr int kRuns = 12;
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("adis16488a");
  c.runs = kRuns;
  c.seed = 21;
  c.thesis_metric_runs = 0;
  c.scale_from_prior = true;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 3));
  EXPECT_GT(r.rida.nees.mean(kAttitude + 0), band.high);
  EXPECT_GT(r.rida.nees.mean(kGyroScaleZ), band.high);
  EXPECT_TRUE(band.contains(r.zupt.nees.mean(kGyroScaleZ))) << r.zupt.nees.mean(kGyroScaleZ);
}

TEST(MonteCarlo, CurrentAttitudeJacobianMakesAdis16488aZuptOverconfident) {
  // The test above can fail: with C_nb in the Jacobians at the current estimate (the filter
  // before the first-estimate fix) the vertical channel separates tilt from x/y accelerometer
  // bias, which nothing at rest observes (200 runs: tilt NEES 24-26).
  constexpr int kRuns = 24;
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("adis16488a");
  c.runs = kRuns;
  c.seed = 21;
  c.thesis_metric_runs = 0;
  c.first_estimate_attitude = false;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 2));
  EXPECT_GT(r.zupt.nees.mean(kAttitude + 0), band.high);
  EXPECT_GT(r.zupt.nees.mean(kAttitude + 1), band.high);
}

TEST(MonteCarlo, AStillStopMakesTheVelocityOverConservative) {
  // With exact ZUPTs (a perfectly still stop) and R = zupt_sigma^2 > 0 the posterior velocity
  // error is (R / (P + R)) of the prior one while the filter claims P R / (P + R): NEES
  // ~ R / (P + R) < 1. With the residual motion R stands for, it is in its band (above).
  constexpr int kRuns = 24;
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("adis16488a");
  c.runs = kRuns;
  c.seed = 21;
  c.thesis_metric_runs = 0;
  c.zupt_residual_motion = false;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 3));
  for (int k = 0; k < 3; ++k) EXPECT_LT(r.rida.nees.mean(kVelocity + k), band.low) << k;
}

TEST(MonteCarlo, APureLongDriftAxisIsModelledAsGaussMarkov) {
  // STIM300: no bias repeatability (its data sheet gives a range), 0.5 deg/h instability, 1 mrad
  // misalignment. The spin axis' bias is the drift alone: Gauss-Markov with the preset's sigma
  // (0.5 deg/h / 0.61736, the Allan peak of a first-order Markov process) and tau; under spin
  // the x/y gyros also carry M w_z (a constant), without spin they do not.
  const ImuErrorParams stim = imu_error_params(imu_preset_by_name("stim300"));
  const FilterNoise spin = filter_noise_for(stim, 1.0 / 150.0, true);
  EXPECT_EQ(spin.gyro_gauss_markov_axes, Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_NEAR(spin.gyro_bias_sigma_radps, 0.5 / 0.61736 * kDegToRad / 3600.0, 1e-12);
  EXPECT_EQ(spin.gyro_bias_tau_s, 100.0);
  const FilterNoise still = filter_noise_for(stim, 1.0 / 150.0, false);
  EXPECT_EQ(still.gyro_gauss_markov_axes, Eigen::Vector3d::Ones());
  // ADIS16488A: a 0.2 deg/s bias repeatability is part of every axis: constant + walk.
  const FilterNoise adis =
      filter_noise_for(imu_error_params(imu_preset_by_name("adis16488a")), 1.0 / 150.0, false);
  EXPECT_EQ(adis.gyro_gauss_markov_axes, Eigen::Vector3d::Zero());
  EXPECT_EQ(adis.gyro_bias_tau_s, 0.0);
}

TEST(MonteCarlo, GaussMarkovBiasAxesAreInBandOverAStopOfManyCorrelationTimes) {
  // A gyro bias that is a Gauss-Markov drift alone (the STIM300's: no repeatability term) is
  // modelled as that drift, and its estimate must decay with it (e^(-dt/tau)): held, the error
  // gains -b_est/tau, which the state's transition never allows for, and where the encoder sees
  // bias and spin-axis scale together (b + s w at one rate) the scale takes the lag. The
  // STIM300 shows it over 30 minutes (18 tau: R-IDA gyro_bias_z 1.70 / 1.81, gyro_scale_z 1.19 /
  // 1.34 over 50 runs; docs/nav-results.md, branch gbz); the same unit with a 2 deg/h, 30 s
  // drift shows it over a 400 s stop (13 tau) in a few seconds. Band from chi-square
  // (Bonferroni for the states tested together).
  constexpr int kRuns = 24;
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("stim300");
  c.preset.gyro_bias_instability_dph = 2.0;
  c.preset.gyro_correlation_time_s = 30.0;
  c.rotate_s = 400.0;
  c.runs = kRuns;
  c.seed = 41;
  c.thesis_metric_runs = 0;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  ASSERT_EQ(filter_noise_for(imu_error_params(c.preset), 1.0 / 150.0).gyro_gauss_markov_axes,
            Eigen::Vector3d(0.0, 0.0, 1.0));
  const std::vector<Case> cases = {{&r.rida, "rida", kGyroBias + 2},
                                   {&r.rida, "rida", kGyroScaleZ},
                                   {&r.zupt, "zupt", kGyroBias + 0},
                                   {&r.zupt, "zupt", kGyroBias + 1},
                                   {&r.zupt, "zupt", kAttitude + 2}};
  expect_cases_in_band(cases, kRuns);
}

TEST(MonteCarlo, ZuptVerticalBiasIsHalfItsNeesOnALevelTableAndInBandOnAnInclinedOne) {
  // At a ZUPT stop the vertical channel sees d . db_a + g |eps_h|^2 / 2, d the levelled down
  // direction in body axes. On the thesis' level table d's horizontal part is levelling error
  // alone, d_h = -db_h / g, so the filter's first-order ambiguity |d_h|^2 sigma_h^2 claims a
  // variance whose realised error is the second-order -|db_h|^2 / (2 g): per run
  // NEES = |db_h|^2 / (4 sigma_h^2), i.e. chi-square(2) / 4 (mean 0.5; docs/nav-results.md,
  // nav-trust section 4). On an inclined table d_h carries the real tilt, the ambiguity is
  // real, and the state is in its chi-square band: the 0.5 is the level table's, not the
  // filter's. Both bands computed from chi-square (Bonferroni for the two tests); the level
  // one excludes 1, so a filter that became consistent there (or a change of the term) fails.
  constexpr int kRuns = 40;
  const double z = bonferroni_z(0.05, 2);
  auto zupt_vertical_bias_nees = [](double roll_deg) {
    MonteCarloConfig c;
    c.preset = imu_preset_by_name("adis16488a");
    c.runs = kRuns;
    c.seed = 31;
    c.thesis_metric_runs = 0;
    c.table_roll_deg = roll_deg;
    return run_thesis_monte_carlo(c).zupt.nees.mean(kAccelBias + 2);
  };
  const NeesBand consistent = nees_band(kRuns, 1, z);
  const NeesBand chi2_2 = nees_band(kRuns, 2, z);  // mean of chi-square(2) values, / 4 below
  const double level = zupt_vertical_bias_nees(0.0);
  const double inclined = zupt_vertical_bias_nees(30.0);
  RecordProperty("level", std::to_string(level));
  RecordProperty("inclined_30deg", std::to_string(inclined));
  EXPECT_GE(level, chi2_2.low / 4.0) << level;
  EXPECT_LE(level, chi2_2.high / 4.0) << level;
  EXPECT_TRUE(consistent.contains(inclined))
      << inclined << " outside [" << consistent.low << ", " << consistent.high << "]";
}

TEST(MonteCarlo, RejectsATableTiltOfNinetyDegrees) {
  MonteCarloConfig c;
  c.runs = 1;
  c.table_pitch_deg = 90.0;
  EXPECT_THROW(run_thesis_monte_carlo(c), std::invalid_argument);
}

TEST(MonteCarlo, RidaOnAnInclinedStopClaimsNoHeadingItDoesNotHave) {
  // Memsense (no accelerometer misalignment or scale spread, whose product with the gravity the
  // inclined spin turns is a separate open fault), table rolled 30 deg: the gyrocompass bound
  // for one 2-minute stop is 112 deg, so the azimuth sigma must stay at the 2 deg prior (bound
  // combined with it: 2.00 deg, issue 12's aim "within 10 %") and the azimuth and the encoder
  // reference must be in their chi-square bands. With the reference error s taken about the
  // current estimate's spin axis (turned by every tilt correction, at an inclined stop about an
  // axis with a component along it) the filter claimed 1.55 deg and NEES 2.5 (200 runs).
  constexpr int kRuns = 40;
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("memsense");
  c.runs = kRuns;
  c.seed = 32;
  c.thesis_metric_runs = 0;
  c.table_roll_deg = 30.0;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 2));
  RecordProperty("azimuth_sigma_deg", std::to_string(r.rida.mean_sigma_deg));
  RecordProperty("bound_with_prior_deg", std::to_string(r.azimuth_bound_with_prior_deg));
  EXPECT_NEAR(r.rida.mean_sigma_deg / r.azimuth_bound_with_prior_deg, 1.0, 0.10);
  for (const int i : {kAttitude + 2, int{kSpinReference}}) {
    EXPECT_TRUE(band.contains(r.rida.nees.mean(i)))
        << state_name(i) << ": " << r.rida.nees.mean(i) << " outside [" << band.low << ", "
        << band.high << "]";
  }
}

TEST(MonteCarlo, RejectsAZeroRidaRate) {
  MonteCarloConfig c;
  c.runs = 1;
  c.rida_rate_dps = 0.0;
  EXPECT_THROW(run_thesis_monte_carlo(c), std::invalid_argument);
}

TEST(MonteCarlo, EveryStateNeesIsInItsBandForAdis16488aSpinningTheOtherWay) {
  // The capsule's motor turns either way; the reversed spin must be as consistent as the
  // thesis' (EveryStateNeesIsInItsBandForAdis16488a: same runs, seed and open states).
  expect_every_state_in_band(
      "adis16488a", 24, 21,
      {{AidingMethod::kZupt, kGyroScaleZ, kGyroScaleUnobservable},
       {AidingMethod::kZupt, kAccelBias + 2,
        "vertical channel: the estimated tilt couples db_h into db_z to first order, the true "
        "coupling is second order (0.52 over 200 runs; docs/nav-results.md item 7)"}},
      [](MonteCarloConfig& c) { c.rida_rate_dps = -kRidaRate_dps; });
}

TEST(MonteCarlo, SpinSenseSetsTheXyGyroBiasTheStopStartsWith) {
  // Under the spin w the x/y gyros read b + M_xz,yz w: the effective bias the filter's x/y
  // bias states start the stop with is b + M w for one sense and b - M w for the other, the
  // same unit. Its start NEES is computed here a second way, from the unit's drawn errors
  // (ImuErrorModel, the Monte Carlo's per-run seeds) against the prior the filter states
  // (turn-on and Gauss-Markov spread, plus the spin-up's sigma_M^2 w^2). Seed 23's 24 units
  // draw b_x and M_xz with the same sign more often than not: + 1.55, - 0.66 (y: 1.09 / 0.95).
  // A stop observes the x/y bias weakly (the R-IDA end error is about 0.63 of the start's),
  // so the end NEES follows the start's: a sample of units, not the spin sense, is what made
  // seeds 1-6 look over-confident on x for + only (docs/nav-results.md, branch spinsign).
  constexpr int kRuns = 24;
  constexpr std::uint64_t kSeed = 23;
  const ImuPreset preset = imu_preset_by_name("adis16488a");
  const ImuErrorParams params = imu_error_params(preset, CalibrationState::kCalibrated);
  const double w = kRidaRate_dps * kDegToRad;
  const double prior_b = initial_sigma_for(params, 2.0 * kDegToRad).gyro_bias_radps;
  const double var0 = prior_b * prior_b + std::pow(params.gyro.misalignment_sigma_rad * w, 2);
  std::map<double, MonteCarloResult> by_sense;
  for (const double sense : {1.0, -1.0}) {
    MonteCarloConfig c;
    c.preset = preset;
    c.runs = kRuns;
    c.seed = kSeed;
    c.thesis_metric_runs = 0;
    c.rida_rate_dps = sense * kRidaRate_dps;
    by_sense[sense] = run_thesis_monte_carlo(c);
    for (int axis = 0; axis < 2; ++axis) {
      double expected = 0.0;
      for (int run = 0; run < kRuns; ++run) {
        const ImuErrorModel unit(params, derive_seed(kSeed, static_cast<std::uint64_t>(run) + 1));
        const RealisedTriadErrors& g = unit.gyro_errors();
        expected += std::pow(g.bias(axis) + sense * w * g.scale_misalignment(axis, 2), 2) / var0;
      }
      expected /= kRuns;
      const double got = by_sense[sense].rida.nees_start.mean(kGyroBias + axis);
      RecordProperty(
          std::string(sense > 0 ? "plus_" : "minus_") + std::string(state_name(kGyroBias + axis)),
          std::to_string(got) + " start, " +
              std::to_string(by_sense[sense].rida.nees.mean(kGyroBias + axis)) + " end");
      // 3 %: the Gauss-Markov drift's 2 min of wander and the measured (noisy) spin rate in
      // the spin-up variance, neither in the second computation.
      EXPECT_NEAR(got, expected, 0.03 * expected)
          << (sense > 0 ? "+" : "-") << " spin, " << state_name(kGyroBias + axis);
    }
  }
  EXPECT_GT(by_sense[1.0].rida.nees_start.mean(kGyroBias),
            2.0 * by_sense[-1.0].rida.nees_start.mean(kGyroBias));
  // And the end follows the start (x: +/- 1.55 / 0.66 at the start).
  EXPECT_GT(by_sense[1.0].rida.nees.mean(kGyroBias),
            1.5 * by_sense[-1.0].rida.nees.mean(kGyroBias));
}

namespace {
// The ADIS16488A R-IDA levelling group: the tilt, and the x/y biases the rotation ties to it.
constexpr int kLevellingGroup[] = {kAttitude,      kAttitude + 1, kAccelBias,
                                   kAccelBias + 1, kGyroBias,     kGyroBias + 1};
constexpr int kReadingRuns = 30;
constexpr std::uint64_t kReadingSeed = 31;

void white_reading(MonteCarloConfig& c, bool track_tilt) {
  c.encoder_reading = MonteCarloConfig::EncoderReading::kWhite;
  c.track_reference_tilt = track_tilt;
}
}  // namespace

namespace {
double levelling_group_nees(const MonteCarloResult& r) {
  double group = 0.0;
  for (const int i : kLevellingGroup) group += r.rida.nees.mean(i) / std::size(kLevellingGroup);
  return group;
}
// The group's mean NEES, one statistic, against the single-state band of the reading tests'
// runs: inside it, or (the model that over-claims) above it.
void expect_levelling_group(const MonteCarloResult& r, bool in_band) {
  const double group = levelling_group_nees(r);
  const NeesBand band = nees_band_95(kReadingRuns);
  ::testing::Test::RecordProperty("group_nees", std::to_string(group));
  if (in_band) {
    EXPECT_TRUE(band.contains(group))
        << "levelling group NEES " << group << " outside [" << band.low << ", " << band.high << "]";
  } else {
    EXPECT_GT(group, band.high) << "levelling group NEES " << group << " (band " << band.low << ", "
                                << band.high << ")";
  }
}
// The ADIS16488A's ZUPT states known to be out at 200 runs, open in every reading test.
const std::vector<OpenState> kReadingZuptOpen = {
    {AidingMethod::kZupt, kGyroScaleZ, kGyroScaleUnobservable},
    {AidingMethod::kZupt, kAccelBias + 2,
     "vertical channel: the estimated tilt couples db_h into db_z to first order, the true "
     "coupling is second order (0.52 over 200 runs; docs/nav-results.md item 7)"}};
// The ADIS16488A units of the reading tests.
MonteCarloConfig reading_config() {
  MonteCarloConfig c;
  c.preset = imu_preset_by_name("adis16488a");
  c.runs = kReadingRuns;
  c.seed = kReadingSeed;
  c.thesis_metric_runs = 0;
  return c;
}
}  // namespace

// With the encoder's error what the filter's R says (white, one count / sqrt(12)), the reference
// tilt tracked as two states keeps every state in band -- the levelling group included, whose
// x/y gyro bias the encoder sees through the tilt of the residual's axis (docs/nav-results.md,
// branch reftilt: 0.82-1.14 for the group over 200 runs, seed 1).
TEST(MonteCarlo, TrackedReferenceTiltIsConsistentWithAWhiteEncoderReading) {
  const MonteCarloResult r =
      expect_every_state_in_band("adis16488a", kReadingRuns, kReadingSeed, kReadingZuptOpen,
                                 [](MonteCarloConfig& c) { white_reading(c, true); });
  // The group's mean, one statistic, in the single-state band (the Bonferroni band of 30 states
  // is wide enough to pass the untracked model's 2.1 on some states).
  expect_levelling_group(r, /*in_band=*/true);
}

// The same runs without the tilt states: the residual's second-order term halves the lever the
// reference's 16 mrad levelling tilt gives H = u, so the filter claims four times the x/y
// information the encoder carries and the group is over-confident (1.8-2.6 over 200 runs).
// Beside the tracked test this isolates the lever: only the model differs.
TEST(MonteCarlo, UntrackedReferenceTiltOverclaimsTheLevellingGroupWithAWhiteEncoderReading) {
  MonteCarloConfig c = reading_config();
  white_reading(c, false);
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  expect_levelling_group(r, /*in_band=*/false);
}

// The stepper's shaft position error in the truth (nav/stepper_position_error.hpp), read by a
// white encoder: the filter, tilt tracked, stays consistent -- the truth's sampled rate (the
// ripple's mean over each sample interval) creates no error the filter does not model. The
// truncating counterpart is the next test.
TEST(MonteCarlo, StepperPositionErrorIsConsistentWithAWhiteEncoderReading) {
  const MonteCarloResult r = expect_every_state_in_band(
      "adis16488a", kReadingRuns, kReadingSeed, kReadingZuptOpen, [](MonteCarloConfig& c) {
        white_reading(c, true);
        c.table_position_error = MonteCarloConfig::TablePositionError::kStepper;
      });
  expect_levelling_group(r, /*in_band=*/true);
}

// The same units read by the thesis' truncating encoder: the stepper error's once-per-revolution
// part gives each unit's truncation error a fixed component at the spin frequency
// (EncoderModel.TruncationUnderAStepperPositionErrorHasErrorAtTheSpinFrequency), which the
// filter takes for an x/y gyro bias seen through the tilted residual axis: the levelling group
// is over-confident (docs/nav-results.md, branch stepper: 1.6-2.2 over 200 runs tracked).
TEST(MonteCarlo, StepperPositionErrorMakesTheTruncatingReadingOverclaimTheLevellingGroup) {
  MonteCarloConfig c = reading_config();
  c.track_reference_tilt = true;
  c.table_position_error = MonteCarloConfig::TablePositionError::kStepper;
  const MonteCarloResult r = run_thesis_monte_carlo(c);
  expect_levelling_group(r, /*in_band=*/false);
}
