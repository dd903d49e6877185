// The thesis-metric replica (nav/thesis_replica.hpp) against a second, independent transcription
// of the App. C listing written here with dynamic Eigen matrices and Eigen's matrix exponential
// (what Matlab's expm computes), on the same inputs and the same rand stream.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "nav/thesis_replica.hpp"

using namespace ridanet::nav;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kLat = 51.0794278 * kPi / 180.0;

// App. C, transcribed again line by line (thesis text lines 4925-5400).
struct Listing {
  Eigen::MatrixXd P, Qd, H, R, Rpred, x_prior, x_est, z_k;
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> u{0.0, 1.0};
  long k = 0;
  explicit Listing(std::uint64_t seed) : rng(seed) {
    P = Eigen::MatrixXd::Zero(12, 12);
    for (int i = 0; i < 3; ++i) P(i, i) = 0.2 * 0.2;
    P(3, 3) = P(4, 4) = std::pow(1 * kPi / 180, 2);
    P(5, 5) = std::pow(2 * kPi / 180, 2);
    for (int i = 6; i < 9; ++i) P(i, i) = std::pow(9.8 * 30 * std::pow(100.0, -3), 2);
    for (int i = 9; i < 12; ++i) P(i, i) = std::pow(30 * (kPi / 180) * (1.0 / 3600), 2);
    Eigen::VectorXd w = Eigen::VectorXd::Zero(12);
    for (int i = 6; i < 9; ++i) w(i) = 0.65 * std::sqrt(2 * 0.2);
    w(9) = 0.0020 * std::sqrt(2.0 / 15);
    w(10) = 0.0019 * std::sqrt(2.0 / 15);
    w(11) = 0.0022 * std::sqrt(2.0 / 15);
    Qd = w * w.transpose();
    H = Eigen::MatrixXd::Zero(3, 12);
    H(0, 0) = H(1, 1) = H(2, 2) = 1;
    R = Eigen::MatrixXd::Identity(3, 3) * 0.288;
    Rpred = Eigen::MatrixXd::Identity(3, 3) * 1e20;
    x_prior = P.diagonal().cwiseSqrt();
    x_est = x_prior;
    z_k = Eigen::MatrixXd::Zero(3, 1);
  }
  void step(const Eigen::Matrix3d& Rbl, const Eigen::Vector3d& fb) {
    const double we = 7.292115e-5;
    Eigen::Matrix3d OMh, OM, Fo;
    const double a = 2 * we * std::cos(kLat), d = -2 * we * std::sin(kLat);
    OMh << 0, -d, 0, d, 0, -a, 0, a, 0;
    const double a1 = we * std::cos(kLat), d1 = -we * std::sin(kLat);
    OM << 0, -d1, 0, d1, 0, -a1, 0, a1, 0;
    const Eigen::Vector3d f = Rbl * fb;
    const double Fd = -f(2), Fe = f(0), Fn = f(1);
    Fo << 0, -Fd, Fe, Fd, 0, -Fn, -Fe, Fn, 0;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, 12);
    A.block(0, 0, 3, 3) = OMh;
    A.block(0, 3, 3, 3) = Fo;
    A.block(0, 6, 3, 3) = Rbl;
    A.block(3, 3, 3, 3) = OM;
    A.block(3, 9, 3, 3) = Rbl;
    for (int i = 0; i < 3; ++i) {
      A(6 + i, 6 + i) = -1.0 / 30;
      A(9 + i, 9 + i) = -1.0 / 15;
    }
    const Eigen::MatrixXd PHI = (A * (1.0 / 150)).exp();
    Eigen::MatrixXd K;
    ++k;  // nav_increment - Coarse_Align_Start + 1
    const long n = k - 1;
    if (n > 0 && n < 15 * 150) {
      K = P * H.transpose() * (H * P * H.transpose() + Rpred).inverse();
    } else {
      K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
      for (int i = 0; i < 3; ++i) z_k(i) = u(rng) * 0.0001;
    }
    x_est = x_prior + K * (z_k - H * x_prior);
    Eigen::MatrixXd PP = (Eigen::MatrixXd::Identity(12, 12) - K * H) * P;
    PP = 0.5 * (PP + PP.transpose()).eval();
    P = PHI * PP * PHI.transpose() + Qd;
    x_prior = PHI * x_est;
  }
};
}  // namespace

TEST(ThesisReplica, TaylorTransitionMatchesMatrixExponential) {
  ThesisReplica rep({.latitude_rad = kLat}, Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d rbl =
      Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).toRotationMatrix();
  const ThesisMatrix a = rep.system_matrix(rbl, Eigen::Vector3d(0.01, -0.02, 0.0067)) / 150.0;
  const ThesisMatrix exact = a.exp();
  EXPECT_LT((ThesisReplica::transition_taylor(a) - exact).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(ThesisReplica, StartsAtPlusOneSigmaAndFollowsTheListing) {
  ThesisReplicaConfig c;
  c.latitude_rad = kLat;
  c.seed = 11;
  // Level capsule at 70 deg, listing frame ENU; spinning at 281.25 deg/s (the R-IDA input).
  const Eigen::Matrix3d rbl0 =
      Eigen::AngleAxisd(-70.0 * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ThesisReplica rep(c, rbl0);
  EXPECT_NEAR(rep.azimuth_state_deg(), 2.0, 1e-12);
  Listing ref(11);
  std::mt19937_64 noise(3);
  std::normal_distribution<double> n01;
  const int steps = 15 * 150 + 600;  // through the "outage" branch and 4 s past it
  for (int i = 0; i < steps; ++i) {
    const double theta = 281.25 * kPi / 180.0 * i / 150.0;
    const Eigen::Vector3d accel_g(0.001 * n01(noise), 0.001 * n01(noise), 1.0 + 0.001 * n01(noise));
    rep.step(accel_g, theta);
    const Eigen::Matrix3d rbl =
        rbl0 * Eigen::AngleAxisd(theta / 150.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d fb =
        ((accel_g / 150.0 + c.accel_bias_g).array() * (1.0 + c.accel_scale_ratio.array())).matrix();
    ref.step(rbl, fb);
  }
  EXPECT_NEAR(rep.x()(5), ref.x_est(5), 1e-9 * std::abs(ref.x_est(5)) + 1e-12);
  EXPECT_LT((rep.x() - ref.x_est).cwiseAbs().maxCoeff(), 1e-9);
  // The listing's "azimuth error" is the state it started at +2 deg and that the synthetic
  // measurement barely moves in 19 s: not an error against any truth.
  RecordProperty("azimuth_state_deg_after_19s", std::to_string(rep.azimuth_state_deg()));
}
