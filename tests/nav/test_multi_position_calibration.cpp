// Multi-position static calibration: synthetic positions with known errors, and the real Xsens
// record from IMU-TK (data/xsens-static-positions, raw counts, no truth file).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "nav/csv_reader.hpp"
#include "nav/multi_position_calibration.hpp"

namespace {

using ridanet::nav::AccelCalibration;

AccelCalibration true_calibration() {
  AccelCalibration c;
  c.bias = Eigen::Vector3d(32768.0 + 310.0, 32768.0 - 120.0, 32768.0 + 45.0);  // counts
  c.scale = Eigen::Vector3d(1.0 / 3700.0, 1.0 / 3650.0, 1.0 / 3720.0);         // m/s^2 per count
  c.misalignment = Eigen::Vector3d(0.004, -0.006, 0.003);                      // rad
  return c;
}

// raw = b + K^-1 T^-1 f for gravity seen in a random attitude.
std::vector<Eigen::Vector3d> synthetic_means(const AccelCalibration& c, int positions, double g,
                                             double noise_counts, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise_counts);
  std::vector<Eigen::Vector3d> m;
  const Eigen::Matrix3d tinv = c.misalignment_matrix().inverse();
  for (int k = 0; k < positions; ++k) {
    const Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();  // uses std::rand: seed it
    const Eigen::Vector3d f = q * Eigen::Vector3d(0, 0, g);
    m.push_back(c.bias + (tinv * f).cwiseQuotient(c.scale) +
                Eigen::Vector3d(n(rng), n(rng), n(rng)));
  }
  return m;
}

