#include "nav/coarse_alignment.hpp"

#include <cmath>
#include <stdexcept>

namespace ridanet::nav {

EulerAngles level_from_accel(const Eigen::Vector3d& f) {
  EulerAngles e;
  e.roll_rad = std::atan2(-f.y(), -f.z());
  e.pitch_rad = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  return e;
}

double azimuth_from_mag(const Eigen::Vector3d& m, double roll_rad, double pitch_rad,
                        double declination_rad) {
  // Rotate the body field into the level (heading) frame: m_h = Ry(pitch) Rx(roll) m_b.
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double my_r = cr * m.y() - sr * m.z();
  const double mz_r = sr * m.y() + cr * m.z();
  const double mx_h = cp * m.x() + sp * mz_r;
  const double my_h = my_r;
  return wrap_two_pi(std::atan2(-my_h, mx_h) + declination_rad);
}

CoarseAlignment coarse_align(std::span<const ImuMeasurement> window, double declination_rad,
                             std::optional<double> azimuth_override_rad) {
  if (window.empty()) {
    throw std::invalid_argument("coarse_align: empty alignment window; give at least one sample");
  }
  CoarseAlignment out;
  Eigen::Vector3d mag = Eigen::Vector3d::Zero();
  for (const auto& s : window) {
    out.mean_gyro_radps += s.gyro_radps;
    out.mean_accel_mps2 += s.accel_mps2;
    mag += s.mag_ut;
  }
  const double n = static_cast<double>(window.size());
  out.mean_gyro_radps /= n;
  out.mean_accel_mps2 /= n;
  mag /= n;
  out.mean_mag_ut = mag;
  out.samples_used = window.size();
  // A static IMU reads ~9.8 m/s^2; below 1 m/s^2 the data is not accelerometer output in m/s^2.
  if (out.mean_accel_mps2.norm() < 1.0) {
    throw std::invalid_argument(
        "coarse_align: mean specific force is below 1 m/s^2; the window is not a static record "
        "in m/s^2 (check the accelerometer unit)");
  }
  out.attitude = level_from_accel(out.mean_accel_mps2);
  if (azimuth_override_rad) {
    out.attitude.azimuth_rad = wrap_two_pi(*azimuth_override_rad);
  } else {
    if (mag.norm() <= 0.0) {
      throw std::invalid_argument(
          "coarse_align: no magnetometer signal in the window and no azimuth given");
    }
    out.attitude.azimuth_rad =
        azimuth_from_mag(mag, out.attitude.roll_rad, out.attitude.pitch_rad, declination_rad);
  }
  return out;
}

}  // namespace ridanet::nav
