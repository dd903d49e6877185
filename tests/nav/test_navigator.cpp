// The navigator end to end on simulated sensors whose truth is known: the R-IDA table truth
// (nav/rida_table, an independent implementation of the rotating-capsule kinematics) plus
// random constant biases, spin-axis scale error and white noise drawn from exactly the model the
// filter assumes. Checks:
//  * consistency: the average NEES over a Monte Carlo lies inside the 95 % chi-square band,
//    its bounds from the Wilson-Hilferty approximation (Wilson & Hilferty 1931):
//    chi2_p(k) ~= k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3, z_0.025 = -1.959964, z_0.975 = +1.959964;
//  * physics: with a 0.5 % spin-axis scale error, 60 s at 281.25 deg/s wrecks the azimuth
//    without the encoder (error ~ scale x turned angle) while R-IDA holds it and estimates the
//    scale factor;
//  * lost samples are bridged without poisoning the state; bad samples are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include "nav/consistency.hpp"
#include "nav/encoder_model.hpp"
#include "nav/imu_error_model.hpp"
#include "nav/imu_preset.hpp"
#include "nav/imu_simulator.hpp"
#include "nav/monte_carlo.hpp"
#include "nav/navigator.hpp"
#include "nav/rida_table.hpp"

using namespace ridanet::nav;

namespace {
constexpr double kDeg = kDegToRad;
constexpr double kLat = 51.0794278 * kDeg;
constexpr double kHeight = 1106.6;
constexpr double kRate = 281.25 * kDeg;
constexpr double kArw = 2.2 * kDeg / 60.0;  // Memsense ARW 2.2 deg/sqrt(h), rad/sqrt(s)
constexpr double kVrw = 0.0025;             // m/s/sqrt(s), an accelerometer of ~250 ug/sqrt(Hz)
// Bias random walks, simulated as Gauss-Markov drifts with a correlation time far beyond the run
// (1e5 s: over 90 s indistinguishable from a random walk of density sigma sqrt(2 / tau)).
constexpr double kAccelRw = 2e-4;  // m/s^2/sqrt(s)
constexpr double kGyroRw = 1e-6;   // rad/s/sqrt(s)
constexpr double kRwTau = 1e5;

struct RunResult {
  Eigen::Matrix<double, 13, 1> error;  // dv, eps, db_a, db_g, ds_z (estimate - truth)
  Eigen::Matrix<double, 13, 13> p;
  double azimuth_error_rad = 0.0;
  NavigatorCounters counters;
  bool healthy = false;
};

struct RunSpec {
  AidingMethod method = AidingMethod::kRida;
  double static_s = 30.0;
  double rotate_s = 60.0;
  double scale_z = 0.0;        // fixed spin-axis scale error (in addition to the draw)
  bool draw_errors = true;     // random constant errors from the filter's P0
  double drop_fraction = 0.0;  // fraction of samples lost, in bursts of 5
  std::uint64_t seed = 1;
};

RunResult run(const RunSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> n01;
  const InitialSigma s0;

  RidaTableConfig tc;
  tc.latitude_rad = kLat;
  tc.height_m = kHeight;
  tc.azimuth_rad = 70.0 * kDeg;
  std::vector<ProfileSegment> profile{ProfileSegment::hold(spec.static_s)};
  if (spec.rotate_s > 0.0) profile.push_back(ProfileSegment::run(kRate, spec.rotate_s));
  const RidaTable table(tc, profile);

  ImuErrorParams ep;
  ep.gyro.bias_turn_on_sigma = spec.draw_errors ? s0.gyro_bias_radps : 0.0;
  ep.gyro.scale_factor = Eigen::Vector3d(
      0.0, 0.0, spec.scale_z + (spec.draw_errors ? s0.gyro_scale_z * n01(rng) : 0.0));
  ep.gyro.white_noise_density = kArw;
  ep.accel.bias_turn_on_sigma = spec.draw_errors ? s0.accel_bias_mps2 : 0.0;
  ep.accel.white_noise_density = kVrw;
  ep.accel.gauss_markov_sigma = kAccelRw * std::sqrt(kRwTau / 2.0);
  ep.accel.gauss_markov_correlation_time_s = kRwTau;
  ep.gyro.gauss_markov_sigma = kGyroRw * std::sqrt(kRwTau / 2.0);
  ep.gyro.gauss_markov_correlation_time_s = kRwTau;
  ImuErrorModel sensor(ep, spec.seed * 7919 + 1);
  const EncoderModel encoder;

  NavigatorConfig cfg;
  cfg.method = spec.method;
  cfg.lat_rad = kLat;
  cfg.height_m = kHeight;
  cfg.alignment_s = 0.0;
  const Eigen::Vector3d eps0(s0.tilt_rad * n01(rng), s0.tilt_rad * n01(rng),
                             s0.azimuth_rad * n01(rng));
  const Eigen::Quaterniond q_true0 = table.truth(0.0).q_nb;
  cfg.initial_q_nb = quat_from_rotvec(eps0) * q_true0;
  cfg.noise.gyro_arw_rad_per_sqrt_s = kArw;
  cfg.noise.accel_vrw_mps_per_sqrt_s = kVrw;
  cfg.noise.accel_bias_rw_mps2_per_sqrt_s = kAccelRw;
  cfg.noise.gyro_bias_rw_radps_per_sqrt_s = kGyroRw;
  Navigator nav(cfg);

  const double rate = 150.0;
  const auto n = static_cast<int>(std::lround(table.duration_s() * rate));
  std::uniform_real_distribution<double> u01;
  int drop_left = 0;
  for (int k = 0; k <= n; ++k) {
    const double t = k / rate;
    const TableTruth truth = table.truth(t);
    const ImuErrorOutput y = sensor.apply(truth.gyro_radps, truth.accel_mps2, 1.0 / rate);
    if (k > 10 && drop_left == 0 && u01(rng) < spec.drop_fraction / 5.0) drop_left = 5;
    if (drop_left > 0 && k < n) {
      --drop_left;
      continue;
    }
    ImuMeasurement m;
    m.time_s = t;
    m.gyro_radps = y.gyro_radps;
    m.accel_mps2 = y.accel_mps2;
    nav.push(m, encoder.angle_from_counts(encoder.counts(truth.angle_rad)));
  }

  RunResult r;
  const TableTruth end = table.truth(n / rate);
  const NavOutput o = nav.output();
  const Eigen::Quaterniond q_est = nav.state().q_nb;
  r.error.segment<3>(0) = o.vel_ned_mps;
  r.error.segment<3>(3) = rotvec_from_quat(q_est * end.q_nb.conjugate());
  r.error.segment<3>(6) = sensor.accel_errors().bias + sensor.accel_drift() - o.accel_bias_mps2;
  r.error.segment<3>(9) = sensor.gyro_errors().bias + sensor.gyro_drift() - o.gyro_bias_radps;
  r.error(12) = sensor.gyro_errors().scale_misalignment(2, 2) - o.gyro_scale_z;
  r.p = nav.filter().p().topLeftCorner<13, 13>();
  r.azimuth_error_rad = wrap_pi(o.attitude.azimuth_rad - euler_from_dcm(end.dcm_nb).azimuth_rad);
  r.counters = nav.counters();
  r.healthy = nav.filter().covariance_healthy();
  return r;
}

double wilson_hilferty(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}
}  // namespace

