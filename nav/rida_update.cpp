#include "nav/rida_update.hpp"

#include "nav/attitude.hpp"

namespace ridanet::nav {
namespace {

Eigen::Quaterniond housing_from(const Eigen::Quaterniond& q_nb, double theta) {
  return (q_nb * Eigen::Quaterniond(Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitZ())))
      .normalized();
}

}  // namespace

void EncoderReference::establish(ErrorStateFilter& filter, const Eigen::Quaterniond& q_nb_est,
                                 double encoder_angle_rad, double encoder_sigma_rad) {
  q_ref_nh_ = housing_from(q_nb_est, encoder_angle_rad);
  axes_ned_ = q_ref_nh_.toRotationMatrix();
  StateMatrix& p = filter.mutable_p();
  // (t_x, t_y, s) = B^T eps: copy the attitude rows/columns projected on the axes.
  const Eigen::Matrix<double, 3, kStateCount> rows =
      axes_ned_.transpose() * p.block<3, kStateCount>(kAttitude, 0);
  const Eigen::Matrix3d block =
      axes_ned_.transpose() * p.block<3, 3>(kAttitude, kAttitude) * axes_ned_;
  const int index[3] = {kReferenceTilt, kReferenceTilt + 1, kSpinReference};
  // Untracked, the tilt rows stay 0 (inert) and only s is tied.
  const int first = track_tilt_ ? 0 : 2;
  for (int a = 0; a < 3; ++a) {
    p.row(index[a]).setZero();
    p.col(index[a]).setZero();
  }
  for (int a = first; a < 3; ++a) {
    p.row(index[a]) = rows.row(a);
    p.col(index[a]) = rows.row(a).transpose();
  }
  // The block among the three last: the rows above hold stale reference columns there.
  for (int a = first; a < 3; ++a) {
    for (int b = first; b < 3; ++b) p(index[a], index[b]) = block(a, b);
  }
  p(kSpinReference, kSpinReference) += encoder_sigma_rad * encoder_sigma_rad;
  established_ = true;
}

double EncoderReference::residual_rad(const Eigen::Quaterniond& q_nb_est,
                                      double encoder_angle_rad) const {
  const Eigen::Quaterniond q_nh = housing_from(q_nb_est, encoder_angle_rad);
  const Eigen::Vector3d rv = rotvec_from_quat(q_nh * q_ref_nh_.conjugate());
  return spin_axis_ned().dot(rv);
}

Eigen::Matrix<double, 1, kStateCount> EncoderReference::jacobian() const {
  Eigen::Matrix<double, 1, kStateCount> h = Eigen::Matrix<double, 1, kStateCount>::Zero();
  h.block<1, 3>(0, kAttitude) = spin_axis_ned().transpose();
  h(0, kSpinReference) = -1.0;
  return h;
}

UpdateResult EncoderReference::update(ErrorStateFilter& filter, const Eigen::Quaterniond& q_nb_est,
                                      double encoder_angle_rad, double encoder_sigma_rad,
                                      double gate_nis) const {
  if (!established_) return {};
  Eigen::Matrix<double, 1, 1> y;
  y(0) = residual_rad(q_nb_est, encoder_angle_rad);
  Eigen::Matrix<double, 1, 1> r;
  r(0, 0) = encoder_sigma_rad * encoder_sigma_rad;
  return filter.update<1>(y, jacobian(), r, gate_nis);
}

void EncoderReference::correct(const Eigen::Vector2d& tilt_est_rad, double s_est_rad) {
  // C_ref = Exp(e_ref) C_nh_true, e_ref = B (t, s)  ->  C_ref <- Exp(-B (t, s)) C_ref.
  const Eigen::Vector3d e =
      axes_ned_ * Eigen::Vector3d(tilt_est_rad.x(), tilt_est_rad.y(), s_est_rad);
  q_ref_nh_ = (quat_from_rotvec(-e) * q_ref_nh_).normalized();
}

}  // namespace ridanet::nav
