// R-IDA encoder-referenced update. The optical encoder on the stepper shaft measures the angle
// theta of the capsule (sensor frame b) relative to the motor housing h about the spin axis,
// body z: C_nb = C_nh Rz(theta). With the housing at rest, the housing attitude the INS implies,
// C_nh_est(t) = C_nb_est(t) Rz(theta(t))^T, must stay where it was when the reference was set;
// any change about the spin axis is accumulated spin-axis gyro error.
//
// The reference C_ref is the estimate's housing attitude at establishment, so its error e_ref
// (C_ref = Exp(e_ref) C_nh_true) is the attitude error of that instant: a heading part and the
// levelling's tilt. It is held in the axes B = [a_x a_y u] of the reference housing at
// establishment (fixed): s = u . e_ref (kSpinReference) and, when the tilt is tracked,
// t = (a_x, a_y) . e_ref (kReferenceTilt). The residual is projected on that fixed u:
//   y = u . rotvec(C_nh_est(t) C_ref^T) = u . eps(t) - s + v,   v: encoder quantisation,
// (u . B (t, s) = s: the tilt does not enter y to first order). Because eps grows by the
// integral of (z bias + z scale error * rate), the update observes the spin-axis gyro's bias
// and scale factor -- the errors rotation about that axis cannot modulate. Counts are
// cumulative, so after a reference outage the first update recovers what the spin-axis gyro
// got wrong in between.
//
// Tracking the tilt (optional, off by default): the second-order term of the residual,
// -(1/2) u . (eps x e_ref), puts the body's rotating tilt error (an x/y gyro bias under spin,
// |b| / w) into y with a lever of minus half the reference's tilt, so the true lever is half
// the u tilt H = u claims. With the tilt as two states, tied to the body's at establishment,
// the ZUPTs that level the spinning body level the reference too (the correction turns C_ref;
// u stays), what is left of e_ref is a small remainder, and H = u is then right. It is off by
// default because the Monte Carlo's truncating encoder under a constant spin has no error
// power at the spin frequency: with the right lever the levelling group comes out
// under-confident (docs/nav-results.md, branch reftilt).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/encoder_model.hpp"
#include "nav/error_state_filter.hpp"

namespace ridanet::nav {

class EncoderReference {
 public:
  // track_tilt: carry the reference's tilt error as the kReferenceTilt states (see above).
  explicit EncoderReference(bool track_tilt = false) : track_tilt_(track_tilt) {}
  bool established() const { return established_; }
  bool tracks_tilt() const { return track_tilt_; }
  // Sets the housing reference from the current estimate and encoder angle, and ties the
  // reference-error states to the attitude error in P ((t, s) = B^T eps at this instant, plus
  // the encoder's own reading error on s; t only when the tilt is tracked, else it stays 0).
  void establish(ErrorStateFilter& filter, const Eigen::Quaterniond& q_nb_est,
                 double encoder_angle_rad, double encoder_sigma_rad);
  // The update at the current estimate and encoder angle.
  UpdateResult update(ErrorStateFilter& filter, const Eigen::Quaterniond& q_nb_est,
                      double encoder_angle_rad, double encoder_sigma_rad, double gate_nis) const;
  // The axis the reference error s is taken about: the reference housing's z axis in n at
  // establishment. It is fixed, so s is a constant; the current estimate's spin axis would turn
  // with every tilt correction and, at an inclined stop, mix the reference's heading error into
  // s (docs/nav-results.md, navcons pass).
  Eigen::Vector3d spin_axis_ned() const { return axes_ned_.col(2); }
  // B = [a_x a_y u]: the reference housing's axes in n at establishment, the axes the reference
  // error's components (kReferenceTilt x, y; kSpinReference) are taken along.
  const Eigen::Matrix3d& reference_axes_ned() const { return axes_ned_; }
  // Feeds the estimated reference error back (tilt and s -> 0).
  void correct(const Eigen::Vector2d& tilt_est_rad, double s_est_rad);
  // Turns the reference about the spin axis alone (s -> 0).
  void correct(double s_est_rad) { correct(Eigen::Vector2d::Zero(), s_est_rad); }
  // Innovation alone (for diagnostics and tests): u . rotvec(C_nh_est C_ref^T).
  double residual_rad(const Eigen::Quaterniond& q_nb_est, double encoder_angle_rad) const;
  // The residual's Jacobian at the estimate (the H row update() uses): u on the attitude, -1 on
  // s, 0 on the tilt (u is orthogonal to a_x, a_y).
  Eigen::Matrix<double, 1, kStateCount> jacobian() const;
  // The housing attitude held as the reference (for evaluation against truth).
  const Eigen::Quaterniond& reference_q_nh() const { return q_ref_nh_; }

 private:
  bool track_tilt_ = false;
  bool established_ = false;
  Eigen::Quaterniond q_ref_nh_ = Eigen::Quaterniond::Identity();
  Eigen::Matrix3d axes_ned_ = Eigen::Matrix3d::Identity();
};

}  // namespace ridanet::nav