TEST(Navigator, WilsonHilfertyMatchesTabulatedChiSquare) {
  // Tabulated chi-square quantiles (NIST/SEMATECH e-Handbook, table 1.3.6.7.4): k = 100,
  // 2.5 % 74.222, 97.5 % 129.561. The approximation is good to < 0.05 % there.
  EXPECT_NEAR(wilson_hilferty(100, -1.959964), 74.222, 0.04);
  EXPECT_NEAR(wilson_hilferty(100, 1.959964), 129.561, 0.06);
}

TEST(Navigator, NeesOverMonteCarloIsInsideTheChiSquareBand) {
  constexpr int kRuns = 40;
  constexpr int kDof = 13;
  double sum = 0.0;
  Eigen::Matrix<double, 13, 1> per_state = Eigen::Matrix<double, 13, 1>::Zero();
  for (int i = 0; i < kRuns; ++i) {
    RunSpec spec;
    spec.seed = 1000 + static_cast<std::uint64_t>(i);
    const RunResult r = run(spec);
    ASSERT_TRUE(r.healthy);
    const double nees = r.error.dot(r.p.ldlt().solve(r.error));
    sum += nees;
    per_state += (r.error.array().square() / r.p.diagonal().array()).matrix();
  }
  const double mean = sum / kRuns;
  const double lo = wilson_hilferty(kRuns * kDof, -1.959964) / kRuns;
  const double hi = wilson_hilferty(kRuns * kDof, 1.959964) / kRuns;
  RecordProperty("mean_nees", std::to_string(mean));
  std::cout << "per-state normalised squared error: " << (per_state / kRuns).transpose() << "\n";
  EXPECT_GT(mean, lo) << "filter too pessimistic: mean NEES " << mean;
  EXPECT_LT(mean, hi) << "filter overconfident: mean NEES " << mean;
}

