// Encoder-referenced R-IDA update: the innovation must equal the spin-axis component of the
// attitude error (closed form u . eps for a small rotation eps of the estimate), for any table
// angle and a tilted housing; and the update must pull that component back.
#include <gtest/gtest.h>

#include <cmath>

#include "nav/attitude.hpp"
#include "nav/rida_update.hpp"

using namespace ridanet::nav;

namespace {
Eigen::Quaterniond capsule(const Eigen::Quaterniond& q_nh, double theta) {
  return q_nh * Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
}
}  // namespace

TEST(RidaUpdate, InnovationIsSpinAxisComponentOfAttitudeError) {
  const Eigen::Quaterniond q_nh = quat_from_euler({5.0 * kDegToRad, -3.0 * kDegToRad, 1.2});
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  EncoderReference ref;
  ref.establish(f, capsule(q_nh, 0.3), 0.3, 1e-4);
  const Eigen::Vector3d u = q_nh.toRotationMatrix().col(2);
  for (const double theta : {0.3, 2.0, 17.5, -40.0}) {
    const Eigen::Vector3d eps(2e-4, -1e-4, 3e-4);
    const Eigen::Quaterniond q_est = quat_from_rotvec(eps) * capsule(q_nh, theta);
    // Second-order terms are O(|eps|^2) = 1e-7 rad.
    EXPECT_NEAR(ref.residual_rad(q_est, theta), u.dot(eps), 2e-7) << theta;
    EXPECT_NEAR(ref.residual_rad(capsule(q_nh, theta), theta), 0.0, 1e-12) << theta;
  }
}

TEST(RidaUpdate, ReferenceCovarianceIsTiedToTheAttitude) {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  EncoderReference ref;
  const double s_enc = 1e-4;
  ref.establish(f, Eigen::Quaterniond::Identity(), 0.0, s_enc);
  // Level: u = down, s = eps_D at this instant; P(s, s) = P(eps_D) + s_enc^2.
  const double pd = f.p()(kAttitude + 2, kAttitude + 2);
  EXPECT_NEAR(f.p()(kSpinReference, kSpinReference), pd + s_enc * s_enc, 1e-18);
  EXPECT_NEAR(f.p()(kSpinReference, kAttitude + 2), pd, 1e-18);
  // Right after establishing, eps_D - s is known to the encoder's own error only.
  Eigen::Matrix<double, 1, kStateCount> h = Eigen::Matrix<double, 1, kStateCount>::Zero();
  h(0, kAttitude + 2) = 1.0;
  h(0, kSpinReference) = -1.0;
  EXPECT_NEAR((h * f.p() * h.transpose())(0, 0), s_enc * s_enc, 1e-18);
}

TEST(RidaUpdate, UpdateCorrectsSpinAxisErrorGrowth) {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  EncoderReference ref;
  ref.establish(f, Eigen::Quaterniond::Identity(), 0.0, 1e-4);
  // Let the azimuth error grow by 0.5 deg with uncertainty to match (as a z bias would).
  const double growth = 0.5 * kDegToRad;
  f.add_process_noise(kAttitude + 2, growth * growth);
  const Eigen::Quaterniond q_est = quat_from_rotvec(Eigen::Vector3d(0, 0, growth));
  const UpdateResult u = ref.update(f, q_est, 0.0, 1e-4, 0.0);
  ASSERT_TRUE(u.accepted);
  // The filter attributes the growth to eps_D - s: the estimate of eps_D - s is ~ growth.
  EXPECT_NEAR(f.x()(kAttitude + 2) - f.x()(kSpinReference), growth, 1e-3 * growth);
}

namespace {
// The residual when the body's estimate is off by eps and the reference by e_ref (both n-frame
// rotation vectors, estimate = Exp(error) truth), for a true housing q_nh at encoder angle theta.
double residual_with_errors(const Eigen::Quaterniond& q_nh, double theta,
                            const Eigen::Vector3d& eps, const Eigen::Vector3d& e_ref,
                            const Eigen::Vector3d& u_ref_axis) {
  // The reference as establish() would have set it from an estimate off by e_ref.
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  EncoderReference ref;
  ref.establish(f, quat_from_rotvec(e_ref) * capsule(q_nh, 0.0), 0.0, 1e-4);
  const Eigen::Quaterniond q_est = quat_from_rotvec(eps) * capsule(q_nh, theta);
  EXPECT_LT((ref.spin_axis_ned() - u_ref_axis).norm(), 1e-12);
  return ref.residual_rad(q_est, theta);
}
}  // namespace

