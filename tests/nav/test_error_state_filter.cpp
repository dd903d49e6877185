// The filter engine against closed forms: the scalar Kalman update (posterior P R / (P + R)),
// the conditional Gaussian for correlated states, the exact transition of a nilpotent error
// model (tilt and bias feeding velocity at rest), random-walk growth, and numerical soundness
// (symmetric, positive semi-definite P after many updates; gate refusing an outlier).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "nav/error_state_filter.hpp"

using namespace ridanet::nav;

namespace {
Eigen::Matrix<double, 1, kStateCount> unit_row(int i) {
  Eigen::Matrix<double, 1, kStateCount> h = Eigen::Matrix<double, 1, kStateCount>::Zero();
  h(0, i) = 1.0;
  return h;
}
Eigen::Matrix<double, 1, 1> scalar(double v) {
  Eigen::Matrix<double, 1, 1> m;
  m(0, 0) = v;
  return m;
}
}  // namespace

TEST(ErrorStateFilter, InitialCovarianceIsThesisTable21) {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  const double deg = 3.14159265358979323846 / 180.0;
  EXPECT_DOUBLE_EQ(std::sqrt(f.p()(kVelocity, kVelocity)), 0.2);
  EXPECT_NEAR(std::sqrt(f.p()(kAttitude, kAttitude)), 1.0 * deg, 1e-15);
  EXPECT_NEAR(std::sqrt(f.p()(kAttitude + 2, kAttitude + 2)), 2.0 * deg, 1e-15);
  EXPECT_NEAR(std::sqrt(f.p()(kAccelBias, kAccelBias)), 0.030 * 9.80665, 1e-12);
  EXPECT_NEAR(std::sqrt(f.p()(kGyroBias, kGyroBias)), 30.0 * deg / 3600.0, 1e-15);
}

TEST(ErrorStateFilter, ScalarUpdateMatchesClosedForm) {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  const double p = 0.04, r = 0.01, y = 0.3;
  const UpdateResult u = f.update<1>(scalar(y), unit_row(kVelocity), scalar(r), 0.0);
  ASSERT_TRUE(u.accepted);
  EXPECT_NEAR(f.x()(kVelocity), p / (p + r) * y, 1e-15);
  EXPECT_NEAR(f.p()(kVelocity, kVelocity), p * r / (p + r), 1e-15);
  EXPECT_NEAR(u.nis, y * y / (p + r), 1e-12);
  // Unobserved, uncorrelated states are untouched.
  EXPECT_EQ(f.x()(kGyroBias + 2), 0.0);
}

TEST(ErrorStateFilter, CorrelatedUpdateIsTheConditionalGaussian) {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  StateMatrix& p = f.mutable_p();
  const double pvv = p(kVelocity, kVelocity), pee = p(kAttitude + 1, kAttitude + 1);
  const double c = 0.6 * std::sqrt(pvv * pee);
  p(kVelocity, kAttitude + 1) = p(kAttitude + 1, kVelocity) = c;
  const double r = 1e-4, y = -0.05;
  ASSERT_TRUE(f.update<1>(scalar(y), unit_row(kVelocity), scalar(r), 0.0).accepted);
  EXPECT_NEAR(f.x()(kAttitude + 1), c / (pvv + r) * y, 1e-15);
  EXPECT_NEAR(f.p()(kAttitude + 1, kAttitude + 1), pee - c * c / (pvv + r), 1e-15);
}

TEST(ErrorStateFilter, StaticLevelPredictionIsExact) {
  // At rest and level f^n = [0 0 -g]: dv_N' = -g eps_E + b_aN and eps_E' = b_gE. With no noise
  // the chain is nilpotent, Phi = I + FT + (FT)^2/2 is exact, and
  // var dv_N(T) = s_v^2 + (g^2 s_t^2 + s_a^2) T^2 + g^2 s_g^2 T^4 / 4.
  const InitialSigma s0;
  ErrorStateFilter f(s0, FilterNoise{});
  const double g = 9.8;
  const double dt = 0.01;
  for (int k = 0; k < 1000; ++k) {
    f.accumulate(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -g), 0.0, dt);
    if ((k + 1) % 10 == 0) f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  const double t = 10.0;
  const double expected =
      s0.velocity_mps * s0.velocity_mps +
      (g * g * s0.tilt_rad * s0.tilt_rad + s0.accel_bias_mps2 * s0.accel_bias_mps2) * t * t +
      g * g * s0.gyro_bias_radps * s0.gyro_bias_radps * t * t * t * t / 4.0;
  EXPECT_NEAR(f.p()(kVelocity, kVelocity), expected, 1e-9 * expected);
  // The down velocity sees only its bias: s_v^2 + s_a^2 T^2.
  const double expected_d =
      s0.velocity_mps * s0.velocity_mps + s0.accel_bias_mps2 * s0.accel_bias_mps2 * t * t;
  EXPECT_NEAR(f.p()(kVelocity + 2, kVelocity + 2), expected_d, 1e-9 * expected_d);
}

