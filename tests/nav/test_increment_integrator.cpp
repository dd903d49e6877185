// Increment integrator: the convention (rotation vector of the composed rotation, velocity
// increment in the start body frame) against hand-derived rotations, and the aliasing study the
// radio rate makes necessary: a 56.25°-per-interval spin (281.25 °/s at 5 Hz) in a 30° hole.
// References: the quaternion product Rx(90°) Ry(90°) = 120° about (1,1,1)/sqrt(3) (worked by
// hand: (c, s, 0, 0)(c, 0, s, 0) = (1/2, 1/2, 1/2, 1/2)); gravity fixed in n.
#include "nav/increment_integrator.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "nav/attitude.hpp"
#include "nav/capsule_sensor.hpp"
#include "nav/mechanization.hpp"
#include "nav/rida_table.hpp"

namespace ridanet::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::uint64_t time_ns_of(int k, double rate_hz) {
  return static_cast<std::uint64_t>(std::llround(k * 1e9 / rate_hz));
}

TEST(IncrementIntegrator, ComposesRotationsInsteadOfAddingThem) {
  // 31 samples, N = 30: 90° about x, then 90° about y, separated by zero-rate samples so that the
  // trapezoids do not mix the axes.
  const double dt = 1.0 / 150.0;
  const double w = (std::numbers::pi / 2.0) / (14.0 * dt);
  IncrementIntegrator integ(30);
  std::optional<IncrementSample> out;
  for (int k = 0; k <= 30; ++k) {
    ImuMeasurement m;
    if (k >= 1 && k <= 14) m.gyro_radps = {w, 0, 0};
    if (k >= 16 && k <= 29) m.gyro_radps = {0, w, 0};
    m.mag_ut = {static_cast<double>(k), 0, 0};
    out = integ.push(time_ns_of(k, 150.0), m);
    if (k < 30) {
      ASSERT_FALSE(out);
    }
  }
  ASSERT_TRUE(out);
  EXPECT_EQ(out->time_ns, 200000000u);
  EXPECT_EQ(out->interval_ns, 200000000u);
  EXPECT_EQ(out->sensor_samples, 30u);
  const Eigen::Vector3d expected =
      Eigen::Vector3d::Ones().normalized() * (2.0 * std::numbers::pi / 3.0);
  // The sub-steps use the samples' nanosecond times (k * 1e9 / 150 rounded): the x and y turns
  // are each 90° to within 0.5 ns / 6.67 ms = 8e-8 of themselves.
  EXPECT_LT((out->gyro_radps * 0.2 - expected).norm(), 2e-7);
  EXPECT_NEAR(out->mag_ut.x(), 15.5, 1e-12);  // mean of 1..30
}

TEST(IncrementIntegrator, VelocityIncrementOfGravityIsExactWhileSpinning) {
  CapsuleSensorConfig cfg;
  cfg.sensor_errors = false;
  cfg.latitude_rad = 51.0794278 * kDeg;
  cfg.base_dcm_nb = dcm_nb_from_inclination_azimuth_toolface(30 * kDeg, 70 * kDeg, 0.3);
  CapsuleSensor sensor(cfg);
  IncrementIntegrator integ(30);
  const double rate = 281.25 * kDeg;
  Eigen::Matrix3d c_start = cfg.base_dcm_nb;
  int checked = 0;
  for (int k = 0; k <= 300; ++k) {
    const double t = k / 150.0;
    const CapsuleSensorSample s = sensor.sample(t, {rate * t, rate, 0.0});
    const auto out = integ.push(time_ns_of(k, 150.0), s.measurement);
    if (!out) continue;
    // dv / T = C_b(start)n [0 0 -g] up to the Earth's turn over T (Omega T g ~ 1.4e-4 m/s^2).
    const Eigen::Vector3d f_expected =
        c_start.transpose() * Eigen::Vector3d(0, 0, -sensor.frame().gravity_mps2);
    EXPECT_LT((out->accel_mps2 - f_expected).norm(), 2e-4) << k;
    // A sum of the body-frame samples instead would average the rotating part away:
    // |f_h| = g sin 30° = 4.9 m/s^2 shrinks by sin(28.1°)/0.49 rad.
    c_start = s.truth.dcm_nb;
    ++checked;
  }
  EXPECT_EQ(checked, 10);
}