TEST(Navigator, RidaHoldsAzimuthAgainstSpinAxisScaleErrorWhereZuptCannot) {
  RunSpec spec;
  spec.draw_errors = false;
  spec.scale_z = 0.005;  // 0.5 %: 60 s x 281.25 deg/s x 0.005 = 84 deg if left alone
  spec.seed = 5;
  spec.method = AidingMethod::kZupt;
  const RunResult zupt = run(spec);
  spec.method = AidingMethod::kRida;
  const RunResult rida = run(spec);
  const double turned_deg = 60.0 * 281.25;
  // ZUPT sees the spin-axis error only weakly (through the bias projections): tens of degrees.
  EXPECT_GT(std::abs(zupt.azimuth_error_rad) / kDeg, 0.05 * 0.005 * turned_deg);
  EXPECT_GT(std::abs(zupt.azimuth_error_rad), 100.0 * std::abs(rida.azimuth_error_rad));
  EXPECT_LT(std::abs(rida.azimuth_error_rad) / kDeg, 3.0 * std::sqrt(rida.p(5, 5)) / kDeg + 0.05);
  // The encoder observes the spin-axis scale factor: residual below 1e-4 (2 % of the error).
  EXPECT_LT(std::abs(rida.error(12)), 1e-4);
}

TEST(Navigator, LostSamplesAreBridgedWithoutPoisoningTheState) {
  RunSpec spec;
  spec.seed = 77;
  const RunResult clean = run(spec);
  spec.drop_fraction = 0.10;  // 10 % of samples lost, in bursts of 5 (33 ms)
  const RunResult lossy = run(spec);
  EXPECT_GT(lossy.counters.gaps, 100u);
  EXPECT_TRUE(lossy.healthy);
  // Still consistent: each attitude error inside 4 sigma, and close to the clean run.
  for (int i = 3; i < 6; ++i) {
    EXPECT_LT(std::abs(lossy.error(i)), 4.0 * std::sqrt(lossy.p(i, i))) << "state " << i;
  }
  EXPECT_LT(std::abs(lossy.azimuth_error_rad - clean.azimuth_error_rad), 0.2 * kDeg);
}

TEST(Navigator, RefusesSamplesGoingBackwardsOrNonFinite) {
  NavigatorConfig cfg;
  cfg.lat_rad = kLat;
  cfg.alignment_s = 0.0;
  cfg.initial_q_nb = Eigen::Quaterniond::Identity();
  Navigator nav(cfg);
  ImuMeasurement m;
  m.accel_mps2 = Eigen::Vector3d(0, 0, -9.81);
  m.time_s = 1.0;
  EXPECT_TRUE(nav.push(m, 0.0));
  m.time_s = 0.5;
  EXPECT_FALSE(nav.push(m, 0.0));
  m.time_s = 1.0;
  EXPECT_FALSE(nav.push(m, 0.0));
  m.time_s = 1.1;
  m.gyro_radps.x() = std::nan("");
  EXPECT_FALSE(nav.push(m, 0.0));
  EXPECT_EQ(nav.counters().samples_refused, 3u);
  EXPECT_EQ(nav.counters().samples_used, 1u);
}

namespace {
// A tool static and level at the test site, aligned at the start, ZUPT at every stop epoch.
NavigatorConfig static_level_zupt_config() {
  NavigatorConfig cfg;
  cfg.method = AidingMethod::kZupt;
  cfg.lat_rad = kLat;
  cfg.height_m = kHeight;
  cfg.alignment_s = 0.0;
  cfg.initial_q_nb = Eigen::Quaterniond::Identity();
  return cfg;
}
}  // namespace