TEST(ErrorStateFilter, AngleRandomWalkGrowsLinearlyAndGaussMarkovStaysStationary) {
  FilterNoise n;
  n.gyro_arw_rad_per_sqrt_s = 2.2 * 3.14159265358979323846 / 180.0 / 60.0;  // 2.2 deg/sqrt(h)
  n.gyro_bias_sigma_radps = 30.0 * 3.14159265358979323846 / 180.0 / 3600.0;
  n.gyro_bias_tau_s = 100.0;
  InitialSigma s0;
  s0.gyro_bias_radps = n.gyro_bias_sigma_radps;  // start stationary
  ErrorStateFilter f(s0, n);
  // Body z down, no coupling terms: eps_D' = b_gz + w. Feed zero rates to keep it decoupled.
  const double t = 600.0;
  for (int k = 0; k < 6000; ++k) {
    f.accumulate(Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.1);
    f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  const double arw = n.gyro_arw_rad_per_sqrt_s * n.gyro_arw_rad_per_sqrt_s * t;
  EXPECT_NEAR(f.p()(kAttitude + 2, kAttitude + 2), s0.azimuth_rad * s0.azimuth_rad + arw,
              1e-9 * arw);
  // First-order GM: variance stays sigma^2 (discretisation error O((dt/tau)^2), < 0.1 %).
  EXPECT_NEAR(f.p()(kGyroBias, kGyroBias), n.gyro_bias_sigma_radps * n.gyro_bias_sigma_radps,
              1e-3 * n.gyro_bias_sigma_radps * n.gyro_bias_sigma_radps);
}

TEST(ErrorStateFilter, JosephFormKeepsCovarianceSymmetricPositiveSemiDefinite) {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 5000; ++k) {
    Eigen::Matrix<double, 3, kStateCount> h;
    for (int i = 0; i < h.size(); ++i) h.data()[i] = n01(rng);
    // Very precise measurements: the conventional (I - KH) P form loses PSD here.
    const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 1e-14;
    const Eigen::Vector3d y(n01(rng), n01(rng), n01(rng));
    f.update<3>(y * 1e-6, h, r, 0.0);
    f.reset_error_state();
    // Keep some uncertainty alive so updates keep happening.
    for (int i = 0; i < kStateCount; ++i) f.add_process_noise(i, 1e-10);
  }
  EXPECT_TRUE(f.covariance_healthy());
  const Eigen::SelfAdjointEigenSolver<StateMatrix> es(f.p());
  EXPECT_GE(es.eigenvalues().minCoeff(), -1e-15);
}

TEST(ErrorStateFilter, GateRefusesAnOutlierWithoutTouchingTheState) {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  const StateMatrix before = f.p();
  // 100 m/s against sigma ~0.2 m/s: NIS ~ 2.5e5, far beyond the 99.99 % gate (15.1).
  const UpdateResult u = f.update<1>(scalar(100.0), unit_row(kVelocity), scalar(1e-4), 15.137);
  EXPECT_FALSE(u.accepted);
  EXPECT_GT(u.nis, 15.137);
  EXPECT_EQ(f.x().norm(), 0.0);
  EXPECT_EQ((f.p() - before).norm(), 0.0);
}

// ---- Gauss-Markov drift states and the structure-aware products ------------------------------

