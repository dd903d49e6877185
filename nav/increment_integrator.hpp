// Increment integrator: turns the capsule's 150 Hz point samples into the samples that cross the
// slow radio chain (e.g. 0.2 s at 5 Hz), so that a radio rate far below the sensor rate does not
// alias the spin (281.25 °/s is 56.25° per 0.2 s interval).
//
// THE INCREMENT CONVENTION (the contract with the navigator; copied into idl/ridanet.idl's
// ImuSample comment). An output sample covers the interval (t_s, t_e] between two sensor
// instants N sensor samples apart (N >= 1; T = t_e - t_s, e.g. 30 samples = 0.2 s):
//   time_ns     = t_e, the end of the interval
//   interval_ns = T
//   gyro_radps  = dtheta / T, dtheta = the rotation vector of the whole interval's body
//                 rotation C_{b(t_s) b(t_e)}: the exact composition of the sensor-rate rotations,
//                 q = q(a_1) q(a_2) ... q(a_N), not their sum (|dtheta| < pi: below 900 °/s at
//                 5 Hz; beyond, dtheta is the equivalent rotation and gyro no longer a mean rate)
//   accel_mps2  = dv / T, dv = integral over the interval of C_{b(t_s) b(t)} f^b(t) dt: the
//                 velocity increment of the specific force, resolved in the body frame at the
//                 START of the interval
//   mag_ut      = mean of the N magnetometer samples in (t_s, t_e]
// The navigator consumes them as they are (nav/mechanization.hpp, compensated_increments):
// q_nb(e) = q(-zeta) q_nb(s) q(dtheta), dv^n = C_nb(s) dv, plus gravity / Coriolis / Earth-rate
// terms over T -- it must not add coning, sculling or rotation compensation of its own.
//
// Between two sensor instants the rate and specific force are taken as trapezoids of the point
// samples: the sub-step rotation is a = (w_(k-1) + w_k) dt / 2, and the force is resolved in
// b(t_s) at each instant before the trapezoid, 0.5 (C_(k-1) f_(k-1) + C_k f_k) dt, which is exact
// for a force fixed in the navigation frame (gravity at a stop) however fast the body turns.
// dt comes from the samples' own times, so the sub-steps add up to T exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/imu_measurement.hpp"

namespace ridanet::nav {

// One output sample in the convention above.
struct IncrementSample {
  std::uint64_t time_ns = 0;                             // end of the interval
  std::uint64_t interval_ns = 0;                         // T
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // dtheta / T
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // dv / T (body frame at the start)
  Eigen::Vector3d mag_ut = Eigen::Vector3d::Zero();      // mean over the interval
  std::size_t sensor_samples = 0;                        // N
};

class IncrementIntegrator {
 public:
  // samples_per_output = N >= 1 (throws std::invalid_argument otherwise).
  explicit IncrementIntegrator(int samples_per_output);

  // One sensor sample taken at time_ns (m.time_s is not used). The first sample only opens the
  // first interval. Returns the output sample when an interval closes. Throws
  // std::invalid_argument when time_ns does not increase.
  std::optional<IncrementSample> push(std::uint64_t time_ns, const ImuMeasurement& m);

  // Forget the open interval: the next sample opens a new one (after a sensor restart).
  void reset();
  int samples_per_output() const { return n_; }

 private:
  int n_;
  bool have_prev_ = false;
  std::uint64_t start_ns_ = 0;
  std::uint64_t prev_ns_ = 0;
  ImuMeasurement prev_{};
  Eigen::Vector3d prev_f_start_ = Eigen::Vector3d::Zero();  // C_(k-1) f_(k-1)
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();   // C_{b(t_s) b(t_k)}
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_sum_ = Eigen::Vector3d::Zero();
  int count_ = 0;
};

}  // namespace ridanet::nav
