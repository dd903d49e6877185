// Capsule sensor: a tool at rest in a tilted hole, spun by a caller-supplied angle. References:
// WGS-84 Earth rate 7.292115e-5 rad/s; normal gravity at the equator 9.780318 m/s^2 (Titterton &
// Weston eq. 3.89, the published constant); the borehole geometry written out by hand below.
#include "nav/capsule_sensor.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "nav/imu_simulator.hpp"

namespace ridanet::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kOmega = 7.292115e-5;      // WGS-84
constexpr double kGammaEquator = 9.780318;  // Titterton & Weston eq. 3.89, lat 0, h 0

TEST(CapsuleSensor, BoreholeAttitudeIsInclinationAzimuthToolface) {
  const Eigen::Matrix3d c = dcm_nb_from_inclination_azimuth_toolface(30 * kDeg, 70 * kDeg, 0.0);
  // Body z (down the hole): [sin I cos A, sin I sin A, cos I]; body x (high side) points up.
  EXPECT_NEAR(c(0, 2), 0.5 * std::cos(70 * kDeg), 1e-15);
  EXPECT_NEAR(c(1, 2), 0.5 * std::sin(70 * kDeg), 1e-15);
  EXPECT_NEAR(c(2, 2), std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_NEAR(c(2, 0), -0.5, 1e-15);
  EXPECT_NEAR(inclination_of_body_z(c), 30 * kDeg, 1e-14);
  EXPECT_NEAR(azimuth_of_body_z(c), 70 * kDeg, 1e-14);
  // Tool face turns about the hole axis and leaves it alone.
  const Eigen::Matrix3d c2 = dcm_nb_from_inclination_azimuth_toolface(30 * kDeg, 70 * kDeg, 1.0);
  EXPECT_LT((c2.col(2) - c.col(2)).norm(), 1e-15);
}

TEST(CapsuleSensor, PerfectSensorAtTheEquatorReadsEarthRateAndGravity) {
  CapsuleSensorConfig cfg;
  cfg.sensor_errors = false;
  cfg.base_dcm_nb = dcm_nb_from_inclination_azimuth_toolface(30 * kDeg, 0.0, 0.0);
  CapsuleSensor s(cfg);
  // Spin angle 90 deg: C_nb = Ry(30) Rz(90). Body x = Ry(30) e_y = east, body y = -Ry(30) e_x.
  const CapsuleSensorSample out = s.sample(0.0, {90 * kDeg, 2.0, 0.0});
  const Eigen::Vector3d f = out.measurement.accel_mps2;
  const Eigen::Vector3d w = out.measurement.gyro_radps;
  // f^n = [0, 0, -g]: body x is east (0), body y = -(cos30, 0, -sin30) -> -g sin30, z -> -g cos30.
  EXPECT_NEAR(f.x(), 0.0, 1e-12);
  EXPECT_NEAR(f.y(), -kGammaEquator * 0.5, 1e-12);
  EXPECT_NEAR(f.z(), -kGammaEquator * std::sqrt(3.0) / 2.0, 1e-12);
  // w_ie^n = [Omega, 0, 0] at the equator; plus the spin rate about body z.
  EXPECT_NEAR(w.x(), 0.0, 1e-18);
  EXPECT_NEAR(w.y(), -kOmega * std::sqrt(3.0) / 2.0, 1e-18);
  EXPECT_NEAR(w.z(), kOmega * 0.5 + 2.0, 1e-15);
  EXPECT_NEAR(out.truth.angle_rad, 90 * kDeg, 0.0);
}

// With the same seed, profile and preset, the capsule sensor is the R-IDA table simulator fed by
// the caller: bit-identical samples (both share spin_truth and the error model).
TEST(CapsuleSensor, MatchesTheTableSimulatorSampleForSample) {
  ImuSimulationConfig sim = thesis_experiment_config(adis16488a_preset(), 7, 0.3, -0.2);
  sim.profile = {ProfileSegment::hold(2.0), ProfileSegment::run(281.25 * kDeg, 3.0)};
  sim.table.max_accel_radps2 = 20.0;
  ImuSimulator reference(sim);
  CapsuleSensorConfig cfg;
  cfg.preset = sim.preset;
  cfg.sample_rate_hz = 150.0;
  cfg.latitude_rad = sim.table.latitude_rad;
  cfg.height_m = sim.table.height_m;
  cfg.base_dcm_nb = dcm_nb_from_roll_pitch_azimuth(0.3, -0.2, sim.table.azimuth_rad);
  cfg.magnetometer = sim.magnetometer;
  cfg.seed = 7;
  CapsuleSensor capsule(cfg);
  while (!reference.done()) {
    const ImuSimulationStep r = reference.next();
    const CapsuleSensorSample c = capsule.sample(
        r.measurement.time_s, {r.truth.angle_rad, r.truth.rate_radps, r.truth.accel_radps2});
    ASSERT_EQ(c.measurement.gyro_radps, r.measurement.gyro_radps);
    ASSERT_EQ(c.measurement.accel_mps2, r.measurement.accel_mps2);
    ASSERT_EQ(c.measurement.mag_ut, r.measurement.mag_ut);
    ASSERT_EQ(c.truth.q_nb.coeffs(), r.truth.q_nb.coeffs());
  }
}

TEST(CapsuleSensor, SameSeedSameSamplesOtherSeedOther) {
  CapsuleSensorConfig cfg;
  cfg.preset = memsense_preset();
  cfg.seed = 11;
  CapsuleSensor a(cfg), b(cfg);
  cfg.seed = 12;
  CapsuleSensor c(cfg);
  bool differs = false;
  for (int k = 0; k < 300; ++k) {
    const SpinSample spin{0.01 * k, 1.5, 0.0};
    const auto sa = a.sample(k / 150.0, spin);
    const auto sb = b.sample(k / 150.0, spin);
    const auto sc = c.sample(k / 150.0, spin);
    ASSERT_EQ(sa.measurement.gyro_radps, sb.measurement.gyro_radps);
    ASSERT_EQ(sa.measurement.accel_mps2, sb.measurement.accel_mps2);
    differs = differs || sa.measurement.gyro_radps != sc.measurement.gyro_radps;
  }
  EXPECT_TRUE(differs);
}

TEST(CapsuleSensor, RefusesABadRate) {
  CapsuleSensorConfig cfg;
  cfg.sample_rate_hz = 0.0;
  EXPECT_THROW(CapsuleSensor{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace ridanet::nav
