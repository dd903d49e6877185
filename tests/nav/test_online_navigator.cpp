// Online navigator on simulated connection stops (tests/nav/downhole_scenario.hpp): the capsule
// in a 30° hole at 70° azimuth, 5 Hz increments, the stop found in the data, the R-IDA rotation
// requested after the configured static time and run by the simulated motor. Truth: the
// scenario's own kinematics (the stop starts when the 60 rpm string, slowing at 2 pi rad/s^2,
// reaches zero) and the capsule's true attitude.
#include "nav/online_navigator.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include <gtest/gtest.h>

#include "nav/attitude.hpp"
#include "nav/consistency.hpp"
#include "tests/nav/downhole_scenario.hpp"

namespace ridanet::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

test::Scenario base_scenario(const ImuPreset& preset, bool errors) {
  test::Scenario sc;
  sc.preset = preset;
  sc.sensor_errors = errors;
  sc.nav.alignment_s = 30.0;
  sc.nav.rida_request_after_static_s = 40.0;
  sc.nav.rida_duration_s = 60.0;
  return sc;
}

// Detection tolerance: the string reaches zero inside an interval; the first quiet interval
// starts at most one interval (0.2 s) after that, plus the time the last slow turning stays above
// the static rate tolerance (about 1.5 °/s / 360 °/s^2 = 4 ms): 0.25 s.
constexpr double kStopStartTolerance_s = 0.25;

void check_stop_and_rotation(const test::Scenario& sc, const test::ScenarioRun& run) {
  ASSERT_EQ(run.counters.stops, 1u);
  ASSERT_EQ(run.requests.size(), 1u);
  ASSERT_EQ(run.surveys.size(), 1u);
  const OnlineSurvey& v = run.surveys.front();
  const double start_s = static_cast<double>(v.start_ns) * 1e-9;
  std::printf(
      "%s: stop detected at %.3f s, true %.3f s (error %+.3f s); rotation requested at "
      "%.3f s (static %.3f s, configured %.1f s)\n",
      sc.preset.name.c_str(), start_s, run.true_stop_start_s, start_s - run.true_stop_start_s,
      static_cast<double>(run.requests[0].time_ns) * 1e-9,
      static_cast<double>(run.requests[0].time_ns) * 1e-9 - start_s,
      sc.nav.rida_request_after_static_s);
  EXPECT_GE(start_s, run.true_stop_start_s - 1e-9);
  EXPECT_LT(start_s - run.true_stop_start_s, kStopStartTolerance_s);
  const double req_s = static_cast<double>(run.requests[0].time_ns) * 1e-9;
  EXPECT_GE(req_s - run.true_stop_start_s, sc.nav.rida_request_after_static_s);
  EXPECT_LT(req_s - run.true_stop_start_s,
            sc.nav.rida_request_after_static_s + kStopStartTolerance_s + 0.2);
  EXPECT_NEAR(run.requests[0].rate_radps, 281.25 * kDeg, 1e-12);
  EXPECT_EQ(run.requests[0].duration_s, sc.nav.rida_duration_s);
  EXPECT_TRUE(run.saw_rida);
  EXPECT_TRUE(v.rotated);
  // The stop ends when drilling resumes: after the rotation and the static tail.
  const double end_s = static_cast<double>(v.end_ns) * 1e-9;
  const double resume_s = run.spin_start_s + sc.nav.rida_duration_s + sc.static_after_rotation_s;
  EXPECT_NEAR(end_s, resume_s, 0.25);
  EXPECT_EQ(run.counters.rotations_requested, 1u);
  EXPECT_EQ(run.counters.surveys, 1u);
}

