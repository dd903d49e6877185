#include "nav/capsule_sensor.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Geometry>

namespace ridanet::nav {

namespace {

ImuErrorParams error_params(const CapsuleSensorConfig& c) {
  if (!c.sensor_errors) return ImuErrorParams{};  // all zero: perfect sensors
  return c.errors ? *c.errors : imu_error_params(c.preset, c.calibration);
}

const CapsuleSensorConfig& checked(const CapsuleSensorConfig& c) {
  if (!(c.sample_rate_hz > 0.0) || !std::isfinite(c.sample_rate_hz)) {
    throw std::invalid_argument(
        fmt::format("capsule_sensor: CapsuleSensorConfig.sample_rate_hz = {} must be a finite "
                    "rate > 0 (the capsule samples at 150 Hz)",
                    c.sample_rate_hz));
  }
  if (!c.base_dcm_nb.allFinite() ||
      (c.base_dcm_nb * c.base_dcm_nb.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-9) {
    throw std::invalid_argument(
        "capsule_sensor: CapsuleSensorConfig.base_dcm_nb is not a rotation matrix; build it with "
        "dcm_nb_from_roll_pitch_azimuth or dcm_nb_from_inclination_azimuth_toolface");
  }
  return c;
}

}  // namespace

CapsuleSensor::CapsuleSensor(const CapsuleSensorConfig& config)
    : config_(checked(config)),
      frame_(make_spin_frame(config.base_dcm_nb, Eigen::Vector3d::UnitZ(), config.latitude_rad,
                             config.height_m, config.lever_arm_b_m)),
      errors_(error_params(config), config.seed) {
  if (config.magnetometer) {
    mag_.emplace(config.magnetometer->params, config.magnetometer->field_ned_ut, config.seed);
  }
  if (config.vibration) vibration_.emplace(*config.vibration, config.seed);
  if (config.drilling) drilling_.emplace(*config.drilling);
}

CapsuleSensorSample CapsuleSensor::sample(double time_s, const SpinSample& spin) {
  const double dt = 1.0 / config_.sample_rate_hz;
  CapsuleSensorSample out;
  if (config_.plan) {
    out.drilling = config_.plan->kinematics_at(time_s).string;
    out.truth = config_.plan->truth(time_s, spin.angle_rad, spin.rate_radps, spin.accel_radps2);
  } else if (drilling_) {
    out.drilling = drilling_->at(time_s);
    const DrillingState& d = out.drilling;
    out.truth = spin_truth(frame_, time_s, spin.angle_rad + d.angle_rad,
                           spin.rate_radps + d.rate_radps, spin.accel_radps2 + d.accel_radps2);
    out.truth.accel_mps2 += out.truth.dcm_nb.transpose() * (frame_.dcm_nb0 * d.accel_base_mps2);
  } else {
    out.truth = spin_truth(frame_, time_s, spin.angle_rad, spin.rate_radps, spin.accel_radps2);
  }
  Eigen::Vector3d gyro = out.truth.gyro_radps;
  Eigen::Vector3d accel = out.truth.accel_mps2;
  if (vibration_) {
    // The first sample has no previous angle: no motion, no vibration (VibrationModel's rule).
    const double begin = count_ == 0 ? spin.angle_rad : previous_angle_rad_;
    const VibrationOutput v = vibration_->sample(begin, spin.angle_rad);
    gyro += v.gyro_radps;
    accel += v.accel_mps2;
  }
  previous_angle_rad_ = spin.angle_rad;
  out.measurement.time_s = time_s;
  if (config_.sensor_errors) {
    const ImuErrorOutput e = errors_.apply(gyro, accel, dt, config_.temperature_c);
    out.measurement.gyro_radps = e.gyro_radps;
    out.measurement.accel_mps2 = e.accel_mps2;
  } else {
    out.measurement.gyro_radps = gyro;
    out.measurement.accel_mps2 = accel;
  }
  if (mag_) out.measurement.mag_ut = mag_->measure(out.truth.dcm_nb);
  ++count_;
  return out;
}

}  // namespace ridanet::nav
