// The error budget of the coarse alignment (nav/coarse_alignment.hpp), as a covariance of the
// attitude error eps (C_nb_est = (I + [eps x]) C_nb_true) and its correlation with the
// accelerometer-bias state.
//
// The aligned attitude is a function of the window's mean specific force f, mean magnetometer
// reading m and the declination D: C_nb_est = A(f, m, D) (levelling, then the tilt-compensated
// magnetic heading). Each input is off by what the error model says, so to first order
//   eps = J_f (db_a + n_a) + J_m dm + J_D dD,        J_* = d rotvec(A(.) A^T) / d(.)
// with db_a the accelerometer bias (the filter's state: the tilt -- and through the heading,
// the azimuth -- are correlated with it), n_a the window's accelerometer noise, dm the
// magnetometer's errors and dD the reference declination's. The Jacobians are taken by central
// differences of coarse_align's own functions at the measured point, so the budget follows the
// algorithm that made the estimate.
//
// Why the heading row matters: a levelling tilt error turns the plane the field is projected
// into, and the magnetic heading moves by tan(I) (eps_N cos D + eps_E sin D) (I the dip; the
// survey's measurement equation, nav/magnetic_survey.hpp): 3.3x the tilt error at the thesis
// lab (I = 73 deg). A Memsense's 30 mg bias levels to 1.7 deg of tilt and so to up to 5.6 deg of
// heading error, fully correlated with the bias -- not the independent 2 deg the filter was
// started with. With the correlation in P, a stop that observes the tilt and bias (R-IDA)
// corrects the heading as well.
//
// Magnetometer error sources, 1 sigma (static: nothing cancels as under rotation), those of the
// ISCWSA MWD model for a calibrated tool (SurveySensorSigma: bias 70 nT per axis, scale 0.0016
// per axis, axial drill-string interference 220 nT along body z; Williamson, SPE 67616, Table 2)
// plus the sensor noise averaged over the window; the declination's from the reference model
// (nav/magnetic_reference.hpp: WMM or IFR).
#pragma once

#include <array>
#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "nav/error_state_filter.hpp"
#include "nav/magnetic_survey.hpp"

namespace ridanet::nav {

struct AlignmentErrorSources {
  double accel_noise_mps2 = 0.0;         // 1 sigma per axis of the window's mean specific force
  SurveySensorSigma magnetometer;        // bias, scale, axial; noise_ut per sample
  std::size_t magnetometer_samples = 1;  // point readings averaged in the window
  double declination_sigma_rad = 0.0;
  // The azimuth was given, not taken from the magnetometer: its own 1 sigma (independent).
  std::optional<double> given_azimuth_sigma_rad;
  // Add the levelling map's second-order term (d2_accel); heading_second_order false: only its
  // tilt block (the heading's is taken out of the error by re-levelling, OnlineNavigator).
  bool second_order = true;
  bool heading_second_order = true;
};

struct AlignmentJacobians {
  Eigen::Matrix3d d_accel;  // d eps / d f (per m/s^2, body)
  Eigen::Matrix3d d_mag;    // d eps / d m (per uT, body); zero with a given azimuth
  Eigen::Vector3d d_declination = Eigen::Vector3d::Zero();    // d eps / d D; zero when given
  Eigen::Vector3d d_given_azimuth = Eigen::Vector3d::Zero();  // d eps / d psi when given
  // d^2 eps_i / d f^2 (per (m/s^2)^2): the curvature of the map, whose second-order term the
  // linear correlation cannot remove (the heading's tan(dip) amplification makes it matter).
  std::array<Eigen::Matrix3d, 3> d2_accel{};
};

// Jacobians of coarse_align's attitude at (f, m, D); with azimuth_override the heading is that
// value and does not depend on m or D.
AlignmentJacobians alignment_jacobians(const Eigen::Vector3d& mean_accel_mps2,
                                       const Eigen::Vector3d& mean_mag_ut, double declination_rad,
                                       std::optional<double> azimuth_override_rad);

struct AlignmentCovariance {
  Eigen::Matrix3d attitude = Eigen::Matrix3d::Zero();             // P of eps (N, E, D)
  Eigen::Matrix3d attitude_accel_bias = Eigen::Matrix3d::Zero();  // cov(eps, db_a)
  Eigen::Matrix3d second_order = Eigen::Matrix3d::Zero();  // the curvature's share (in attitude)
};

// p_accel_bias: the accelerometer-bias prior (the filter's block).
AlignmentCovariance alignment_covariance(const AlignmentJacobians& j,
                                         const Eigen::Vector3d& mean_mag_ut,
                                         const Eigen::Matrix3d& p_accel_bias,
                                         const AlignmentErrorSources& sources);

// Puts the budget into the filter: the attitude block, its cross-covariance with the
// accelerometer bias, and no correlation of the attitude with any other state.
void set_alignment_covariance(ErrorStateFilter& filter, const AlignmentCovariance& c);

}  // namespace ridanet::nav