TEST(OnlineNavigator, PerfectSensorsFindTheStopAndSurveyItExactly) {
  const test::Scenario sc = base_scenario(adis16488a_preset(), false);
  const test::ScenarioRun run = test::run_scenario(sc);
  check_stop_and_rotation(sc, run);
  const OnlineSurvey& v = run.surveys.front();
  const Eigen::Quaterniond truth = run.truth_at(v.end_ns);
  const EulerAngles te = euler_from_quat(truth);
  std::printf(
      "perfect: roll err %.2g deg, pitch err %.2g deg, azimuth err %.2g deg; hole inc "
      "%.6f deg (sigma %.3g), azi %.6f deg (sigma %.3g)\n",
      wrap_pi(v.attitude.roll_rad - te.roll_rad) / kDeg,
      wrap_pi(v.attitude.pitch_rad - te.pitch_rad) / kDeg,
      wrap_pi(v.attitude.azimuth_rad - te.azimuth_rad) / kDeg, v.inclination_rad / kDeg,
      v.inclination_sigma_rad / kDeg, v.azimuth_rad / kDeg, v.azimuth_sigma_rad / kDeg);
  EXPECT_LT(std::abs(wrap_pi(v.attitude.roll_rad - te.roll_rad)), 0.01 * kDeg);
  EXPECT_LT(std::abs(wrap_pi(v.attitude.pitch_rad - te.pitch_rad)), 0.01 * kDeg);
  EXPECT_LT(std::abs(wrap_pi(v.attitude.azimuth_rad - te.azimuth_rad)), 0.05 * kDeg);
  EXPECT_NEAR(v.inclination_rad, 30.0 * kDeg, 0.01 * kDeg);
  EXPECT_NEAR(v.azimuth_rad, 70.0 * kDeg, 0.05 * kDeg);
}

TEST(OnlineNavigator, MemsenseStopIsFoundAndTheRotationRequested) {
  const test::Scenario sc = base_scenario(memsense_preset(), true);
  const test::ScenarioRun run = test::run_scenario(sc);
  check_stop_and_rotation(sc, run);
  const OnlineSurvey& v = run.surveys.front();
  std::printf("memsense survey: inc %.3f (1s %.3f) azi %.3f (1s %.3f) deg\n",
              v.inclination_rad / kDeg, v.inclination_sigma_rad / kDeg, v.azimuth_rad / kDeg,
              v.azimuth_sigma_rad / kDeg);
  EXPECT_GT(v.azimuth_sigma_rad, 0.0);
}

TEST(OnlineNavigator, Adis16488aStopIsFoundAndTheRotationRequested) {
  const test::Scenario sc = base_scenario(adis16488a_preset(), true);
  const test::ScenarioRun run = test::run_scenario(sc);
  check_stop_and_rotation(sc, run);
  const OnlineSurvey& v = run.surveys.front();
  std::printf("adis16488a survey: inc %.3f (1s %.3f) azi %.3f (1s %.3f) deg\n",
              v.inclination_rad / kDeg, v.inclination_sigma_rad / kDeg, v.azimuth_rad / kDeg,
              v.azimuth_sigma_rad / kDeg);
}

TEST(OnlineNavigator, TenPercentLostSamplesAreBridgedCountedAndWidenSigma) {
  test::Scenario sc = base_scenario(adis16488a_preset(), true);
  const test::ScenarioRun whole = test::run_scenario(sc);
  sc.drop_fraction = 0.10;
  const test::ScenarioRun lossy = test::run_scenario(sc);
  ASSERT_EQ(lossy.counters.stops, 1u);
  ASSERT_EQ(lossy.surveys.size(), 1u);
  EXPECT_GT(lossy.counters.gaps, 0u);
  const std::size_t produced = whole.delivered.size();
  const std::size_t lost = produced - lossy.delivered.size();
  // The lost samples are all either counted in a gap or were lost before the first delivered
  // sample / after the last one (none of those here: losses at the ends are rare, allow 2).
  EXPECT_LE(lost - lossy.counters.missing_samples, 2u);
  EXPECT_GT(static_cast<double>(lost) / static_cast<double>(produced), 0.07);
  const OnlineSurvey& a = whole.surveys.front();
  const OnlineSurvey& b = lossy.surveys.front();
  std::printf(
      "10%% lost: %zu gaps, %zu missing samples; survey inclination %.3f -> %.3f deg, "
      "sigma %.4f -> %.4f deg; azimuth %.3f -> %.3f deg, sigma %.4f -> %.4f deg\n",
      lossy.counters.gaps, lossy.counters.missing_samples, a.inclination_rad / kDeg,
      b.inclination_rad / kDeg, a.inclination_sigma_rad / kDeg, b.inclination_sigma_rad / kDeg,
      a.azimuth_rad / kDeg, b.azimuth_rad / kDeg, a.azimuth_sigma_rad / kDeg,
      b.azimuth_sigma_rad / kDeg);
  // Tilt (inclination) sigma grows with the losses. The hole azimuth sigma does not follow
  // monotonically (it comes through the spin's coupling of tilt and heading; see the report).
  EXPECT_GT(b.inclination_sigma_rad, a.inclination_sigma_rad);
  // A gap across the motor's start must not leave a velocity error the ZUPT gate then refuses
  // for ever (it did while the bridge averaged forces resolved 56° apart).
  EXPECT_EQ(lossy.counters.updates_rejected, 0u);
  EXPECT_LT(std::abs(b.inclination_rad - 30.0 * kDeg), 4.0 * b.inclination_sigma_rad + 0.01 * kDeg);
  bool saw_outage = false;
  for (OnlineMode m : lossy.modes) saw_outage = saw_outage || m == OnlineMode::kOutage;
  EXPECT_TRUE(saw_outage);
}