namespace {
FilterNoise memsense_like_drifts() {
  FilterNoise n;
  n.gyro_drift_sigma_radps = 30.0 * 3.14159265358979323846 / 180.0 / 3600.0 / 0.61736;
  n.gyro_drift_tau_s = 5.0;  // thesis App. C
  n.accel_drift_sigma_mps2 = 2.03e-3;
  n.accel_drift_tau_s = 15.0;
  return n;
}
}  // namespace

// A preset whose long drift is the whole bias on some axes and rides on a constant on others
// (the STIM300 under spin: z Gauss-Markov, x/y a constant misalignment term plus the drift as a
// random walk of density 2 sigma^2 / tau, monte_carlo.cpp filter_noise_for). Each axis gets its
// own model's noise once: the constant-plus-walk axes grow by 2 sigma^2 / tau per second, not
// by that plus the Gauss-Markov density (they had both until 2026-12-24).
TEST(ErrorStateFilter, ConstantPlusWalkAxesGetTheWalkAloneBesideGaussMarkovOnes) {
  FilterNoise n;
  n.gyro_bias_sigma_radps = 0.81 * 3.14159265358979323846 / 180.0 / 3600.0;  // 0.81 deg/h
  n.gyro_bias_tau_s = 100.0;
  n.gyro_bias_rw_radps_per_sqrt_s = n.gyro_bias_sigma_radps * std::sqrt(2.0 / n.gyro_bias_tau_s);
  n.gyro_gauss_markov_axes = Eigen::Vector3d(0.0, 0.0, 1.0);
  InitialSigma s0;
  s0.gyro_bias_radps = n.gyro_bias_sigma_radps;
  ErrorStateFilter f(s0, n);
  f.mutable_p()(kGyroBias, kGyroBias) = 0.0;
  const double t = 600.0;
  for (int k = 0; k < 6000; ++k) {
    f.accumulate(Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero(), 0.0, 0.1);
    f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  const double s2 = n.gyro_bias_sigma_radps * n.gyro_bias_sigma_radps;
  const double walk = 2.0 * s2 / n.gyro_bias_tau_s * t;  // 12 sigma^2
  EXPECT_NEAR(f.p()(kGyroBias, kGyroBias), walk, 1e-9 * walk);
  EXPECT_NEAR(f.p()(kGyroBias + 1, kGyroBias + 1), s2 + walk, 1e-9 * walk);
  EXPECT_NEAR(f.p()(kGyroBias + 2, kGyroBias + 2), s2, 1e-3 * s2);  // stationary
}

TEST(ErrorStateFilter, DriftStatesFollowTheExactGaussMarkovDiscretisation) {
  const FilterNoise n = memsense_like_drifts();
  ErrorStateFilter f(InitialSigma{}, n);
  const double sg2 = n.gyro_drift_sigma_radps * n.gyro_drift_sigma_radps;
  const double sa2 = n.accel_drift_sigma_mps2 * n.accel_drift_sigma_mps2;
  EXPECT_DOUBLE_EQ(f.p()(kGyroDrift, kGyroDrift), sg2);  // starts stationary
  EXPECT_DOUBLE_EQ(f.p()(kAccelDrift + 2, kAccelDrift + 2), sa2);
  // A measurement of the gyro x drift (makes x non-zero), then one window of T = 0.1 s: the
  // estimate decays by e^(-T/tau) and a zero variance grows to sigma^2 (1 - e^(-2T/tau)).
  ASSERT_TRUE(f.update<1>(scalar(1e-4), unit_row(kGyroDrift), scalar(sg2), 0.0).accepted);
  const double x0 = f.x()(kGyroDrift);
  f.mutable_p()(kAccelDrift + 1, kAccelDrift + 1) = 0.0;
  const double t = 0.1;
  f.accumulate(Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero(), 0.0, t);
  f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(f.x()(kGyroDrift) / x0, std::exp(-t / n.gyro_drift_tau_s), 1e-14);
  EXPECT_NEAR(f.p()(kAccelDrift + 1, kAccelDrift + 1) /
                  (sa2 * (1.0 - std::exp(-2.0 * t / n.accel_drift_tau_s))),
              1.0, 1e-12);
  // Stationary stays stationary, exactly (the bias state's series GM drifts by O((T/tau)^2)).
  for (int k = 0; k < 1000; ++k) {
    f.accumulate(Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero(), 0.0, t);
    f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  EXPECT_NEAR(f.p()(kGyroDrift + 2, kGyroDrift + 2) / sg2, 1.0, 1e-12);
}

TEST(ErrorStateFilter, GyroDriftIntegratesIntoTheAttitudeAsTheContinuousProcessDoes) {
  // eps' = C d_g with C = I and no other noise: Var eps(T) - Var eps(0) is the double integral of
  // sigma^2 e^(-|t-s|/tau), 2 sigma^2 tau [T - tau (1 - e^(-T/tau))] (docs/nav-results.md,
  // nav-trust section 5): 0.37 of the folded 2 sigma^2 tau T at T = tau, 0.9 at T = 10 tau.
  const FilterNoise n = memsense_like_drifts();
  for (const double t_end : {5.0, 50.0}) {
    ErrorStateFilter f(InitialSigma{}, n);
    f.mutable_p().block<3, 3>(kGyroBias, kGyroBias).setZero();  // the drift alone
    const double p0 = f.p()(kAttitude + 2, kAttitude + 2);
    const double t = 0.1;
    for (int k = 0; k < static_cast<int>(std::lround(t_end / t)); ++k) {
      f.accumulate(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.0, t);
      f.predict(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    }
    const double s2 = n.gyro_drift_sigma_radps * n.gyro_drift_sigma_radps;
    const double tau = n.gyro_drift_tau_s;
    const double expected = 2.0 * s2 * tau * (t_end - tau * (1.0 - std::exp(-t_end / tau)));
    // The second-order transition and trapezoidal Q are O((T/tau)^2) = 4e-4 per epoch.
    EXPECT_NEAR((f.p()(kAttitude + 2, kAttitude + 2) - p0) / expected, 1.0, 5e-3) << t_end;
  }
}

namespace {
StateMatrix random_covariance(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  StateMatrix a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n01(rng);
  return a * a.transpose() + StateMatrix::Identity();
}
}  // namespace

TEST(ErrorStateFilter, StructuredPredictionEqualsTheDenseProduct) {
  // A second implementation: the dense Phi P Phi^T + Q, for a Phi whose sensor rows are
  // diagonal (the filter's own, block-sparse) and for a general one (the fallback).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  for (const bool diagonal_sensor_rows : {true, false}) {
    ErrorStateFilter f(InitialSigma{}, FilterNoise{});
    const StateMatrix p = random_covariance(rng);
    f.mutable_p() = p;
    StateMatrix phi = StateMatrix::Identity();
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < kStateCount; ++j) phi(i, j) += 0.3 * n01(rng);
    }
    for (int i = 6; i < kStateCount; ++i) phi(i, i) = 0.5 + 0.1 * n01(rng);
    if (!diagonal_sensor_rows) phi(kGyroDrift, kAttitude) = 0.2;
    const StateMatrix q = random_covariance(rng) * 1e-3;
    f.predict_with(phi, q);
    const StateMatrix expected = phi * p * phi.transpose() + q;
    EXPECT_LT((f.p() - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff())
        << diagonal_sensor_rows;
  }
}

TEST(ErrorStateFilter, UpdateEqualsTheFactoredJosephForm) {
  std::mt19937_64 rng(6);
  std::normal_distribution<double> n01;
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  const StateMatrix p = random_covariance(rng);
  f.mutable_p() = p;
  Eigen::Matrix<double, 3, kStateCount> h;
  for (int i = 0; i < h.size(); ++i) h.data()[i] = n01(rng);
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 0.5;
  const Eigen::Vector3d y(n01(rng), n01(rng), n01(rng));
  ASSERT_TRUE(f.update<3>(y, h, r, 0.0).accepted);
  const Eigen::Matrix3d s = h * p * h.transpose() + r;
  const Eigen::Matrix<double, kStateCount, 3> k = p * h.transpose() * s.inverse();
  const StateMatrix ikh = StateMatrix::Identity() - k * h;
  const StateMatrix expected = ikh * p * ikh.transpose() + k * r * k.transpose();
  EXPECT_LT((f.p() - expected).cwiseAbs().maxCoeff(), 1e-11 * expected.cwiseAbs().maxCoeff());
  EXPECT_LT((f.x() - k * y).cwiseAbs().maxCoeff(), 1e-12 * (k * y).cwiseAbs().maxCoeff());
}
