// The magnetometer heading update shared by the two navigators (nav/magnetic_heading_update.hpp).
// The same simulated connection stop -- ADIS16488A in a 30 deg hole at 70 deg azimuth, 60 s
// static, then the R-IDA spin at 281.25 deg/s with 2 uT of x/y hard iron, z bias and axial
// interference -- goes to the offline Navigator as 150 Hz point samples (each reading
// de-rotated by its own encoder angle) and, through the capsule's increment integrator, to the
// OnlineNavigator as 5 Hz increments (each interval's MEAN reading over a 56 deg arc). Numbers
// the project did not compute: the field the simulator was given, turned into the housing frame
// by the true attitude, plus the body-z offsets the test put in; and the true azimuth.
#include "nav/magnetic_heading_update.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <gtest/gtest.h>

#include "nav/capsule_sensor.hpp"
#include "nav/encoder_model.hpp"
#include "nav/hole_direction.hpp"
#include "nav/increment_integrator.hpp"
#include "nav/magnetometer_model.hpp"
#include "nav/monte_carlo.hpp"
#include "nav/navigator.hpp"
#include "nav/online_navigator.hpp"
#include "nav/online_navigator_preset.hpp"

namespace ridanet::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLat_rad = 51.0794278 * kDeg;  // thesis lab (§3.1.4)
constexpr double kHeight_m = 1106.6;
constexpr double kDeclination_rad = 14.7666 * kDeg;  // thesis §3.1.4
constexpr double kStatic_s = 60.0;
constexpr double kSpin_s = 80.0;
constexpr double kSpinRate_radps = 281.25 * kDeg;      // thesis §3.1.5
constexpr double kMotorAccel_radps2 = 50.0;            // the scenario's stepper ramp
constexpr double kHeadingStartError_rad = 1.5 * kDeg;  // the alignment's given heading is off
constexpr double kAxial_ut = 0.22;                     // ISCWSA MWD AMIL, 1 sigma
constexpr double kBiasZ_ut = 0.07;                     // ISCWSA MWD MBZ, 1 sigma

struct Comparison {
  Eigen::Vector3d expected_housing_field_ut;
  std::optional<MagneticSurveyResult> offline, online;
  Eigen::Matrix3d c_nh_true = Eigen::Matrix3d::Identity();
  double true_hole_azimuth_rad = 0.0;
  double offline_azimuth_rad = 0.0, online_azimuth_rad = 0.0;
  double offline_sigma_rad = 0.0, online_sigma_rad = 0.0;
  double offline_before_rad = 0.0, online_before_rad = 0.0;  // azimuth error before the update
};

