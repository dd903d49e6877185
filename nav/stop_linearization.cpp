#include "nav/stop_linearization.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "nav/gauss_markov.hpp"

namespace ridanet::nav {

namespace {

Eigen::Matrix3d rz(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

void StopLinearization::begin(const Eigen::Matrix3d& c_nb, double encoder_rad) {
  begun_ = true;
  encoder_first_rad_ = encoder_rad;
  c_nh_first_ = c_nb * rz(-encoder_rad);
}

void StopLinearization::accumulate(ErrorStateFilter& filter, bool at_stop, bool rotating,
                                   const Eigen::Matrix3d& c_nb, std::optional<double> encoder_rad,
                                   const Eigen::Vector3d& f_ned, double gyro_z, double dt) const {
  // At rest without rotation the true spin-axis rate is the Earth rate's body-z component
  // (e_z^T C_bn w_ie), known as f^n = -g^n is: the scale coupling is taken there, on the same
  // attitude as the gyro-bias coupling. Under rotation the measured rate (4.9 rad/s) is the
  // rate to a part in 1e3 and stays.
  const bool still = options_.at_rest && at_stop && !rotating;
  if (options_.at_rest && options_.first_estimate_attitude && at_stop && begun_) {
    const Eigen::Matrix3d c_first = c_nh_first_ * rz(encoder_rad.value_or(encoder_first_rad_));
    const double w_z = still ? c_first.col(2).dot(options_.w_ie_ned_radps) : gyro_z;
    filter.accumulate(rotating ? c_nb : c_first, c_first, f_ned, w_z, dt);
  } else {
    const double w_z = still ? c_nb.col(2).dot(options_.w_ie_ned_radps) : gyro_z;
    filter.accumulate(c_nb, f_ned, w_z, dt);
  }
}

void StopLinearization::predict(ErrorStateFilter& filter, bool at_stop, const NavState& s) const {
  const Eigen::Vector3d w_ie = earth_rate_ned_radps(s.lat_rad);
  const Eigen::Vector3d w_en = transport_rate_ned_radps(s.lat_rad, s.height_m, s.vel_ned_mps);
  if (options_.at_rest && at_stop) {
    filter.predict(w_ie + w_en, 2.0 * w_ie + w_en, -gravity_ned_mps2(s.lat_rad, s.height_m));
  } else {
    filter.predict(w_ie + w_en, 2.0 * w_ie + w_en);
  }
}

void level_tilt_covariance(ErrorStateFilter& filter, const Eigen::Matrix3d& c_nb, double g,
                           double accel_vrw, double window_s) {
  Eigen::Matrix<double, 2, 3> j;
  j.row(0) = -c_nb.row(1) / g;
  j.row(1) = c_nb.row(0) / g;
  StateMatrix& p = filter.mutable_p();
  const Eigen::Matrix3d p_b = p.block<3, 3>(kAccelBias, kAccelBias);
  const double noise = window_s > 0.0 ? accel_vrw / std::sqrt(window_s) / g : 0.0;
  // An accelerometer drift state: the window's mean drift levels in as well, and is correlated
  // with the drift at the window's end (nav/gauss_markov.hpp).
  const FilterNoise& fn = filter.noise();
  const double s_d = fn.has_accel_drift() ? fn.accel_drift_sigma_mps2 : 0.0;
  const double tau_d = fn.has_accel_drift() ? fn.accel_drift_tau_s : 0.0;
  const double mean_var = gauss_markov_window_mean_variance(s_d, tau_d, window_s);
  const double end_cov = gauss_markov_window_mean_end_covariance(s_d, tau_d, window_s);
  p.block<2, 2>(kAttitude, kAttitude) = j * p_b * j.transpose() +
                                        Eigen::Matrix2d::Identity() * (noise * noise) +
                                        j * j.transpose() * mean_var;
  p.block<2, 3>(kAttitude, kAccelBias) = j * p_b;
  p.block<3, 2>(kAccelBias, kAttitude) = (j * p_b).transpose();
  // Tilt is independent of the other states' priors (velocity, azimuth, gyro).
  for (int k = 0; k < kStateCount; ++k) {
    if ((k >= kAttitude && k < kAttitude + 2) || (k >= kAccelBias && k < kAccelBias + 3)) continue;
    p(kAttitude, k) = p(k, kAttitude) = 0.0;
    p(kAttitude + 1, k) = p(k, kAttitude + 1) = 0.0;
  }
  p.block<2, 3>(kAttitude, kAccelDrift) = j * end_cov;
  p.block<3, 2>(kAccelDrift, kAttitude) = (j * end_cov).transpose();
}

double alignment_accel_noise_mps2(const FilterNoise& n, double window_s) {
  if (!(window_s > 0.0)) return 0.0;
  const double white = n.accel_vrw_mps_per_sqrt_s * n.accel_vrw_mps_per_sqrt_s / window_s;
  const double drift = n.has_accel_drift()
                           ? gauss_markov_window_mean_variance(n.accel_drift_sigma_mps2,
                                                               n.accel_drift_tau_s, window_s)
                           : 0.0;
  return std::sqrt(white + drift);
}

}  // namespace ridanet::nav
