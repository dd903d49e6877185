#include "nav/alignment_covariance.hpp"

#include <cmath>

#include "nav/attitude.hpp"
#include "nav/coarse_alignment.hpp"
#include "nav/state_index.hpp"

namespace ridanet::nav {

namespace {

Eigen::Matrix3d aligned_dcm(const Eigen::Vector3d& f, const Eigen::Vector3d& m, double d,
                            std::optional<double> azimuth) {
  EulerAngles e = level_from_accel(f);
  e.azimuth_rad = azimuth ? *azimuth : azimuth_from_mag(m, e.roll_rad, e.pitch_rad, d);
  return quat_from_euler(e).toRotationMatrix();
}

// eps of C_plus against C_minus over 2h: C_plus C_minus^T = I + [2h J x] to first order.
Eigen::Vector3d central(const Eigen::Matrix3d& c_plus, const Eigen::Matrix3d& c_minus, double h) {
  const Eigen::Quaterniond q(c_plus * c_minus.transpose());
  return rotvec_from_quat(q.normalized()) / (2.0 * h);
}

}  // namespace

AlignmentJacobians alignment_jacobians(const Eigen::Vector3d& f, const Eigen::Vector3d& m, double d,
                                       std::optional<double> azimuth) {
  AlignmentJacobians j;
  // Steps small against the inputs (1e-6 relative: the rotation is smooth, the central
  // difference's error is O(h^2)), large against rounding.
  const double hf = 1e-6 * f.norm(), hm = 1e-6 * std::max(m.norm(), 1.0), hd = 1e-7;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d df = Eigen::Vector3d::Unit(k) * hf;
    j.d_accel.col(k) =
        central(aligned_dcm(f + df, m, d, azimuth), aligned_dcm(f - df, m, d, azimuth), hf);
    const Eigen::Vector3d dm = Eigen::Vector3d::Unit(k) * hm;
    j.d_mag.col(k) = azimuth ? Eigen::Vector3d::Zero()
                             : central(aligned_dcm(f, m + dm, d, azimuth),
                                       aligned_dcm(f, m - dm, d, azimuth), hm);
  }
  // Hessian by second differences of eps(f) = rotvec(A(f) A(f0)^T), step 1e-3 |f| (1 mg).
  const Eigen::Matrix3d c0 = aligned_dcm(f, m, d, azimuth);
  auto eps_at = [&](const Eigen::Vector3d& df) {
    return rotvec_from_quat(
        Eigen::Quaterniond(aligned_dcm(f + df, m, d, azimuth) * c0.transpose()).normalized());
  };
  const double h2 = 1e-3 * f.norm();
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      const Eigen::Vector3d ea = Eigen::Vector3d::Unit(a) * h2, eb = Eigen::Vector3d::Unit(b) * h2;
      const Eigen::Vector3d v =
          (eps_at(ea + eb) - eps_at(ea - eb) - eps_at(eb - ea) + eps_at(-ea - eb)) /
          (4.0 * h2 * h2);
      for (int i = 0; i < 3; ++i) j.d2_accel[i](a, b) = j.d2_accel[i](b, a) = v(i);
    }
  }
  if (azimuth) {
    j.d_given_azimuth =
        central(aligned_dcm(f, m, d, *azimuth + hd), aligned_dcm(f, m, d, *azimuth - hd), hd);
  } else {
    j.d_declination =
        central(aligned_dcm(f, m, d + hd, azimuth), aligned_dcm(f, m, d - hd, azimuth), hd);
  }
  return j;
}

AlignmentCovariance alignment_covariance(const AlignmentJacobians& j, const Eigen::Vector3d& m,
                                         const Eigen::Matrix3d& p_ba,
                                         const AlignmentErrorSources& s) {
  AlignmentCovariance c;
  const double na2 = s.accel_noise_mps2 * s.accel_noise_mps2;
  c.attitude = j.d_accel * (p_ba + na2 * Eigen::Matrix3d::Identity()) * j.d_accel.transpose();
  c.attitude_accel_bias = j.d_accel * p_ba;
  // Second-order term q_i = 1/2 d^T H_i d of a Gaussian d ~ N(0, P_f): mean 1/2 tr(H_i P_f),
  // covariance 1/2 tr(H_i P_f H_j P_f), uncorrelated with the linear term (odd moments). Its
  // mean is not known in sign to the filter's frame better than its size: both go into P.
  const Eigen::Matrix3d p_f = p_ba + na2 * Eigen::Matrix3d::Identity();
  Eigen::Vector3d q_mean;
  for (int a = 0; a < 3; ++a) q_mean(a) = 0.5 * (j.d2_accel[a] * p_f).trace();
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      c.second_order(a, b) =
          0.5 * (j.d2_accel[a] * p_f * j.d2_accel[b] * p_f).trace() + q_mean(a) * q_mean(b);
    }
  }
  if (s.second_order) {
    Eigen::Matrix3d add = c.second_order;
    if (!s.heading_second_order) {
      add.row(2).setZero();
      add.col(2).setZero();
    }
    c.attitude += add;
  }
  if (s.given_azimuth_sigma_rad) {
    const double sa = *s.given_azimuth_sigma_rad;
    c.attitude += j.d_given_azimuth * j.d_given_azimuth.transpose() * (sa * sa);
    return c;
  }
  // Magnetometer: independent per-axis bias, scale (times the axis' reading) and noise of the
  // window mean; the axial interference along body z adds to the z bias.
  const SurveySensorSigma& ms = s.magnetometer;
  const double n = static_cast<double>(std::max<std::size_t>(1, s.magnetometer_samples));
  Eigen::Matrix3d r_m = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    r_m(k, k) =
        ms.bias_ut * ms.bias_ut + ms.scale * ms.scale * m(k) * m(k) + ms.noise_ut * ms.noise_ut / n;
  }
  r_m(2, 2) += ms.axial_ut * ms.axial_ut;
  c.attitude += j.d_mag * r_m * j.d_mag.transpose();
  c.attitude += j.d_declination * j.d_declination.transpose() *
                (s.declination_sigma_rad * s.declination_sigma_rad);
  return c;
}

void set_alignment_covariance(ErrorStateFilter& filter, const AlignmentCovariance& c) {
  StateMatrix& p = filter.mutable_p();
  for (int k = 0; k < kStateCount; ++k) {
    for (int a = 0; a < 3; ++a) p(kAttitude + a, k) = p(k, kAttitude + a) = 0.0;
  }
  p.block<3, 3>(kAttitude, kAttitude) = 0.5 * (c.attitude + c.attitude.transpose());
  p.block<3, 3>(kAttitude, kAccelBias) = c.attitude_accel_bias;
  p.block<3, 3>(kAccelBias, kAttitude) = c.attitude_accel_bias.transpose();
}

}  // namespace ridanet::nav