TEST(OnlineNavigator, SameSequenceGivesBitIdenticalOutputs) {
  test::Scenario sc = base_scenario(memsense_preset(), true);
  sc.drop_fraction = 0.05;
  const test::ScenarioRun run = test::run_scenario(sc);
  OnlineNavigator again(test::make_config(sc));
  for (std::size_t i = 0; i < run.delivered.size(); ++i) {
    again.push(run.delivered[i]);
    const OnlineOutput o = again.output();
    const OnlineOutput& r = run.outputs[i];
    ASSERT_EQ(std::memcmp(o.q_nb.coeffs().data(), r.q_nb.coeffs().data(), 4 * sizeof(double)), 0)
        << i;
    ASSERT_EQ(
        std::memcmp(o.attitude_sigma_rad.data(), r.attitude_sigma_rad.data(), 3 * sizeof(double)),
        0)
        << i;
    ASSERT_EQ(std::memcmp(o.gyro_bias_radps.data(), r.gyro_bias_radps.data(), 3 * sizeof(double)),
              0)
        << i;
    ASSERT_EQ(o.mode, r.mode);
  }
  again.finish();
  EXPECT_EQ(again.counters().stops, run.counters.stops);
  EXPECT_EQ(again.counters().gaps, run.counters.gaps);
}