// The second-order lever the reference's tilt puts on the body's tilt error (why the tilt can
// be a state, nav/rida_update.hpp). With the reference off by e_ref, the residual's derivative
// with respect to the body's attitude error is u^T J_l^-1(r) J_l(eps) at r = rotvec(Exp(eps)
// Exp(-e_ref)), i.e. u - (1/2) e_ref x u to first order (J_l: the left Jacobian of SO(3); Sola,
// Deray & Atchuthan, "A micro Lie theory for state estimation in robotics", 2018, eq. 144-146)
// -- not the u that H claims. Central differences against that closed form.
TEST(RidaUpdate, ResidualLeverOnTheBodyTiltIsHalfTheReferenceTilt) {
  const Eigen::Quaterniond q_nh = quat_from_euler({0.0, 0.0, 70.0 * kDegToRad});  // level housing
  const Eigen::Vector3d e_ref(16e-3, -4e-3, 35e-3);  // a levelling tilt of 16 mg, a 2 deg heading
  const Eigen::Vector3d u =
      quat_from_rotvec(e_ref).toRotationMatrix() * q_nh.toRotationMatrix().col(2);
  const double theta = 2.7;
  const double d = 1e-6;
  Eigen::Vector3d grad;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d step = Eigen::Vector3d::Unit(k) * d;
    grad(k) = (residual_with_errors(q_nh, theta, step, e_ref, u) -
               residual_with_errors(q_nh, theta, -step, e_ref, u)) /
              (2.0 * d);
  }
  const Eigen::Vector3d expected = u - 0.5 * e_ref.cross(u);
  // The horizontal lever: half of u's tilt (16.5 mrad), to the next term of J_l^-1,
  // |e_ref|^2 / 12 ~ 1e-4.
  EXPECT_NEAR(grad.x(), expected.x(), 1e-4);
  EXPECT_NEAR(grad.y(), expected.y(), 1e-4);
  EXPECT_NEAR(grad.z(), expected.z(), 1e-4);
  EXPECT_GT(std::abs(grad.y() - u.y()), 5e-3);  // H = u would be off by half the tilt
  // With the reference's error gone (the tilt tracked and fed back), u is the lever.
  Eigen::Vector3d grad0;
  const Eigen::Vector3d u0 = q_nh.toRotationMatrix().col(2);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d step = Eigen::Vector3d::Unit(k) * d;
    grad0(k) = (residual_with_errors(q_nh, theta, step, Eigen::Vector3d::Zero(), u0) -
                residual_with_errors(q_nh, theta, -step, Eigen::Vector3d::Zero(), u0)) /
               (2.0 * d);
  }
  EXPECT_NEAR((grad0 - u0).norm(), 0.0, 1e-8);
}