TEST(Navigator, OutageIsPredictionOnly) {
  // Static, level, perfect sensors; a 15 s outage: no update inside it, the azimuth and velocity
  // sigmas grow through it (Q), and updates resume after it.
  const double lat = kLat, w = 7.292115e-5;
  NavigatorConfig cfg = static_level_zupt_config();
  cfg.noise.gyro_arw_rad_per_sqrt_s = kArw;
  cfg.noise.accel_vrw_mps_per_sqrt_s = kVrw;
  cfg.outages = {{5.0, 20.0}};
  Navigator nav(cfg);
  std::vector<NavOutput> epochs;
  nav.on_epoch = [&epochs](const NavOutput& o) { epochs.push_back(o); };
  ImuMeasurement m;
  m.gyro_radps = Eigen::Vector3d(w * std::cos(lat), 0.0, -w * std::sin(lat));
  m.accel_mps2 = Eigen::Vector3d(0.0, 0.0, -9.8107);
  for (int k = 0; k <= 150 * 30; ++k) {
    m.time_s = k / 150.0;
    nav.push(m);
  }
  std::size_t in_outage = 0;
  double sigma_v_start = 0.0, sigma_v_end = 0.0;
  for (const NavOutput& o : epochs) {
    if (o.time_s >= 5.0 && o.time_s < 20.0) {
      EXPECT_EQ(o.mode, NavMode::kOutage);
      if (in_outage == 0) sigma_v_start = o.vel_sigma_mps.x();
      sigma_v_end = o.vel_sigma_mps.x();
      ++in_outage;
    }
  }
  EXPECT_GT(in_outage, 140u);
  EXPECT_GT(sigma_v_end, 2.0 * sigma_v_start);
  EXPECT_EQ(epochs.back().mode, NavMode::kZupt);
  // 300 epochs in 30 s, 150 of them in the outage: 150 ZUPTs (+-1 at the edges).
  EXPECT_NEAR(static_cast<double>(nav.counters().updates_accepted), 150.0, 2.0);
}

namespace {
// Static and level with a constant x gyro bias: ZUPTs for 60 s let the filter learn it, then a
// 60 s outage (prediction only). Returns the x bias estimate at the last epoch before the
// outage and at the last epoch inside it, with their times.
struct BiasThroughOutage {
  double before_radps = 0.0, after_radps = 0.0, before_s = 0.0, after_s = 0.0;
};
BiasThroughOutage bias_estimate_through_outage(const FilterNoise& noise) {
  const double lat = kLat, w = 7.292115e-5;
  NavigatorConfig cfg = static_level_zupt_config();
  cfg.noise = noise;
  cfg.outages = {{60.0, 120.0}};
  Navigator nav(cfg);
  BiasThroughOutage r;
  nav.on_epoch = [&r](const NavOutput& o) {
    if (o.time_s < 60.0) {
      r.before_radps = o.gyro_bias_radps.x();
      r.before_s = o.time_s;
    } else if (o.time_s < 120.0) {
      r.after_radps = o.gyro_bias_radps.x();
      r.after_s = o.time_s;
    }
  };
  ImuMeasurement m;
  constexpr double kBias_radps = 5.0 * kDeg / 3600.0;  // 5 deg/h, far above the STIM300's drift
  m.gyro_radps = Eigen::Vector3d(w * std::cos(lat) + kBias_radps, 0.0, -w * std::sin(lat));
  m.accel_mps2 = Eigen::Vector3d(0.0, 0.0, -9.8107);
  for (int k = 0; k <= 150 * 120; ++k) {
    m.time_s = k / 150.0;
    nav.push(m);
  }
  return r;
}
}  // namespace

TEST(Navigator, GaussMarkovGyroBiasEstimateDecaysAsTheDriftThroughAnOutage) {
  // A gyro bias the filter models as a first-order Gauss-Markov drift (the STIM300 at a still
  // stop: no repeatability term, all three axes) has the conditional mean E[b(t) | b(0)] =
  // b(0) e^(-t/tau) (Gelb, Applied Optimal Estimation, 1974, Table 3.8-1). The filter's bias
  // state propagates its error as that process, so the estimate must decay with it: through a
  // prediction-only outage the estimate falls by e^(-60/tau). A held estimate adds -b_est/tau
  // to the error, unmodelled (30-minute R-IDA stop: gyro_bias_z NEES 1.70 / 1.81 over 50 runs).
  const FilterNoise stim =
      filter_noise_for(imu_error_params(imu_preset_by_name("stim300")), 1.0 / 150.0, false);
  ASSERT_EQ(stim.gyro_gauss_markov_axes, Eigen::Vector3d::Ones());
  ASSERT_EQ(stim.gyro_bias_tau_s, 100.0);
  const BiasThroughOutage gm = bias_estimate_through_outage(stim);
  ASSERT_GT(std::abs(gm.before_radps), 1e-6);  // the ZUPTs have learnt a bias to decay
  EXPECT_GT(gm.after_s - gm.before_s, 59.0);
  EXPECT_NEAR(gm.after_radps / gm.before_radps, std::exp(-(gm.after_s - gm.before_s) / 100.0),
              1e-9);
  // A random-constant bias (the ADIS16488A: 0.2 deg/s repeatability, no Gauss-Markov axis) is
  // held: its conditional mean is its value.
  const FilterNoise adis =
      filter_noise_for(imu_error_params(imu_preset_by_name("adis16488a")), 1.0 / 150.0, false);
  ASSERT_EQ(adis.gyro_gauss_markov_axes, Eigen::Vector3d::Zero());
  const BiasThroughOutage rc = bias_estimate_through_outage(adis);
  ASSERT_GT(std::abs(rc.before_radps), 1e-6);
  EXPECT_EQ(rc.after_radps, rc.before_radps);
}

