// R-IDA table truth motion. Reference values come from closed forms written out here (Earth
// rate projection, normal gravity of the thesis' App. C formula, the thesis' rate and time),
// not from the table code.
#include "nav/rida_table.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "nav/earth.hpp"

namespace ridanet::nav {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kLat = 51.0794278 * kDeg;  // thesis lab
constexpr double kHeight = 1106.6;
// Earth rate 7.292115e-5 rad/s (WGS-84, NIMA TR8350.2 Table 3.1), typed here independently.
constexpr double kOmegaIe = 7.292115e-5;

RidaTableConfig lab_config(double azimuth_deg) {
  RidaTableConfig c;
  c.latitude_rad = kLat;
  c.height_m = kHeight;
  c.azimuth_rad = azimuth_deg * kDeg;
  return c;
}

// Normal gravity as the thesis computes it (App. C, "ENGO623 course notes" constants a1..a6),
// an independent formula from the Titterton & Weston one in nav/earth.hpp.
double thesis_normal_gravity(double lat, double h) {
  const double s2 = std::sin(lat) * std::sin(lat);
  return 9.7803267715 * (1 + 0.0052790414 * s2 + 0.0000232718 * s2 * s2) +
         (-0.000003087691089 + 0.000000004397731 * s2) * h + 0.000000000000721 * h * h;
}

TEST(RidaTable, StaticLevelCapsuleSeesEarthRateAndGravity) {
  const RidaTable table(lab_config(70.0), {ProfileSegment::hold(120.0)});
  const TableTruth t = table.truth(60.0);
  // Body x points at 70° azimuth, z down: w_ie^n = W [cos lat, 0, -sin lat] projected.
  const double az = 70.0 * kDeg;
  const double wh = kOmegaIe * std::cos(kLat);
  EXPECT_NEAR(t.gyro_radps.x(), wh * std::cos(az), 1e-18);
  EXPECT_NEAR(t.gyro_radps.y(), -wh * std::sin(az), 1e-18);
  EXPECT_NEAR(t.gyro_radps.z(), -kOmegaIe * std::sin(kLat), 1e-18);
  // Gyrocompassing recovers the azimuth from the simulated Earth rate.
  EXPECT_NEAR(std::atan2(-t.gyro_radps.y(), t.gyro_radps.x()), az, 1e-12);
  // Specific force straight up (-z body) of magnitude normal gravity: Titterton & Weston and
  // the thesis' App. C formula agree to 3e-6 m/s² at the lab.
  EXPECT_NEAR(t.accel_mps2.x(), 0.0, 1e-12);
  EXPECT_NEAR(t.accel_mps2.y(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(-t.accel_mps2.z(), earth::normal_gravity_mps2(kLat, kHeight));
  EXPECT_NEAR(-t.accel_mps2.z(), thesis_normal_gravity(kLat, kHeight), 1e-5);
}

TEST(RidaTable, ConstantProfileTurnsTheRightNumberOfTimes) {
  const double rate = kRidaRate_dps * kDeg;
  const RidaTable table(lab_config(70.0),
                        {ProfileSegment::hold(120.0), ProfileSegment::run(rate, 120.0)});
  EXPECT_DOUBLE_EQ(table.duration_s(), 240.0);
  // 281.25 °/s for 120 s = 93.75 turns (thesis §3.1.5 rate and duration).
  const double turns = table.angle_rad(240.0) / (2 * kPi);
  EXPECT_NEAR(turns, 281.25 * 120.0 / 360.0, 1e-12);
  EXPECT_NEAR(table.rate_radps(180.0), rate, 1e-15);
  EXPECT_EQ(table.rate_radps(60.0), 0.0);
  // 0.05625° microsteps: 5000 pulses per second, 600 000 in the run.
  EXPECT_EQ(table.microstep_count(240.0), 600000);
  EXPECT_EQ(table.microstep_count(121.0), 5000);
  // Gyro z sees table rate plus the Earth-rate down component.
  const TableTruth t = table.truth(150.0);
  EXPECT_NEAR(t.gyro_radps.z(), rate - kOmegaIe * std::sin(kLat), 1e-15);
  // The horizontal Earth rate keeps its magnitude while the body turns.
  EXPECT_NEAR(std::hypot(t.gyro_radps.x(), t.gyro_radps.y()), kOmegaIe * std::cos(kLat), 1e-18);
}

TEST(RidaTable, RampedRunMatchesTrapezoidClosedForm) {
  RidaTableConfig c = lab_config(0.0);
  c.max_accel_radps2 = 20.0;
  const double rate = kRidaRate_dps * kDeg;
  const RidaTable table(c, {ProfileSegment::run(rate, 10.0)});
  const double t_ramp = rate / 20.0;
  // Area of the trapezoid: rate * (T - t_ramp).
  EXPECT_NEAR(table.angle_rad(10.0), rate * (10.0 - t_ramp), 1e-12);
  EXPECT_NEAR(table.angle_rad(0.5 * t_ramp), 0.5 * 20.0 * 0.25 * t_ramp * t_ramp, 1e-12);
  EXPECT_NEAR(table.rate_radps(0.5 * t_ramp), 10.0 * t_ramp, 1e-12);
  EXPECT_NEAR(table.truth(10.0 - 0.5 * t_ramp).accel_radps2, -20.0, 1e-12);
  EXPECT_EQ(table.rate_radps(10.0), 0.0);
}

TEST(RidaTable, RejectsARunShorterThanItsRamps) {
  RidaTableConfig c = lab_config(0.0);
  c.max_accel_radps2 = 1.0;
  EXPECT_THROW(RidaTable(c, {ProfileSegment::run(5.0, 2.0)}), std::invalid_argument);
  EXPECT_THROW(RidaTable(c, {ProfileSegment::move(10, 0.0)}), std::invalid_argument);
  EXPECT_THROW(RidaTable(c, {ProfileSegment::hold(-1.0)}), std::invalid_argument);
}

TEST(RidaTable, MicrostepQuantisation) {
  RidaTableConfig c = lab_config(0.0);
  c.max_accel_radps2 = 50.0;
  // 0.05625° = 0.9° / 16 (thesis App. A).
  EXPECT_DOUBLE_EQ(kStepperFullStep_deg / kStepperMicrostep_deg, 16.0);
  const RidaTable table(c, {ProfileSegment::move(1601, 90.0 * kDeg)});
  EXPECT_NEAR(table.microstep_rad(), 0.05625 * kDeg, 1e-18);
  // A move ends exactly on its integer pulse count.
  EXPECT_NEAR(table.angle_rad(table.duration_s() + 1.0), 1601 * 0.05625 * kDeg, 1e-12);
  EXPECT_EQ(table.microstep_count(table.duration_s()), 1601);
  // The pulse position is a staircase of whole microsteps that never lags by half a step.
  for (double t = 0.0; t < table.duration_s(); t += 0.01) {
    const double err =
        table.angle_rad(t) - static_cast<double>(table.microstep_count(t)) * table.microstep_rad();
    EXPECT_LE(std::abs(err), 0.5 * table.microstep_rad() + 1e-15) << "t=" << t;
  }
}

TEST(RidaTable, TriangularMoveWhenTooShortToReachTheRate) {
  RidaTableConfig c = lab_config(0.0);
  c.max_accel_radps2 = 10.0;
  // 16 microsteps (0.9°) at up to 281.25 °/s with 10 rad/s²: peak sqrt(angle * a) < rate.
  const RidaTable table(c, {ProfileSegment::move(16, kRidaRate_dps * kDeg)});
  const double angle = 0.9 * kDeg;
  const double t_half = std::sqrt(angle / 10.0);
  EXPECT_NEAR(table.duration_s(), 2.0 * t_half, 1e-12);
  EXPECT_NEAR(table.rate_radps(t_half), 10.0 * t_half, 1e-9);
  EXPECT_NEAR(table.angle_rad(t_half), 0.5 * angle, 1e-12);
}

TEST(RidaTable, ReciprocatingProfileReturnsToStart) {
  RidaTableConfig c = lab_config(70.0);
  c.max_accel_radps2 = 30.0;
  // Swings of one revolution (6400 microsteps) CW then CCW, 5 cycles.
  const RidaTable table(c, reciprocating_profile(6400, kRidaRate_dps * kDeg, 5, 0.5));
  const double end = table.duration_s();
  const double mid_swing = table.duration_s() / 20.0;
  EXPECT_GT(table.angle_rad(mid_swing), 0.0);
  EXPECT_NEAR(table.angle_rad(end), 0.0, 1e-12);
  EXPECT_EQ(table.microstep_count(end), 0);
  const TableTruth a = table.truth(0.0);
  const TableTruth b = table.truth(end);
  EXPECT_LT((a.dcm_nb - b.dcm_nb).cwiseAbs().maxCoeff(), 1e-12);
  // Both directions are visited.
  double min_rate = 0.0, max_rate = 0.0;
  for (double t = 0.0; t < end; t += 0.01) {
    min_rate = std::min(min_rate, table.rate_radps(t));
    max_rate = std::max(max_rate, table.rate_radps(t));
  }
  EXPECT_NEAR(max_rate, kRidaRate_dps * kDeg, 1e-9);
  EXPECT_NEAR(min_rate, -kRidaRate_dps * kDeg, 1e-9);
}

TEST(RidaTable, TiltedTableKeepsGravityMagnitudeAndAxisComponent) {
  RidaTableConfig c = lab_config(30.0);
  c.roll_rad = 5.0 * kDeg;
  c.pitch_rad = -3.0 * kDeg;
  const RidaTable table(c, {ProfileSegment::run(kRidaRate_dps * kDeg, 10.0)});
  const double g = earth::normal_gravity_mps2(kLat, kHeight);
  // The spin-axis (z) component of gravity is fixed by the tilt: -g cos(roll) cos(pitch).
  for (double t = 0.0; t < 10.0; t += 0.37) {
    const TableTruth s = table.truth(t);
    EXPECT_NEAR(s.accel_mps2.norm(), g, 1e-12);
    EXPECT_NEAR(s.accel_mps2.z(), -g * std::cos(5.0 * kDeg) * std::cos(3.0 * kDeg), 1e-12);
  }
  // The horizontal (x, y) components rotate at the table rate: magnitude constant, phase moves.
  const TableTruth s0 = table.truth(1.0);
  const TableTruth s1 = table.truth(1.0 + 0.1);
  const double phase0 = std::atan2(s0.accel_mps2.y(), s0.accel_mps2.x());
  const double phase1 = std::atan2(s1.accel_mps2.y(), s1.accel_mps2.x());
  // Body turning +theta about z makes a fixed vector turn -theta in body axes.
  double d = phase0 - phase1;
  d = std::remainder(d, 2 * kPi);
  EXPECT_NEAR(d, kRidaRate_dps * kDeg * 0.1, 1e-9);
}

TEST(RidaTable, AttitudeDerivativeMatchesBodyRate) {
  // Central difference of C_nb must equal C_nb [w_nb x]: an independent check of the
  // kinematics against the rate the table reports.
  RidaTableConfig c = lab_config(70.0);
  c.roll_rad = 2.0 * kDeg;
  c.rotation_axis_b = Eigen::Vector3d(0.1, -0.2, 1.0);
  c.max_accel_radps2 = 40.0;
  const RidaTable table(c, {ProfileSegment::run(kRidaRate_dps * kDeg, 10.0)});
  const Eigen::Vector3d axis = c.rotation_axis_b.normalized();
  for (double t : {0.05, 3.0, 9.95}) {
    const double h = 1e-6;
    const Eigen::Matrix3d dc = (table.truth(t + h).dcm_nb - table.truth(t - h).dcm_nb) / (2 * h);
    const Eigen::Vector3d w = table.rate_radps(t) * axis;
    Eigen::Matrix3d wx;
    wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    EXPECT_LT((dc - table.truth(t).dcm_nb * wx).cwiseAbs().maxCoeff(), 1e-6) << "t=" << t;
    // Gyro truth = Earth rate in body + table rate about the axis.
    const TableTruth s = table.truth(t);
    const Eigen::Vector3d expect = s.dcm_nb.transpose() * table.earth_rate_n() + w;
    EXPECT_LT((s.gyro_radps - expect).norm(), 1e-15);
  }
}

TEST(RidaTable, LeverArmAddsCentripetalAcceleration) {
  RidaTableConfig c = lab_config(0.0);
  c.lever_arm_b_m = Eigen::Vector3d(0.05, 0.0, 0.0);  // 5 cm off the axis
  const double rate = kRidaRate_dps * kDeg;
  const RidaTable table(c, {ProfileSegment::run(rate, 10.0)});
  const TableTruth s = table.truth(5.0);
  const RidaTable centred(lab_config(0.0), {ProfileSegment::run(rate, 10.0)});
  const Eigen::Vector3d extra = s.accel_mps2 - centred.truth(5.0).accel_mps2;
  // w^2 r towards the axis (-x), plus a Coriolis term of order 2 W_ie w r (< 1e-4 m/s²).
  EXPECT_NEAR(extra.x(), -rate * rate * 0.05, 1e-4);
  EXPECT_NEAR(extra.y(), 0.0, 1e-4);
}

// The stepper's position error (nav/stepper_position_error.hpp) moves the true shaft, not the
// controller's pulse count; the truth's rate is the closed-form derivative, and a sample's rate
// (truth_over_interval) is the shaft's mean rate over the sample interval, so that summing the
// samples' rates gives the true angle at every sample however fast the error ripples (a rate at
// the instant would alias the 312.5 Hz per-step part at 150 Hz).
TEST(RidaTable, ShaftPositionErrorMovesTheTrueAngleAndTheSampledRateIntegratesToIt) {
  const double rate = kRidaRate_dps * kDeg;
  const double a1 = 0.02 * kDeg, a400 = 0.01 * kDeg;  // within the catalogue's 0.05 deg
  RidaTableConfig c = lab_config(70.0);
  c.position_error = StepperPositionError({{1, 0.0, a1}, {400, a400, 0.0}});
  const std::vector<ProfileSegment> profile = {ProfileSegment::hold(1.0),
                                               ProfileSegment::run(rate, 10.0)};
  const RidaTable table(c, profile);
  const RidaTable smooth(lab_config(70.0), profile);
  for (const double t : {0.5, 1.37, 6.02, 10.9}) {
    const double th = smooth.angle_rad(t);
    const double err = a1 * std::sin(th) + a400 * (std::cos(400.0 * th) - 1.0);
    EXPECT_NEAR(table.angle_rad(t), th + err, 1e-12) << t;
    EXPECT_NEAR(table.commanded_angle_rad(t), th, 1e-15);
    EXPECT_EQ(table.microstep_count(t), smooth.microstep_count(t));
    const double w = smooth.rate_radps(t);
    const double slope = a1 * std::cos(th) - 400.0 * a400 * std::sin(400.0 * th);
    EXPECT_NEAR(table.truth(t).rate_radps, w * (1.0 + slope), 1e-9) << t;
    const Eigen::Matrix3d expect_dcm =
        dcm_nb_from_roll_pitch_azimuth(0.0, 0.0, 70.0 * kDeg) *
        Eigen::AngleAxisd(th + err, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((table.truth(t).dcm_nb - expect_dcm).cwiseAbs().maxCoeff(), 1e-12);
  }
  // 150 Hz samples: the sum of rate x dt reproduces the true angle (to rounding), while the
  // instantaneous rates, sampled, miss it by up to the ripple's amplitude.
  const double dt = 1.0 / 150.0;
  double sampled = 0.0, instant = 0.0, worst_sampled = 0.0, worst_instant = 0.0;
  const int k0 = 160;  // inside the run: the constant rate's share is then exact
  const double angle0 = table.angle_rad(k0 * dt);
  for (int k = k0 + 1; k <= 1640; ++k) {
    const double t = k * dt;
    sampled += table.truth_over_interval(t, dt).gyro_radps.z() * dt;
    instant += table.truth(t).gyro_radps.z() * dt;
    // Less the Earth rate's share (the same in both).
    const double earth = (table.truth(t).dcm_nb.transpose() * table.earth_rate_n()).z() * dt;
    sampled -= earth;
    instant -= earth;
    worst_sampled = std::max(worst_sampled, std::abs(sampled - (table.angle_rad(t) - angle0)));
    worst_instant = std::max(worst_instant, std::abs(instant - (table.angle_rad(t) - angle0)));
  }
  EXPECT_LT(worst_sampled, 1e-9);
  EXPECT_GT(worst_instant, 0.5 * a400);
  // Without an error the sample is the instant's truth.
  const TableTruth plain = smooth.truth_over_interval(3.0, dt);
  EXPECT_EQ(plain.gyro_radps, smooth.truth(3.0).gyro_radps);
  EXPECT_EQ(plain.angle_rad, smooth.truth(3.0).angle_rad);
}

}  // namespace
}  // namespace ridanet::nav