Comparison run_comparison(std::uint64_t seed) {
  const ImuPreset preset = adis16488a_preset();
  const ImuErrorParams params = imu_error_params(preset);
  const double inclination = 30.0 * kDeg, hole_azimuth = 70.0 * kDeg, toolface = 0.4;
  const Eigen::Matrix3d c_nh =
      dcm_nb_from_inclination_azimuth_toolface(inclination, hole_azimuth, toolface);

  CapsuleSensorConfig cc;
  cc.preset = preset;
  cc.latitude_rad = kLat_rad;
  cc.height_m = kHeight_m;
  cc.base_dcm_nb = c_nh;
  cc.seed = seed;
  MagnetometerConfig mag;
  // Lab-like field: 56 uT, the thesis' declination, 73 deg dip.
  mag.field_ned_ut = field_ned_from_declination_inclination(56.0, kDeclination_rad, 73.0 * kDeg);
  mag.params.hard_iron_ut = Eigen::Vector3d(2.0, -1.5, kBiasZ_ut);
  mag.params.axial_interference_ut = kAxial_ut;
  mag.params.noise_ut = preset.mag_noise_ut;
  mag.params.lsb_ut = preset.mag_lsb_ut;
  cc.magnetometer = mag;
  CapsuleSensor sensor(cc);

  const FieldElements truth = field_elements(mag.field_ned_ut);
  MagnetometerAiding aid;
  aid.reference.field = truth;
  aid.reference.sigma =
      reference_sigma(MagneticReferenceModel::kIfr, truth.total_ut * std::cos(truth.dip_rad));
  aid.sensor.noise_ut = preset.mag_noise_ut;
  aid.survey_s = 60.0;

  const double heading0 =
      euler_from_dcm(c_nh).azimuth_rad + kHeadingStartError_rad;  // of body x at theta = 0

  NavigatorConfig off;
  off.method = AidingMethod::kRida;
  off.lat_rad = kLat_rad;
  off.height_m = kHeight_m;
  off.declination_rad = kDeclination_rad;
  off.alignment_s = kStatic_s;
  off.initial_azimuth_rad = heading0;
  off.nominal_dt_s = 1.0 / 150.0;
  off.noise = filter_noise_for(params, 1.0 / 150.0);
  off.sigma0 = initial_sigma_for(params, 2.0 * kDeg);
  off.magnetometer = aid;
  Navigator offline(off);

  OnlineNavigatorConfig on;
  on.lat_rad = kLat_rad;
  on.height_m = kHeight_m;
  on.declination_rad = kDeclination_rad;
  on.initial_azimuth_rad = heading0;
  on.alignment_s = kStatic_s;
  on.request_rotation = false;  // the test runs the motor on its own schedule
  apply_sensor_preset(on, preset);
  on.magnetometer = aid;
  OnlineNavigator online(on);

  IncrementIntegrator integ(30);  // 5 Hz, as the capsule sends them
  const EncoderModel encoder;
  Comparison c;
  const double t_end = kStatic_s + kSpin_s;
  auto motor = [](double t) -> SpinSample {
    const double tau = t - kStatic_s, tr = kSpinRate_radps / kMotorAccel_radps2;
    if (tau <= 0.0) return {0.0, 0.0, 0.0};
    if (tau < tr)
      return {0.5 * kMotorAccel_radps2 * tau * tau, kMotorAccel_radps2 * tau, kMotorAccel_radps2};
    return {0.5 * kSpinRate_radps * tr + kSpinRate_radps * (tau - tr), kSpinRate_radps, 0.0};
  };
  double az_before_off = 0.0, az_before_on = 0.0;
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / 150.0;
    if (t > t_end) break;
    const SpinSample m = motor(t);
    const CapsuleSensorSample s = sensor.sample(t, m);
    const double enc = encoder.angle_from_counts(encoder.counts(m.angle_rad));
    const bool had_off = offline.last_survey().has_value();
    if (offline.aligned() && !had_off) {
      az_before_off = azimuth_of_body_z(offline.state().q_nb.toRotationMatrix());
    }
    offline.push(s.measurement, enc);
    if (!had_off && offline.last_survey()) {
      c.offline = offline.last_survey();
      c.offline_before_rad = wrap_pi(az_before_off - hole_azimuth);
    }
    const auto inc =
        integ.push(static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * 1e9 / 150.0)),
                   s.measurement);
    if (!inc) continue;
    OnlineSample os;
    os.time_ns = inc->time_ns;
    os.interval_ns = inc->interval_ns;
    os.gyro_radps = inc->gyro_radps;
    os.accel_mps2 = inc->accel_mps2;
    os.mag_ut = inc->mag_ut;
    os.encoder_rad = enc;
    const bool had_on = online.last_magnetic_survey().has_value();
    if (online.aligned() && !had_on) {
      az_before_on = azimuth_of_body_z(online.output().q_nb.toRotationMatrix());
    }
    online.push(os);
    if (!had_on && online.last_magnetic_survey()) {
      c.online = online.last_magnetic_survey();
      c.online_before_rad = wrap_pi(az_before_on - hole_azimuth);
    }
  }
  // The housing frame is the body frame at theta = 0: the field there, plus what does not turn
  // away (z hard iron and axial interference along body z).
  c.expected_housing_field_ut =
      c_nh.transpose() * mag.field_ned_ut + Eigen::Vector3d(0.0, 0.0, kBiasZ_ut + kAxial_ut);
  c.true_hole_azimuth_rad = hole_azimuth;
  c.c_nh_true = c_nh;
  const Eigen::Matrix3d c_off = offline.state().q_nb.toRotationMatrix();
  const Eigen::Quaterniond q_on = online.output().q_nb;
  c.offline_azimuth_rad = azimuth_of_body_z(c_off);
  c.online_azimuth_rad = azimuth_of_body_z(q_on.toRotationMatrix());
  c.offline_sigma_rad = hole_direction_sigma_rad(
      offline.state().q_nb, offline.filter().p().block<3, 3>(kAttitude, kAttitude))(1);
  c.online_sigma_rad =
      hole_direction_sigma_rad(q_on, online.filter().p().block<3, 3>(kAttitude, kAttitude))(1);
  return c;
}

// What the survey measured, free of the INS attitude it was compared with: the innovation less
// the part the INS's own attitude error explains (h . eps, eps from the INS housing attitude the
// survey used and the housing's true one, which is constant: the housing is at rest).
double measurement_error_rad(const MagneticSurveyResult& r, const Eigen::Matrix3d& c_nh_true) {
  const Eigen::Vector3d eps =
      rotvec_from_quat(Eigen::Quaterniond(r.c_nh_est * c_nh_true.transpose()));
  return r.heading.innovation_rad - r.heading.h_attitude.dot(eps);
}

