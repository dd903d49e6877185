#include "nav/increment_integrator.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "nav/attitude.hpp"

namespace ridanet::nav {

IncrementIntegrator::IncrementIntegrator(int samples_per_output) : n_(samples_per_output) {
  if (n_ < 1) {
    throw std::invalid_argument(fmt::format(
        "increment_integrator: samples_per_output = {} must be >= 1 (30 = 0.2 s at 150 Hz)", n_));
  }
}

void IncrementIntegrator::reset() {
  have_prev_ = false;
  count_ = 0;
}

std::optional<IncrementSample> IncrementIntegrator::push(std::uint64_t time_ns,
                                                         const ImuMeasurement& m) {
  if (have_prev_ && time_ns <= prev_ns_) {
    throw std::invalid_argument(fmt::format(
        "increment_integrator: sample time {} ns does not follow the previous {} ns; feed the "
        "sensor samples in time order",
        time_ns, prev_ns_));
  }
  if (!have_prev_ || count_ == 0) {
    // Open an interval at this instant (the previous interval's last sample is the new start).
    if (!have_prev_) {
      prev_ = m;
      prev_ns_ = time_ns;
      have_prev_ = true;
    }
    start_ns_ = prev_ns_;
    q_ = Eigen::Quaterniond::Identity();
    prev_f_start_ = prev_.accel_mps2;
    dv_.setZero();
    mag_sum_.setZero();
    if (prev_ns_ == time_ns) return std::nullopt;  // the very first sample
  }
  const double dt = static_cast<double>(time_ns - prev_ns_) * 1e-9;
  q_ = (q_ * quat_from_rotvec(0.5 * (prev_.gyro_radps + m.gyro_radps) * dt)).normalized();
  const Eigen::Vector3d f_start = q_ * m.accel_mps2;
  dv_ += 0.5 * (prev_f_start_ + f_start) * dt;
  prev_f_start_ = f_start;
  mag_sum_ += m.mag_ut;
  prev_ = m;
  prev_ns_ = time_ns;
  if (++count_ < n_) return std::nullopt;

  IncrementSample out;
  out.time_ns = time_ns;
  out.interval_ns = time_ns - start_ns_;
  const double t = static_cast<double>(out.interval_ns) * 1e-9;
  out.gyro_radps = rotvec_from_quat(q_) / t;
  out.accel_mps2 = dv_ / t;
  out.mag_ut = mag_sum_ / static_cast<double>(n_);
  out.sensor_samples = static_cast<std::size_t>(n_);
  count_ = 0;
  return out;
}

}  // namespace ridanet::nav
