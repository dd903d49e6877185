#include "nav/error_state_feedback.hpp"

#include "nav/attitude.hpp"
#include "nav/state_index.hpp"

namespace ridanet::nav {

void feed_back_error_state(ErrorStateFilter& filter, NavState& s, SensorCorrections c,
                           EncoderReference& encoder_ref) {
  const StateVector& x = filter.x();
  s.vel_ned_mps -= x.segment<3>(kVelocity);
  s.q_nb = (quat_from_rotvec(-x.segment<3>(kAttitude)) * s.q_nb).normalized();
  c.accel_bias_mps2 += x.segment<3>(kAccelBias);
  c.gyro_bias_radps += x.segment<3>(kGyroBias);
  c.gyro_scale_z += x(kGyroScaleZ);
  c.accel_drift_mps2 += x.segment<3>(kAccelDrift);
  c.gyro_drift_radps += x.segment<3>(kGyroDrift);
  if (encoder_ref.established())
    encoder_ref.correct(x.segment<2>(kReferenceTilt), x(kSpinReference));
  filter.reset_error_state();
}

}  // namespace ridanet::nav
