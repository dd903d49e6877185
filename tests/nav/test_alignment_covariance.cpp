// The coarse alignment's error budget: its numerical Jacobians against two closed forms derived
// independently of it -- the levelling tilt (eps_N = -(C db)_E / g, eps_E = (C db)_N / g,
// nav/stop_linearization.hpp) and the magnetic heading's tilt sensitivity tan(I) (eps_N cos D +
// eps_E sin D) (the survey measurement equation, nav/magnetic_survey.hpp).
#include "nav/alignment_covariance.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "nav/hole_direction.hpp"
#include "nav/magnetometer_model.hpp"

namespace ridanet::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(AlignmentCovariance, JacobiansMatchTheLevellingAndMagneticHeadingClosedForms) {
  const double g = 9.81, decl = 14.7666 * kDeg, dip = 73.0 * kDeg;
  const Eigen::Matrix3d c = dcm_nb_from_inclination_azimuth_toolface(30 * kDeg, 70 * kDeg, 0.4);
  const Eigen::Vector3d f = c.transpose() * Eigen::Vector3d(0, 0, -g);
  const Eigen::Vector3d m = c.transpose() * field_ned_from_declination_inclination(56.0, decl, dip);
  const AlignmentJacobians j = alignment_jacobians(f, m, decl, std::nullopt);
  Eigen::Matrix<double, 2, 3> tilt;
  tilt.row(0) = -c.row(1) / g;
  tilt.row(1) = c.row(0) / g;
  EXPECT_LT((j.d_accel.topRows<2>() - tilt).norm(), 1e-6 * tilt.norm());
  const Eigen::RowVector3d heading =
      std::tan(dip) * (std::cos(decl) * tilt.row(0) + std::sin(decl) * tilt.row(1));
  EXPECT_LT((j.d_accel.row(2) - heading).norm(), 1e-5 * heading.norm());
  // The declination turns the heading one for one; the field's own direction in the body only
  // through the heading (a 1 uT error along the field changes nothing).
  EXPECT_NEAR(j.d_declination(2), 1.0, 1e-6);
  EXPECT_LT((j.d_mag * m.normalized()).norm(), 1e-9);
  // A given azimuth: eps is the yaw turn about the vertical.
  const AlignmentJacobians jg = alignment_jacobians(f, m, decl, 1.2);
  EXPECT_LT((jg.d_given_azimuth - Eigen::Vector3d::UnitZ()).norm(), 1e-6);
  EXPECT_EQ(jg.d_mag.norm(), 0.0);
}

TEST(AlignmentCovariance, BudgetIsTheSumOfItsSources) {
  const double g = 9.81, decl = 14.7666 * kDeg, dip = 73.0 * kDeg;
  const Eigen::Matrix3d c = dcm_nb_from_inclination_azimuth_toolface(30 * kDeg, 70 * kDeg, 0.4);
  const Eigen::Vector3d f = c.transpose() * Eigen::Vector3d(0, 0, -g);
  const Eigen::Vector3d m = c.transpose() * field_ned_from_declination_inclination(56.0, decl, dip);
  const AlignmentJacobians j = alignment_jacobians(f, m, decl, std::nullopt);
  const Eigen::Matrix3d p_ba = Eigen::Matrix3d::Identity() * std::pow(0.16, 2);
  AlignmentErrorSources only_decl;
  only_decl.second_order = false;
  only_decl.magnetometer = {0.0, 0.0, 0.0, 0.0};
  only_decl.declination_sigma_rad = 0.4 * kDeg;
  const AlignmentCovariance a = alignment_covariance(j, m, Eigen::Matrix3d::Zero(), only_decl);
  EXPECT_NEAR(std::sqrt(a.attitude(2, 2)), 0.4 * kDeg, 1e-9);
  EXPECT_LT(a.attitude.block(0, 0, 2, 2).norm(), 1e-15);
  AlignmentErrorSources only_bias = only_decl;
  only_bias.declination_sigma_rad = 0.0;
  const AlignmentCovariance b = alignment_covariance(j, m, p_ba, only_bias);
  EXPECT_LT((b.attitude - j.d_accel * p_ba * j.d_accel.transpose()).norm(), 1e-15);
  EXPECT_LT((b.attitude_accel_bias - j.d_accel * p_ba).norm(), 1e-15);
  // 16 mg levels to ~0.9 deg of tilt and, at 73 deg dip, ~3 deg of heading.
  EXPECT_NEAR(std::sqrt(b.attitude(2, 2)) / kDeg, 3.0, 0.5);
}

}  // namespace
}  // namespace ridanet::nav
