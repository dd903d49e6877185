// The capsule's sensor, streaming: a tool at rest at a latitude / height with a base attitude,
// spun about body z by an angle theta(t) that the CALLER supplies at every sensor instant (angle,
// rate, angular acceleration -- the capsule service reads them from the motor's encoder
// stream). Each call returns what the IMU reads at that instant and the truth:
//
//   truth  C_nb = C_nb0 Rz(theta),  w_ib^b, f_ib^b  from nav/rida_table's spin_truth()
//   gyro   = errors( w_ib^b + vibration )   accel = errors( f_ib^b + vibration )
//   mag    = magnetometer( C_nb )
//
// While drilling (config.drilling), theta = motor angle + string angle (nav/drilling_motion)
// and the string's translational vibration a^h (base frame) is part of the truth:
// f_ib^b += C_bn C_nb0 a^h. The stepper's ripple (config.vibration) stays locked to the motor
// angle alone.
//
// Samples are point samples at the given instant (as nav/imu_simulator's). The error model
// (nav/imu_error_model, preset figures from nav/imu_preset) advances by 1 / sample_rate_hz per
// call, so the caller must call it once per sensor instant, in time order. One seed -> one
// realisation: the same calls give bit-identical samples.
//
// With config.plan, the truth is the plan's (nav/drilling_plan.hpp: the capsule moving along a
// well path, Earth rate, gravity, transport rate and Coriolis where it is) with the motor's spin
// on top of the string's.
//
// Base attitude: roll / pitch / azimuth of body x (dcm_nb_from_roll_pitch_azimuth, aerospace
// Z-Y-X), or the borehole form inclination / azimuth / tool face with body z along the hole
// (dcm_nb_from_inclination_azimuth_toolface, nav/hole_direction.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "nav/drilling_motion.hpp"
#include "nav/drilling_plan.hpp"
#include "nav/hole_direction.hpp"
#include "nav/imu_error_model.hpp"
#include "nav/imu_measurement.hpp"
#include "nav/imu_preset.hpp"
#include "nav/imu_simulator.hpp"
#include "nav/magnetometer_model.hpp"
#include "nav/rida_table.hpp"
#include "nav/vibration_model.hpp"

namespace ridanet::nav {

struct CapsuleSensorConfig {
  ImuPreset preset = memsense_preset();
  CalibrationState calibration = CalibrationState::kCalibrated;
  std::optional<ImuErrorParams> errors;  // replaces the preset's when set
  bool sensor_errors = true;             // false: perfect sensors (truth passed through)
  double sample_rate_hz = kThesisSampleRate_hz;
  double temperature_c = 25.0;
  double latitude_rad = 0.0;
  double height_m = 0.0;
  Eigen::Matrix3d base_dcm_nb = Eigen::Matrix3d::Identity();  // attitude at theta = 0
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
  std::optional<MagnetometerConfig> magnetometer;  // unset: mag_ut = 0
  std::optional<VibrationParams> vibration;        // unset: no vibration (stepper ripple)
  // Drilling: the string turns the capsule about the hole axis on top of the motor's spin, and
  // shakes it (nav/drilling_motion.hpp). Unset: the capsule moves only with the motor.
  std::optional<DrillingMotionParams> drilling;
  // Drilling a well path (nav/drilling_plan.hpp): the base attitude, position and motion follow
  // the plan in time, its string windows turn and shake the capsule; replaces base_dcm_nb,
  // latitude_rad, height_m and `drilling`.
  std::shared_ptr<const DrillingPlan> plan;
  std::uint64_t seed = 1;
};

// Spin state at one instant (the motor shaft as its encoder reports it).
struct SpinSample {
  double angle_rad = 0.0;
  double rate_radps = 0.0;
  double accel_radps2 = 0.0;
};

struct CapsuleSensorSample {
  ImuMeasurement measurement;
  TableTruth truth;        // attitude (q_nb, dcm_nb), spin angle, true w_ib^b and f_ib^b
  DrillingState drilling;  // the string's part of the motion (zero unless drilling)
};

class CapsuleSensor {
 public:
  // Throws std::invalid_argument naming the field for a bad rate or error parameters.
  explicit CapsuleSensor(const CapsuleSensorConfig& config);

  CapsuleSensorSample sample(double time_s, const SpinSample& spin);

  const CapsuleSensorConfig& config() const { return config_; }
  const SpinFrame& frame() const { return frame_; }
  const ImuErrorModel& error_model() const { return errors_; }
  std::size_t samples_taken() const { return count_; }

 private:
  CapsuleSensorConfig config_;
  SpinFrame frame_;
  ImuErrorModel errors_;
  std::optional<MagnetometerModel> mag_;
  std::optional<VibrationModel> vibration_;
  std::optional<DrillingMotion> drilling_;
  double previous_angle_rad_ = 0.0;
  std::size_t count_ = 0;
};

}  // namespace ridanet::nav