// The aliasing study: perfect sensors, 30° hole, 2.03 s still, then 281.25 °/s (ramps of
// 20 rad/s^2) until 117 s, still to 120 s. Navigated three ways from the true initial state.
TEST(IncrementIntegrator, IncrementsNavigateLikeTheSensorRateAndPointSamplingDoesNot) {
  RidaTableConfig tc;
  tc.max_accel_radps2 = 20.0;
  const RidaTable motor(tc, {ProfileSegment::hold(2.03), ProfileSegment::run(281.25 * kDeg, 115.0),
                             ProfileSegment::hold(10.0)});
  CapsuleSensorConfig cfg;
  cfg.sensor_errors = false;
  cfg.latitude_rad = 51.0794278 * kDeg;
  cfg.height_m = 1106.6;
  cfg.base_dcm_nb = dcm_nb_from_inclination_azimuth_toolface(30 * kDeg, 70 * kDeg, 0.0);
  CapsuleSensor sensor(cfg);

  NavState s0;
  s0.q_nb = Eigen::Quaterniond(cfg.base_dcm_nb);
  s0.lat_rad = cfg.latitude_rad;
  s0.height_m = cfg.height_m;
  Mechanizer fast(s0, {.hold_height = true});  // 150 Hz, the Navigator's trapezoids
  Mechanizer incr(s0, {.hold_height = true, .compensated_increments = true});
  Mechanizer naive(s0, {.hold_height = true});  // every 30th point sample, as if sent at 5 Hz
  IncrementIntegrator integ(30);
  ImuMeasurement prev, prev_naive;
  TableTruth truth;
  const int n = 120 * 150;
  for (int k = 0; k <= n; ++k) {
    const double t = k / 150.0;
    const TableTruth mt = motor.truth(t);
    const CapsuleSensorSample s = sensor.sample(t, {mt.angle_rad, mt.rate_radps, mt.accel_radps2});
    truth = s.truth;
    const ImuMeasurement& m = s.measurement;
    if (k > 0) {
      const double dt = 1.0 / 150.0;
      fast.update(0.5 * (m.gyro_radps + prev.gyro_radps) * dt,
                  0.5 * (m.accel_mps2 + prev.accel_mps2) * dt, dt);
    }
    prev = m;
    if (const auto out = integ.push(time_ns_of(k, 150.0), m)) {
      const double t_int = static_cast<double>(out->interval_ns) * 1e-9;
      incr.update(out->gyro_radps * t_int, out->accel_mps2 * t_int, t_int);
    }
    if (k % 30 == 0) {
      if (k > 0) {
        naive.update(0.5 * (m.gyro_radps + prev_naive.gyro_radps) * 0.2,
                     0.5 * (m.accel_mps2 + prev_naive.accel_mps2) * 0.2, 0.2);
      }
      prev_naive = m;
    }
  }
  auto angle_deg = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
    return rotvec_from_quat(a.conjugate() * b).norm() / kDeg;
  };
  const double incr_vs_fast = angle_deg(incr.state().q_nb, fast.state().q_nb);
  const double fast_vs_truth = angle_deg(fast.state().q_nb, truth.q_nb);
  const double incr_vs_truth = angle_deg(incr.state().q_nb, truth.q_nb);
  const double naive_vs_truth = angle_deg(naive.state().q_nb, truth.q_nb);
  std::printf(
      "after 120 s: increments vs 150 Hz %.3g deg; vs truth: 150 Hz %.3g deg, increments %.3g "
      "deg, 5 Hz point samples %.3g deg; |v|: 150 Hz %.3g, increments %.3g, point %.3g m/s\n",
      incr_vs_fast, fast_vs_truth, incr_vs_truth, naive_vs_truth, fast.state().vel_ned_mps.norm(),
      incr.state().vel_ned_mps.norm(), naive.state().vel_ned_mps.norm());
  EXPECT_LT(incr_vs_fast, 0.001);
  // Both keep the sensor-rate trapezoids' own error at the ramp corners (0.0017° here).
  EXPECT_LT(incr_vs_truth, 0.005);
  EXPECT_GT(naive_vs_truth, 100.0 * 0.001);  // point sampling misses what the ramps turned
}

TEST(IncrementIntegrator, RefusesTimeGoingBackAndBadN) {
  EXPECT_THROW(IncrementIntegrator{0}, std::invalid_argument);
  IncrementIntegrator integ(3);
  integ.push(10, {});
  EXPECT_THROW(integ.push(10, {}), std::invalid_argument);
}

}  // namespace
}  // namespace ridanet::nav