TEST(MagneticHeadingUpdate, OnlineIncrementsAndOfflinePointSamplesGiveTheSameSurvey) {
  const Comparison c = run_comparison(3);
  ASSERT_TRUE(c.offline.has_value()) << "the offline Navigator took no survey";
  ASSERT_TRUE(c.online.has_value()) << "the OnlineNavigator took no survey";
  std::printf("revolutions: offline %.0f, online %.0f\n", c.offline->revolutions,
              c.online->revolutions);
  for (int i = 0; i < 3; ++i) {
    std::printf("housing field %d: expected %.4f, offline %+.4f, online %+.4f uT\n", i,
                c.expected_housing_field_ut(i),
                c.offline->housing_field_ut(i) - c.expected_housing_field_ut(i),
                c.online->housing_field_ut(i) - c.expected_housing_field_ut(i));
  }
  std::printf("|B| measured: offline %.4f, online %.4f uT; dip %.4f / %.4f deg\n",
              c.offline->quality.measured.total_ut, c.online->quality.measured.total_ut,
              c.offline->quality.measured.dip_rad / kDeg,
              c.online->quality.measured.dip_rad / kDeg);
  std::printf("innovation: offline %+.4f, online %+.4f deg; sigma %.4f / %.4f deg\n",
              c.offline->heading.innovation_rad / kDeg, c.online->heading.innovation_rad / kDeg,
              c.offline->heading.sigma_rad / kDeg, c.online->heading.sigma_rad / kDeg);
  std::printf(
      "hole azimuth error before the update: offline %+.3f, online %+.3f deg; after: "
      "offline %+.3f (sigma %.3f), online %+.3f (sigma %.3f) deg\n",
      c.offline_before_rad / kDeg, c.online_before_rad / kDeg,
      wrap_pi(c.offline_azimuth_rad - c.true_hole_azimuth_rad) / kDeg, c.offline_sigma_rad / kDeg,
      wrap_pi(c.online_azimuth_rad - c.true_hole_azimuth_rad) / kDeg, c.online_sigma_rad / kDeg);
  EXPECT_GE(c.online->revolutions, 40.0);
  EXPECT_TRUE(c.offline->quality.passed());
  EXPECT_TRUE(c.online->quality.passed());
  EXPECT_TRUE(c.offline->applied);
  EXPECT_TRUE(c.online->applied);
  // Both surveys measure the field the simulator was given, in the housing frame: the x/y hard
  // iron (2.5 uT) turned away, the body-z offsets kept. Left: noise (0.045 uT / sqrt(9000)),
  // the magnetometer's 0.01 uT LSB, the part of a revolution past the last whole one.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(c.offline->housing_field_ut(i), c.expected_housing_field_ut(i), 0.02) << i;
    EXPECT_NEAR(c.online->housing_field_ut(i), c.expected_housing_field_ut(i), 0.02) << i;
  }
  // The two navigators' surveys measure the same heading: their innovations differ by the two
  // INS attitudes (two filters, 10 Hz and 5 Hz epochs, make different gyrocompass estimates of
  // the same stop), but what is left after each INS's own error is the same to the housing
  // fields' 0.02 uT over H = 16.4 uT (1.2 mrad), a sixth of the update's sigma.
  EXPECT_NEAR(c.online->quality.measured.total_ut, c.offline->quality.measured.total_ut, 0.02);
  const double v_off = measurement_error_rad(*c.offline, c.c_nh_true);
  const double v_on = measurement_error_rad(*c.online, c.c_nh_true);
  std::printf("measurement error: offline %+.4f, online %+.4f deg\n", v_off / kDeg, v_on / kDeg);
  EXPECT_NEAR(v_on, v_off, 1.2e-3);
  // And it is what the body-z offsets make of a heading (the ISCWSA AMIL weight): 0.29 uT along
  // the tool axis, sin(inclination) sin(magnetic azimuth) of it across the horizontal field H,
  // +0.42 deg here; the reference is exact.
  const double h_ut = 56.0 * std::cos(73.0 * kDeg);
  const double predicted = (kBiasZ_ut + kAxial_ut) * std::sin(30.0 * kDeg) *
                           std::sin(70.0 * kDeg - kDeclination_rad) / h_ut;
  EXPECT_NEAR(v_off, predicted, 0.03 * kDeg);
  EXPECT_NEAR(v_on, predicted, 0.03 * kDeg);
  // The update pulls both azimuths to the truth, within 3 sigma. They agree with each other to
  // what is left of their 1.25 deg prior difference, about R / (P + R) of it (the 0.47 deg
  // update against a 2 deg prior: 5 %), plus their tilts times tan(dip): half a sigma.
  for (const double az : {c.offline_azimuth_rad, c.online_azimuth_rad}) {
    EXPECT_LT(std::abs(wrap_pi(az - c.true_hole_azimuth_rad)), 3.0 * c.online_sigma_rad);
  }
  EXPECT_LT(std::abs(wrap_pi(c.online_azimuth_rad - c.offline_azimuth_rad)),
            0.5 * c.online_sigma_rad);
}

}  // namespace
}  // namespace ridanet::nav