TEST(OnlineNavigator, RefusesBadSamplesAndCountsThem) {
  test::Scenario sc = base_scenario(memsense_preset(), true);
  OnlineNavigator nav(test::make_config(sc));
  OnlineSample s;
  s.time_ns = 200000000;
  s.interval_ns = 200000000;
  s.accel_mps2 = {0, 0, -9.81};
  EXPECT_TRUE(nav.push(s).accepted);
  EXPECT_FALSE(nav.push(s).accepted);  // same time
  s.time_ns += 200000000;
  s.gyro_radps.x() = std::nan("");
  EXPECT_FALSE(nav.push(s).accepted);
  s.gyro_radps.x() = 0.0;
  s.interval_ns = 0;
  EXPECT_FALSE(nav.push(s).accepted);
  EXPECT_EQ(nav.counters().refused, 3u);
  EXPECT_EQ(nav.counters().samples, 1u);
  OnlineNavigatorConfig bad = test::make_config(sc);
  bad.alignment_s = 0.0;
  EXPECT_THROW(OnlineNavigator{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace ridanet::nav

namespace ridanet::nav {
namespace {

// Mean over `runs` sensor realisations of e_k^2 / P_kk of the attitude error (eps N, E, D,
// estimate against the scenario's true attitude) at the last sample of a static stop:
// ADIS16488A in the 30 deg hole, 30 s alignment, then 60 s of ZUPT only (no rotation).
Eigen::Vector3d zupt_stop_attitude_nees(bool shared_stop_linearization, int runs) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < runs; ++k) {
    test::Scenario sc = base_scenario(adis16488a_preset(), true);
    sc.seed = 100 + static_cast<std::uint64_t>(k);
    sc.nav.request_rotation = false;
    sc.nav.rida_request_after_static_s = 60.0;  // run_scenario stops 30 s after this
    sc.nav.linearize_at_rest = shared_stop_linearization;
    sc.nav.first_estimate_attitude = shared_stop_linearization;
    sc.magnetometer_errors = true;
    const test::ScenarioRun run = test::run_scenario(sc);
    std::size_t last = run.modes.size();
    for (std::size_t i = 0; i < run.modes.size(); ++i) {
      if (run.modes[i] == OnlineMode::kZupt) last = i;
    }
    EXPECT_LT(last, run.modes.size()) << "seed " << sc.seed << ": no ZUPT stop";
    if (last == run.modes.size()) continue;
    const OnlineOutput& o = run.outputs[last];
    const Eigen::Vector3d e = rotvec_from_quat(o.q_nb * run.truth[last].conjugate());
    sum += e.cwiseProduct(e).cwiseQuotient(o.tilt_sigma_rad.cwiseProduct(o.tilt_sigma_rad));
  }
  return sum / runs;
}

// Mean per-axis attitude NEES at the last R-IDA sample of a stop with rotation: Memsense (no
// accelerometer misalignment or scale spread, whose product with the gravity an inclined spin
// turns is a separate open fault) in the 30 deg hole, 30 s alignment, then the R-IDA spin.
// heading_budget false: the navigator before the alignment budget (independent 2 deg heading).
Eigen::Vector3d rida_stop_attitude_nees(int runs, bool heading_budget = true) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < runs; ++k) {
    test::Scenario sc = base_scenario(memsense_preset(), true);
    sc.seed = 200 + static_cast<std::uint64_t>(k);
    sc.magnetometer_errors = true;
    sc.nav.alignment_heading_budget = heading_budget;
    const test::ScenarioRun run = test::run_scenario(sc);
    std::size_t last = run.modes.size();
    for (std::size_t i = 0; i < run.modes.size(); ++i) {
      if (run.modes[i] == OnlineMode::kRida) last = i;
    }
    EXPECT_LT(last, run.modes.size()) << "seed " << sc.seed << ": no R-IDA";
    if (last == run.modes.size()) continue;
    const OnlineOutput& o = run.outputs[last];
    const Eigen::Vector3d e = rotvec_from_quat(o.q_nb * run.truth[last].conjugate());
    sum += e.cwiseProduct(e).cwiseQuotient(o.tilt_sigma_rad.cwiseProduct(o.tilt_sigma_rad));
  }
  return sum / runs;
}

}  // namespace

// The surface navigator's R-IDA in the 30 deg hole (Memsense, 24 runs, the magnetometer's and
// the declination's errors drawn at the budget's sigmas): the azimuth error at the end of the
// spin is consistent. It was not (att_d NEES 11.1, docs/nav-results.md navcons2): the coarse
// alignment's magnetic heading inherits the levelling tilt times tan(dip) = 3.3 (5-15 deg of
// error against a 2 deg sigma), and the error stayed, as nothing in the stop observes heading.
// With the alignment budget the prior carries that error and its correlation with the
// accelerometer bias, the spin's estimate of the bias corrects the heading, and re-levelling
// removes the second-order rest. The navigator before the budget must fail the band.
TEST(OnlineNavigator, RidaInAnInclinedHoleKeepsItsAzimuthConsistent) {
  constexpr int kRuns = 24;
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 1));
  const Eigen::Vector3d nees = rida_stop_attitude_nees(kRuns);
  const Eigen::Vector3d before = rida_stop_attitude_nees(kRuns, false);
  std::printf(
      "online R-IDA stop attitude NEES (N, E, D), %d runs, band [%.3f, %.3f]: %.2f %.2f %.2f; "
      "independent 2 deg heading prior: %.2f %.2f %.2f\n",
      kRuns, band.low, band.high, nees(0), nees(1), nees(2), before(0), before(1), before(2));
  EXPECT_TRUE(band.contains(nees(2))) << nees(2);
  EXPECT_GT(before(2), band.high);
}

