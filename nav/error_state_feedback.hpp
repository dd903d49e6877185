// Closed-loop correction of an error-state filter: the estimated errors are taken out of the
// mechanized state (velocity, attitude), added to the sensor corrections (accelerometer and
// gyro biases and drifts, the spin-axis gyro scale factor) and to the encoder reference, and the
// error state is reset to zero. One definition for the offline Navigator and the OnlineNavigator.
#pragma once

#include <Eigen/Core>

#include "nav/error_state_filter.hpp"
#include "nav/mechanization.hpp"
#include "nav/rida_update.hpp"

namespace ridanet::nav {

struct SensorCorrections {
  Eigen::Vector3d& accel_bias_mps2;
  Eigen::Vector3d& gyro_bias_radps;
  double& gyro_scale_z;
  // The nominal Gauss-Markov drifts (decayed by the navigator between epochs, as the
  // truth decays on average).
  Eigen::Vector3d& accel_drift_mps2;
  Eigen::Vector3d& gyro_drift_radps;
};

void feed_back_error_state(ErrorStateFilter& filter, NavState& state, SensorCorrections c,
                           EncoderReference& encoder_ref);

}  // namespace ridanet::nav