// The update's H row against central differences of the residual in every error state it can
// depend on: the body's attitude error and the reference's three components (t_x, t_y, s) in
// the axes it was established in; the reference's tilt must not enter to first order.
TEST(RidaUpdate, JacobianMatchesFiniteDifferencesInBodyAndReferenceErrors) {
  const Eigen::Quaterniond q_nh = quat_from_euler({5.0 * kDegToRad, -3.0 * kDegToRad, 1.2});
  const double theta = -4.1;
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  EncoderReference ref(true);
  ref.establish(f, capsule(q_nh, 0.0), 0.0, 1e-4);
  const Eigen::Matrix3d b = ref.reference_axes_ned();
  const Eigen::Matrix<double, 1, kStateCount> h = ref.jacobian();
  auto y = [&](const Eigen::Vector3d& eps, const Eigen::Vector3d& x_ref) {
    // Truth: the housing q_nh. The reference is off by B x_ref: feed back -x_ref to make it so.
    EncoderReference r = ref;
    r.correct(Eigen::Vector2d(-x_ref.x(), -x_ref.y()), -x_ref.z());
    return r.residual_rad(quat_from_rotvec(eps) * capsule(q_nh, theta), theta);
  };
  const double d = 1e-6;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d step = Eigen::Vector3d::Unit(k) * d;
    const double de =
        (y(step, Eigen::Vector3d::Zero()) - y(-step, Eigen::Vector3d::Zero())) / (2 * d);
    const double dr =
        (y(Eigen::Vector3d::Zero(), step) - y(Eigen::Vector3d::Zero(), -step)) / (2 * d);
    EXPECT_NEAR(de, h(0, kAttitude + k), 1e-8) << k;
    const int ref_index[3] = {kReferenceTilt, kReferenceTilt + 1, kSpinReference};
    EXPECT_NEAR(dr, h(0, ref_index[k]), 1e-8) << k;
  }
  EXPECT_NEAR(h(0, kSpinReference), -1.0, 1e-15);
  EXPECT_NEAR((b.transpose() * b - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

// Tracked, the reference's tilt starts as the attitude's tilt at establishment (B^T P_att B);
// so an update that pins the body's tilt at that instant moves the reference's estimate with
// it, and the feedback levels the reference. Untracked, those states stay inert (zero).
TEST(RidaUpdate, TrackedTiltIsTiedToTheAttitudeAndLevelsTheReference) {
  const Eigen::Quaterniond q_nb = quat_from_euler({0.4 * kDegToRad, -0.7 * kDegToRad, 1.2});
  const double s_enc = 1e-4;
  for (const bool track : {false, true}) {
    ErrorStateFilter f(InitialSigma{}, FilterNoise{});
    EncoderReference ref(track);
    ref.establish(f, q_nb, 0.0, s_enc);
    const Eigen::Matrix3d b = ref.reference_axes_ned();
    const Eigen::Matrix3d p_att = f.p().block<3, 3>(kAttitude, kAttitude);
    const Eigen::Matrix3d b_p_b = b.transpose() * p_att * b;
    if (!track) {
      EXPECT_EQ(f.p()(kReferenceTilt, kReferenceTilt), 0.0);
      EXPECT_EQ(f.p()(kReferenceTilt + 1, kAttitude), 0.0);
      continue;
    }
    EXPECT_NEAR(f.p()(kReferenceTilt, kReferenceTilt), b_p_b(0, 0), 1e-18);
    EXPECT_NEAR(f.p()(kReferenceTilt, kReferenceTilt + 1), b_p_b(0, 1), 1e-18);
    EXPECT_NEAR(f.p()(kReferenceTilt + 1, kSpinReference), b_p_b(1, 2), 1e-18);
    EXPECT_NEAR(f.p()(kSpinReference, kSpinReference), b_p_b(2, 2) + s_enc * s_enc, 1e-18);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f.p()(kReferenceTilt, kAttitude + k), (b.col(0).transpose() * p_att)(k), 1e-18);
    }
    // A noise-free observation of the body's north/east tilt error at this instant.
    Eigen::Matrix<double, 2, kStateCount> h = Eigen::Matrix<double, 2, kStateCount>::Zero();
    h(0, kAttitude) = 1.0;
    h(1, kAttitude + 1) = 1.0;
    const Eigen::Vector2d tilt(3e-3, -2e-3);
    ASSERT_TRUE(f.update<2>(tilt, h, Eigen::Matrix2d::Identity() * 1e-16, 0.0).accepted);
    // B (t, s) = eps in the horizontal: the reference's tilt estimate is the body's.
    const Eigen::Vector3d e_ref =
        b *
        Eigen::Vector3d(f.x()(kReferenceTilt), f.x()(kReferenceTilt + 1), f.x()(kSpinReference));
    EXPECT_NEAR(e_ref.x(), tilt.x(), 1e-9);
    EXPECT_NEAR(e_ref.y(), tilt.y(), 1e-9);
    const Eigen::Vector3d z_before = ref.reference_q_nh().toRotationMatrix().col(2);
    ref.correct(f.x().segment<2>(kReferenceTilt), f.x()(kSpinReference));
    const Eigen::Vector3d z_after = ref.reference_q_nh().toRotationMatrix().col(2);
    EXPECT_NEAR((z_after - quat_from_rotvec(-e_ref).toRotationMatrix() * z_before).norm(), 0.0,
                1e-12);
    EXPECT_GT((z_after - z_before).norm(), 3e-3);
    EXPECT_LT((ref.spin_axis_ned() - z_before).norm(), 1e-15);  // s's axis stays fixed
  }
}