// Issue 12, the coarse alignment's heading sigma: over 48 seeds in the 30 deg hole the
// normalised initial azimuth error (eps_D / sigma against the simulation's truth, at the first
// aligned sample) has the chi-square(1) mean its sigma claims, for the Memsense (30 mg
// accelerometer bias: tilt-dominated) and the ADIS16488A (16 mg; the magnetometer and the WMM
// declination matter more), with the magnetometer's and the declination's errors drawn at the
// budget's sigmas (ISCWSA MWD, WMM). The independent 2 deg of before is outside the band.
Eigen::Vector2d initial_heading_nees(const ImuPreset& preset, int runs) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < runs; ++k) {
    for (int v = 0; v < 2; ++v) {
      test::Scenario sc = base_scenario(preset, true);
      sc.seed = 300 + static_cast<std::uint64_t>(k);
      sc.magnetometer_errors = true;
      sc.nav.alignment_heading_budget = v == 0;
      sc.nav.request_rotation = false;
      sc.nav.rida_request_after_static_s = 35.0;
      const test::ScenarioRun run = test::run_scenario(sc);
      std::size_t first = run.outputs.size();
      for (std::size_t i = 0; i < run.outputs.size() && first == run.outputs.size(); ++i) {
        if (run.outputs[i].aligned) first = i;
      }
      EXPECT_LT(first, run.outputs.size()) << "seed " << sc.seed << ": not aligned";
      if (first == run.outputs.size()) continue;
      const OnlineOutput& o = run.outputs[first];
      const double e = rotvec_from_quat(o.q_nb * run.truth[first].conjugate())(2);
      sum(v) += e * e / (o.tilt_sigma_rad(2) * o.tilt_sigma_rad(2));
    }
  }
  return sum / runs;
}

TEST(OnlineNavigator, CoarseAlignmentHeadingSigmaIsHonestInAnInclinedHole) {
  constexpr int kRuns = 48;
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 2));
  for (const ImuPreset& p : {memsense_preset(), adis16488a_preset()}) {
    const Eigen::Vector2d nees = initial_heading_nees(p, kRuns);
    std::printf(
        "%s initial azimuth NEES, %d runs, band [%.3f, %.3f]: budget %.2f, independent 2 deg "
        "%.2f\n",
        p.name.c_str(), kRuns, band.low, band.high, nees(0), nees(1));
    EXPECT_TRUE(band.contains(nees(0))) << p.name << ": " << nees(0);
    EXPECT_GT(nees(1), band.high) << p.name;
  }
}

// The online navigator runs the offline Navigator's stop linearization (nav/stop_linearization:
// rest specific force, the stop's first attitude estimate, levelling-correlated tilt prior).
// At a ZUPT-only stop its attitude NEES is in the chi-square band; linearized at the estimate
// instead (the filter before), the vertical channel separates tilt from horizontal
// accelerometer bias and the tilt is over-confident -- the offline Monte Carlo's finding
// (ADIS16488A 2 min: 24-26), here on the increments of the surface navigator.
TEST(OnlineNavigator, ZuptStopAttitudeIsConsistentWithTheSharedStopLinearization) {
  constexpr int kRuns = 24;
  const NeesBand band = nees_band(kRuns, 1, bonferroni_z(0.05, 3));
  const Eigen::Vector3d shared = zupt_stop_attitude_nees(true, kRuns);
  const Eigen::Vector3d before = zupt_stop_attitude_nees(false, kRuns);
  std::printf(
      "online ZUPT stop attitude NEES (N, E, D), %d runs, band [%.3f, %.3f]: shared "
      "%.2f %.2f %.2f; estimated linearization %.2f %.2f %.2f\n",
      kRuns, band.low, band.high, shared(0), shared(1), shared(2), before(0), before(1), before(2));
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(band.contains(shared(k))) << k << ": " << shared(k);
  EXPECT_GT(std::max(before(0), before(1)), band.high);
}

}  // namespace ridanet::nav