namespace ridanet::nav {

namespace {

// The offline Navigator with the magnetometer's coarse heading (no initial azimuth) on the
// thesis table rolled 30 deg: over 48 seeds the initial azimuth error against the simulation's
// truth has the chi-square(1) mean its sigma claims with the alignment budget
// (nav/alignment_covariance.hpp; the simulated magnetometer has noise only and the declination
// is exact, so the budget is given those), and not with the independent 2 deg of before.
// Memsense: its 30 mg accelerometer bias levels to 1.7 deg of tilt, 5.6 deg of heading at 73 deg
// of dip.
Eigen::Vector2d offline_initial_heading_nees(int runs, std::uint64_t seed_base = 400) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  const ImuPreset preset = memsense_preset();
  const ImuErrorParams params = imu_error_params(preset, CalibrationState::kCalibrated);
  for (int k = 0; k < runs; ++k) {
    ImuSimulationConfig sim = thesis_experiment_config(
        preset, seed_base + static_cast<std::uint64_t>(k), 30.0 * kDegToRad);
    sim.profile = {ProfileSegment::hold(31.0)};
    const ImuSimulation data = simulate(sim);
    for (int v = 0; v < 2; ++v) {
      NavigatorConfig cfg;
      cfg.method = AidingMethod::kZupt;
      cfg.lat_rad = kThesisLabLatitude_deg * kDegToRad;
      cfg.lon_rad = kThesisLabLongitude_deg * kDegToRad;
      cfg.height_m = kThesisLabHeight_m;
      cfg.declination_rad = kThesisDeclination_deg * kDegToRad;
      cfg.alignment_s = 30.0;
      cfg.noise = filter_noise_for(params, 1.0 / kThesisSampleRate_hz);
      cfg.sigma0 = initial_sigma_for(params, 2.0 * kDegToRad);
      cfg.alignment_heading_budget = v == 0;
      cfg.alignment_magnetometer = {0.0, 0.0, 0.0, sim.magnetometer->params.noise_ut};
      cfg.alignment_declination_sigma_rad = 0.0;
      Navigator nav(cfg);
      std::size_t i = 0;
      for (; i < data.measurements.size() && !nav.aligned(); ++i) nav.push(data.measurements[i]);
      EXPECT_TRUE(nav.aligned()) << "seed " << seed_base + k;
      if (!nav.aligned()) continue;
      const NavOutput o = nav.output();
      const double e = rotvec_from_quat(nav.state().q_nb * data.truth[i - 1].q_nb.conjugate())(2);
      sum(v) += e * e / (o.attitude_sigma_rad(2) * o.attitude_sigma_rad(2));
    }
  }
  return sum / runs;
}

TEST(Navigator, MagnetometerCoarseHeadingSigmaIsHonestOnATiltedTable) {
  constexpr int kRuns = 48;
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 1));
  const Eigen::Vector2d nees = offline_initial_heading_nees(kRuns);
  std::printf(
      "offline initial azimuth NEES, %d runs, band [%.3f, %.3f]: budget %.2f, "
      "independent 2 deg %.2f\n",
      kRuns, band.low, band.high, nees(0), nees(1));
  EXPECT_TRUE(band.contains(nees(0))) << nees(0);
  EXPECT_GT(nees(1), band.high);
}

}  // namespace
}  // namespace ridanet::nav
