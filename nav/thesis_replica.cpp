#include "nav/thesis_replica.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace ridanet::nav {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEarthRate_radps = 7.292115e-5;  // the listing's EarthRotation (WGS-84)

Eigen::Matrix3d listing_skew(double n, double e, double d) {
  // App. C lines 4930-4940: [0, -D, E; D, 0, -N; -E, N, 0].
  Eigen::Matrix3d m;
  m << 0.0, -d, e, d, 0.0, -n, -e, n, 0.0;
  return m;
}

}  // namespace

ThesisReplica::ThesisReplica(const ThesisReplicaConfig& c, const Eigen::Matrix3d& r_b_l0)
    : config_(c), r_b_l0_(r_b_l0), rng_(c.seed) {
  // Process noise, lines 5040-5090 (units exactly as the listing uses them).
  ThesisVector w = ThesisVector::Zero();
  const double gyro = 0.65 * std::sqrt(2.0 / 5.0);
  w.segment<3>(6).setConstant(gyro);
  w(9) = 0.0020 * std::sqrt(2.0 * (1.0 / 15.0));
  w(10) = 0.0019 * std::sqrt(2.0 * (1.0 / 15.0));
  w(11) = 0.0022 * std::sqrt(2.0 * (1.0 / 15.0));
  qd_ = w * w.transpose();
  // P0, lines 5092-5100.
  ThesisVector p0;
  const double accel = 9.8 * 30.0 * std::pow(100.0, -3.0);
  const double drift = 30.0 * (kPi / 180.0) / 3600.0;
  p0 << 0.2, 0.2, 0.2, 1.0 * kPi / 180.0, 1.0 * kPi / 180.0, 2.0 * kPi / 180.0, accel, accel, accel,
      drift, drift, drift;
  p_minus_ = p0.cwiseAbs2().asDiagonal();
  x_prior_ = p0;  // line 5131: x = sqrt(diag P)
  x_est_ = x_prior_;
}

Eigen::Matrix<double, 12, 12> ThesisReplica::system_matrix(const Eigen::Matrix3d& r_b_l,
                                                           const Eigen::Vector3d& f_b) const {
  const double lat = config_.latitude_rad;
  const double we = kEarthRate_radps;
  const Eigen::Matrix3d om_hat =
      listing_skew(2.0 * we * std::cos(lat), 0.0, -2.0 * we * std::sin(lat));
  const Eigen::Matrix3d om = listing_skew(we * std::cos(lat), 0.0, -we * std::sin(lat));
  const Eigen::Vector3d f_llf = r_b_l * f_b;  // line 5347
  const double fd = -f_llf(2), fe = f_llf(0), fn = f_llf(1);
  Eigen::Matrix3d fo;
  fo << 0.0, -fd, fe, fd, 0.0, -fn, -fe, fn, 0.0;  // line 5355
  Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Zero();
  a.block<3, 3>(0, 0) = om_hat;
  a.block<3, 3>(0, 3) = fo;
  a.block<3, 3>(0, 6) = r_b_l;
  a.block<3, 3>(3, 3) = om;
  a.block<3, 3>(3, 9) = r_b_l;
  // oo(1,7..3,9) = -1/30, oo(4,10..6,12) = -1/15 (lines 4950-4955), rows 7-12 of A.
  for (int i = 0; i < 3; ++i) {
    a(6 + i, 6 + i) = -1.0 / 30.0;
    a(9 + i, 9 + i) = -1.0 / 15.0;
  }
  return a;
}

ThesisMatrix ThesisReplica::transition_taylor(const ThesisMatrix& a_dt) {
  ThesisMatrix phi = ThesisMatrix::Identity();
  ThesisMatrix term = ThesisMatrix::Identity();
  for (int n = 1; n <= 4; ++n) {
    term = (term * a_dt / static_cast<double>(n)).eval();
    phi += term;
  }
  return phi;
}

void ThesisReplica::step(const Eigen::Vector3d& accel_g, double table_angle_rad) {
  const double fs = config_.sample_rate_hz;
  const double dt = 1.0 / fs;
  // Attitude as the listing's mechanization has it: turned by theta / fs.
  const Eigen::Matrix3d r_b_l =
      r_b_l0_ *
      Eigen::AngleAxisd(table_angle_rad / fs, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d f_b =
      ((accel_g / fs + config_.accel_bias_g).array() * (1.0 + config_.accel_scale_ratio.array()))
          .matrix();
  const ThesisMatrix phi = transition_taylor(system_matrix(r_b_l, f_b) * dt);

  Eigen::Matrix<double, 3, 12> h = Eigen::Matrix<double, 3, 12>::Zero();
  h.block<3, 3>(0, 0).setIdentity();
  // Loop index as the listing's: nav_increment from Coarse_Align_Start; the "outage" branch
  // holds for Outage_Start < k < Outage_Stop, i.e. iterations 1 .. outage_s*fs - 1.
  const long n_out = std::lround(config_.outage_s * fs);
  const bool outage = k_ > 0 && k_ < n_out;
  const double r = outage ? 1e20 : 0.288;
  const Eigen::Matrix3d s = h * p_minus_ * h.transpose() + r * Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 12, 3> k = p_minus_ * h.transpose() * s.inverse();
  if (!outage) {
    for (int i = 0; i < 3; ++i) z_k_(i) = u01_(rng_) * 0.0001;
  }
  x_est_ = x_prior_ + k * (z_k_ - h * x_prior_);
  ThesisMatrix p_plus = (ThesisMatrix::Identity() - k * h) * p_minus_;
  p_plus = (0.5 * (p_plus + p_plus.transpose())).eval();
  p_minus_ = phi * p_plus * phi.transpose() + qd_;
  x_prior_ = phi * x_est_;
  ++k_;
}

double ThesisReplica::azimuth_state_deg() const {
  return x_est_(5) * 180.0 / kPi;
}

}  // namespace ridanet::nav
