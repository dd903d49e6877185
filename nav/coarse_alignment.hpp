// Coarse alignment of a static IMU: accelerometer levelling for roll and pitch, magnetometer
// heading (tilt-compensated) plus declination for azimuth (thesis section 2.1.5.2, eq. 2.15-2.17;
// Titterton & Weston 2nd ed. ch. 10.2). At rest the accelerometers measure f^b = C_bn [0 0 -g].
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "nav/attitude.hpp"
#include "nav/imu_measurement.hpp"

namespace ridanet::nav {

// Roll and pitch from a mean specific force at rest (azimuth left 0).
EulerAngles level_from_accel(const Eigen::Vector3d& mean_accel_mps2);

// Tilt-compensated magnetic heading plus declination (east positive) -> true azimuth in [0, 2pi).
double azimuth_from_mag(const Eigen::Vector3d& mean_mag, double roll_rad, double pitch_rad,
                        double declination_rad);

struct CoarseAlignment {
  EulerAngles attitude;
  Eigen::Vector3d mean_gyro_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_accel_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_mag_ut = Eigen::Vector3d::Zero();
  std::size_t samples_used = 0;
};

// Averages the window and levels; the azimuth comes from the magnetometer unless
// `azimuth_override_rad` is given (e.g. a reference heading from a survey tool).
// Throws std::invalid_argument on an empty window or one with no gravity signal.
CoarseAlignment coarse_align(std::span<const ImuMeasurement> window, double declination_rad,
                             std::optional<double> azimuth_override_rad = std::nullopt);

}  // namespace ridanet::nav