TEST(MultiPosition, RecoversKnownNineParametersFromExactMeans) {
  std::srand(1);
  const auto truth = true_calibration();
  const auto m = synthetic_means(truth, 30, 9.81, 0.0, 1);
  const auto fit = ridanet::nav::fit_accelerometer_to_gravity(m, {});
  ASSERT_TRUE(fit.converged);
  ASSERT_TRUE(fit.misalignment_estimated);
  EXPECT_LT((fit.calibration.bias - truth.bias).cwiseAbs().maxCoeff(), 1e-6);  // counts
  EXPECT_LT((fit.calibration.scale - truth.scale).cwiseQuotient(truth.scale).cwiseAbs().maxCoeff(),
            1e-9);
  EXPECT_LT((fit.calibration.misalignment - truth.misalignment).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(fit.rms_residual_mps2, 1e-9);
}

TEST(MultiPosition, NoisyMeansWithinTheirUncertainty) {
  std::srand(2);
  const auto truth = true_calibration();
  // 0.3 count noise on each mean (3 counts per sample averaged over 100 samples).
  const auto m = synthetic_means(truth, 36, 9.81, 0.3, 2);
  const auto fit = ridanet::nav::fit_accelerometer_to_gravity(m, {});
  ASSERT_TRUE(fit.misalignment_estimated);
  // Tolerances: ~5x the spread observed over seeds for this noise (bias ~0.1 count, scale
  // ~3e-5 relative, misalignment ~5e-5 rad).
  EXPECT_LT((fit.calibration.bias - truth.bias).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_LT((fit.calibration.scale - truth.scale).cwiseQuotient(truth.scale).cwiseAbs().maxCoeff(),
            2e-4);
  EXPECT_LT((fit.calibration.misalignment - truth.misalignment).cwiseAbs().maxCoeff(), 3e-4);
  // Residual ~ noise in m/s^2: 0.3 counts x 2.7e-3 = 8e-4.
  EXPECT_LT(fit.rms_residual_mps2, 2e-3);
}

TEST(MultiPosition, TooFewPositionsIsAnError) {
  std::srand(3);
  const auto m = synthetic_means(true_calibration(), 4, 9.81, 0.0, 3);
  EXPECT_THROW(ridanet::nav::fit_accelerometer_to_gravity(m, {}), std::invalid_argument);
}

std::vector<Eigen::Vector3d> read_xsens(const std::string& name, double* period_s,
                                        std::vector<double>* time_s = nullptr) {
  ridanet::nav::CsvOptions o;
  o.format = ridanet::nav::TableFormat::kWhitespaceNoHeader;
  o.expected_columns = 4;
  const auto t = ridanet::nav::read_table_file(
      std::string(RIDANET_DATA_DIR) + "/xsens-static-positions/" + name, o);
  std::vector<Eigen::Vector3d> x;
  for (const auto& r : t.rows) {
    x.emplace_back(r[1], r[2], r[3]);
    if (time_s != nullptr) time_s->push_back(r[0]);
  }
  *period_s = (t.rows.back()[0] - t.rows.front()[0]) / static_cast<double>(t.rows.size() - 1);
  return x;
}

// Tolerance for every calibrated static norm on the Xsens record: 0.005 m/s^2 (0.5 mg). Chosen as
// a navigation requirement, not fitted: it is a third of the smallest accelerometer bias the
// thesis calibrated (Table 3.2, 0.0053 m/s^2), i.e. a calibration leaving more than that at some
// attitude would be worse than the errors it is meant to remove. Measured worst: 0.0022 m/s^2.
constexpr double kXsensTolerance_mps2 = 0.005;

// The real record. Local gravity of the recording site is not documented. IMU-TK's own test
// program for exactly this record (src/test_imu_calib.cpp) sets the gravity magnitude to
// 9.81744 m/s^2, so that is the value used here. Any site on Earth has 9.78-9.83 m/s^2: the
// absolute scale carries up to +-0.2 % of that assumption, while the spread of the per-position
// norms (what the test checks) does not depend on it.
constexpr double kXsensGravity_mps2 = 9.81744;

// Gyro check without a truth file: the calibrated gyro must carry the measured gravity direction
// from each static position to the next, including motions left out of the fit, within 1 deg
// rms. A requirement, not a fit: half the thesis' 2 deg initial azimuth sigma; the gravity
// directions themselves are known to ~0.001 deg (0.1 mg residuals). With one common scale the
// misfit is 3.3 deg; measured after the fit: 0.46 deg (all motions), 0.67 deg (held out).
constexpr double kGyroMisfitTolerance_deg = 1.0;

TEST(MultiPosition, XsensRecordEveryStaticNormNearGravity) {
  double period_s = 0.0;
  const auto acc = read_xsens("xsens_acc.mat", &period_s);
  std::vector<double> time_s;
  const auto gyro = read_xsens("xsens_gyro.mat", &period_s, &time_s);
  ASSERT_EQ(acc.size(), 51175u);
  EXPECT_NEAR(period_s, 0.01, 1e-4);  // README: ~100 Hz

  ridanet::nav::MultiPositionOptions o;
  o.sample_period_s = period_s;
  o.init_static_s = 50.0;  // README: ~50 s at rest first
  o.detector.half_window = 50;
  o.detector.min_interval_samples = 100;
  o.fit.gravity_mps2 = kXsensGravity_mps2;
  const auto r = ridanet::nav::multi_position_calibration(acc, o);
  const double g = o.fit.gravity_mps2;

  // "Before": what one has without this calibration -- 16-bit mid-scale offset (32768 counts)
  // and one common gain chosen so the initial rest reads g.
  AccelCalibration before;
  before.bias = Eigen::Vector3d::Constant(32768.0);
  const double init_norm = (r.means_raw.front() - before.bias).norm();
  before.scale = Eigen::Vector3d::Constant(g / init_norm);

  std::printf("static intervals: %zu (threshold multiplier %.0f)\n", r.intervals.size(),
              r.threshold_multiplier);
  std::printf("fit: converged=%d misalignment=%d iterations=%d rms=%.5f max=%.5f m/s^2\n",
              r.fit.converged, r.fit.misalignment_estimated, r.fit.iterations,
              r.fit.rms_residual_mps2, r.fit.max_abs_residual_mps2);
  const auto& c = r.fit.calibration;
  std::printf("bias counts: %.2f %.2f %.2f\n", c.bias.x(), c.bias.y(), c.bias.z());
  std::printf("scale (m/s^2)/count: %.6e %.6e %.6e\n", c.scale.x(), c.scale.y(), c.scale.z());
  std::printf("misalignment rad: %.6f %.6f %.6f\n", c.misalignment.x(), c.misalignment.y(),
              c.misalignment.z());
  // The same static means with bias + scale only (6 parameters), for the report.
  ridanet::nav::GravityFitOptions six_options = o.fit;
  six_options.estimate_misalignment = false;
  const auto six = ridanet::nav::fit_accelerometer_to_gravity(r.means_raw, six_options);
  std::printf("pos  t_start_s  samples  |a|_before  |a|_bias+scale  |a|_full  (m/s^2)\n");
  double worst_before = 0.0, worst_after = 0.0, worst_six = 0.0;
  for (std::size_t k = 0; k < r.intervals.size(); ++k) {
    const double nb = before.apply(r.means_raw[k]).norm();
    const double na = c.apply(r.means_raw[k]).norm();
    const double n6 = six.calibration.apply(r.means_raw[k]).norm();
    worst_six = std::max(worst_six, std::abs(n6 - g));
    worst_before = std::max(worst_before, std::abs(nb - g));
    worst_after = std::max(worst_after, std::abs(na - g));
    std::printf("%3zu  %8.2f  %7zu  %9.4f  %9.5f  %9.5f\n", k,
                static_cast<double>(r.intervals[k].begin) * period_s, r.intervals[k].size(), nb, n6,
                na);
  }
  std::printf("worst |norm - g|: before %.4f  bias+scale %.5f  full %.5f m/s^2\n", worst_before,
              worst_six, worst_after);
  std::printf("rms   |norm - g|: bias+scale %.5f  full %.5f m/s^2\n", six.rms_residual_mps2,
              r.fit.rms_residual_mps2);

  EXPECT_GE(r.intervals.size(), 30u);  // the record holds ~37 hand-placed positions
  EXPECT_TRUE(r.fit.converged);
  for (std::size_t k = 0; k < r.intervals.size(); ++k) {
    EXPECT_NEAR(c.apply(r.means_raw[k]).norm(), g, kXsensTolerance_mps2) << "position " << k;
  }

  const Eigen::Vector3d gyro_bias =
      ridanet::nav::gyro_bias_from_initial_rest(gyro, r.intervals.front().end);
  std::printf("gyro bias (counts, first static interval of %zu samples): %.2f %.2f %.2f\n",
              r.intervals.front().end, gyro_bias.x(), gyro_bias.y(), gyro_bias.z());

  // Gyro scale/misalignment from the motions between the static positions: bias held at the
  // initial-rest value (9 parameters), and bias fitted too (12).
  std::vector<Eigen::Vector3d> gravity_body;
  for (const auto& m : r.means_raw) gravity_body.push_back(c.apply(m));
  constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
  const auto g9 = ridanet::nav::fit_gyro_to_gravity_rotations(gyro, time_s, r.intervals,
                                                              gravity_body, gyro_bias);
  ridanet::nav::GyroFitOptions with_bias;
  with_bias.estimate_bias = true;
  const auto g12 = ridanet::nav::fit_gyro_to_gravity_rotations(gyro, time_s, r.intervals,
                                                               gravity_body, gyro_bias, with_bias);
  for (const auto* f : {&g9, &g12}) {
    const auto& gc = f->calibration;
    std::printf("gyro fit (%s): motions=%zu converged=%d iterations=%d\n",
                f == &g9 ? "bias fixed" : "bias fitted", f->motions, f->converged, f->iterations);
    std::printf("  common-scale start %.4e rad/s/count, rms gravity misfit %.3f deg\n",
                f->initial_common_scale, f->rms_angle_initial_rad * kRadToDeg);
    std::printf("  scale rad/s/count: %.6e %.6e %.6e\n", gc.scale.x(), gc.scale.y(), gc.scale.z());
    std::printf("  misalignment rad: %.5f %.5f %.5f %.5f %.5f %.5f\n", gc.misalignment(0),
                gc.misalignment(1), gc.misalignment(2), gc.misalignment(3), gc.misalignment(4),
                gc.misalignment(5));
    std::printf("  bias counts: %.2f %.2f %.2f\n", gc.bias.x(), gc.bias.y(), gc.bias.z());
    std::printf("  rms gravity misfit after fit: %.4f deg\n", f->rms_angle_rad * kRadToDeg);
  }
  std::printf(
      "gyro bias from initial rest in deg/s (scale of the bias-fixed fit, vs 16-bit "
      "mid-scale 32768): %.3f %.3f %.3f\n",
      (g9.calibration.scale.x() * (gyro_bias.x() - 32768.0)) * kRadToDeg,
      (g9.calibration.scale.y() * (gyro_bias.y() - 32768.0)) * kRadToDeg,
      (g9.calibration.scale.z() * (gyro_bias.z() - 32768.0)) * kRadToDeg);

  // Cross-validation: fit on the even motions only, predict the odd ones it never saw.
  ridanet::nav::GyroFitOptions even = with_bias;
  for (std::size_t k = 0; k + 1 < r.intervals.size(); ++k) even.use_motion.push_back(k % 2 == 0);
  const auto ge = ridanet::nav::fit_gyro_to_gravity_rotations(gyro, time_s, r.intervals,
                                                              gravity_body, gyro_bias, even);
  const auto misfits = ridanet::nav::gyro_motion_misfits_rad(gyro, time_s, r.intervals,
                                                             gravity_body, ge.calibration);
  double held_out_ss = 0.0, held_out_max = 0.0;
  std::size_t held_out = 0;
  for (std::size_t k = 1; k < misfits.size(); k += 2) {
    held_out_ss += misfits[k] * misfits[k];
    held_out_max = std::max(held_out_max, misfits[k]);
    ++held_out;
  }
  const double held_out_rms = std::sqrt(held_out_ss / static_cast<double>(held_out));
  std::printf(
      "cross-validation: fit on %zu even motions (rms %.4f deg), %zu held-out odd "
      "motions rms %.4f deg, max %.4f deg\n",
      ge.motions, ge.rms_angle_rad * kRadToDeg, held_out, held_out_rms * kRadToDeg,
      held_out_max * kRadToDeg);

  EXPECT_TRUE(g9.converged);
  EXPECT_TRUE(g12.converged);
  EXPECT_LT(g12.rms_angle_rad * kRadToDeg, kGyroMisfitTolerance_deg);
  EXPECT_LT(held_out_rms * kRadToDeg, kGyroMisfitTolerance_deg);
}

// Synthetic record: 15 static attitudes joined by smooth single-axis rotations, gyro with known
// scale/misalignment/bias. The fit must give them back (noise-free: to the integration's
// exactness, 1e-6 relative).
TEST(MultiPosition, GyroScaleAndMisalignmentFromKnownRotations) {
  std::srand(4);
  ridanet::nav::GyroCalibration truth;
  truth.bias = Eigen::Vector3d(32777.0, 32460.0, 32512.0);
  truth.scale = Eigen::Vector3d(1.0 / 6100.0, 1.0 / 6300.0, 1.0 / 6200.0);
  truth.misalignment << 0.004, -0.003, 0.006, 0.002, -0.005, 0.001;
  const Eigen::Matrix3d to_raw = truth.misalignment_matrix().inverse();
  const double dt = 0.01;
  std::vector<Eigen::Vector3d> raw;
  std::vector<double> t;
  std::vector<ridanet::nav::StaticInterval> intervals;
  std::vector<Eigen::Vector3d> gravity;
  Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
  auto push = [&](const Eigen::Vector3d& w) {
    t.push_back(dt * static_cast<double>(raw.size()));
    raw.push_back(truth.bias + (to_raw * w).cwiseQuotient(truth.scale));
  };
  for (int k = 0; k < 15; ++k) {
    intervals.push_back({raw.size(), raw.size() + 300});
    gravity.push_back(q.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, 9.8));
    for (int i = 0; i < 300; ++i) push(Eigen::Vector3d::Zero());
    const Eigen::Quaterniond next = Eigen::Quaterniond::UnitRandom();
    const Eigen::AngleAxisd delta(q.conjugate() * next);  // body-frame rotation k -> k+1
    const int n = 200;
    for (int i = 0; i < n; ++i) {
      auto theta = [&](int j) {
        return delta.angle() * 0.5 * (1.0 - std::cos(3.14159265358979323846 * j / n));
      };
      push(delta.axis() * (theta(i + 1) - theta(i)) / dt);
    }
    q = next;
  }
  intervals.push_back({raw.size(), raw.size() + 300});
  gravity.push_back(q.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, 9.8));
  for (int i = 0; i < 301; ++i) push(Eigen::Vector3d::Zero());

  const auto fit =
      ridanet::nav::fit_gyro_to_gravity_rotations(raw, t, intervals, gravity, truth.bias);
  ASSERT_TRUE(fit.converged);
  EXPECT_EQ(fit.motions, 15u);
  EXPECT_LT((fit.calibration.scale - truth.scale).cwiseQuotient(truth.scale).cwiseAbs().maxCoeff(),
            1e-6);
  EXPECT_LT((fit.calibration.misalignment - truth.misalignment).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(fit.rms_angle_rad, 1e-7);
}

}  // namespace
