// Where StopLinearization puts the spin-axis scale coupling eps' = C_nb e_z w_z ds_z: at a still
// stop the rate it multiplies is the Earth rate's body-z component (the true rate at rest), not
// the measured rate, which at rest is gyro noise; under rotation it is the measured rate. The
// expected values are built here from the WGS-84 Earth rate (NIMA TR8350.2, 7.292115e-5 rad/s)
// and the attitude, not from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "nav/error_state_filter.hpp"
#include "nav/stop_linearization.hpp"

using namespace ridanet::nav;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWgs84EarthRate_radps = 7.292115e-5;  // NIMA TR8350.2 (2000) table 3.1
constexpr double kLat_rad = 46.0 * kPi / 180.0;
constexpr double kScaleSigma = 0.01;  // the filter's 1 % spin-axis scale prior
constexpr double kDt_s = 1.0 / 150.0;
constexpr int kSamples = 15;  // one 0.1 s epoch at 150 Hz

// 30 deg roll, 70 deg azimuth: body z has a horizontal part, so the scale reaches the tilt.
Eigen::Matrix3d inclined_attitude() {
  return (Eigen::AngleAxisd(70.0 * kPi / 180.0, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(30.0 * kPi / 180.0, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d wgs84_earth_rate_ned() {
  return kWgs84EarthRate_radps * Eigen::Vector3d(std::cos(kLat_rad), 0.0, -std::sin(kLat_rad));
}

// A filter whose only uncertainty is the scale: after one predict the attitude-scale
// covariance is Phi(att, scale) sigma^2, i.e. the scale column of Phi.
ErrorStateFilter scale_only_filter() {
  ErrorStateFilter f(InitialSigma{}, FilterNoise{});
  f.mutable_p().setZero();
  f.mutable_p()(kGyroScaleZ, kGyroScaleZ) = kScaleSigma * kScaleSigma;
  return f;
}

// One epoch of samples with a measured z rate of white noise (sigma) on `rate`; also returns
// the mean measured rate, the linearization point of a measured-rate coupling.
struct Column {
  Eigen::Vector3d phi;
  double mean_measured_radps = 0.0;
};
Column scale_column_after_one_epoch(bool rotating, double rate_radps, double noise_radps) {
  ErrorStateFilter f = scale_only_filter();
  StopLinearization lin({.w_ie_ned_radps = wgs84_earth_rate_ned()});
  const Eigen::Matrix3d c = inclined_attitude();
  lin.begin(c, 0.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d f_ned(0.0, 0.0, -9.81);
  Column out;
  for (int k = 0; k < kSamples; ++k) {
    // No encoder: the gyro couplings use the first estimate's angle (the attitude stays).
    const double measured = rate_radps + noise_radps * n(rng);
    out.mean_measured_radps += measured / kSamples;
    lin.accumulate(f, true, rotating, c, std::nullopt, f_ned, measured, kDt_s);
  }
  NavState s;
  s.lat_rad = kLat_rad;
  lin.predict(f, true, s);
  out.phi = f.p().block<3, 1>(kAttitude, kGyroScaleZ) / (kScaleSigma * kScaleSigma);
  return out;
}

}  // namespace

TEST(StopLinearization, StillStopScaleCouplingIsTheEarthRateNotTheMeasuredNoise) {
  const Eigen::Matrix3d c = inclined_attitude();
  const double t = kSamples * kDt_s;
  // Body z's share of the Earth rate (3.5e-5 rad/s here) under a Memsense's per-sample gyro
  // noise: ARW 2.2 deg/sqrt(h) = 6.4e-4 rad/sqrt(s), / sqrt(dt) = 7.8e-3 rad/s.
  const double w_ez = c.col(2).dot(wgs84_earth_rate_ned());
  const Eigen::Vector3d expected = c.col(2) * (w_ez * t);
  const Column got = scale_column_after_one_epoch(false, w_ez, 7.8e-3);
  // The second-order term -[w_in x] C e_z w_ez T^2 / 2 is 4e-6 of the first.
  EXPECT_LT((got.phi - expected).norm(), 1e-5 * expected.norm()) << got.phi.transpose();
  // A coupling at the measured rate would be this far off: the window's noise mean is tens of
  // times the Earth-rate component, so the check above can tell the two apart.
  const Eigen::Vector3d measured = c.col(2) * (got.mean_measured_radps * t);
  EXPECT_GT((measured - expected).norm(), 10.0 * expected.norm());
}

TEST(StopLinearization, StillStopScaleCouplingIgnoresAnUncompensatedRate) {
  // A rate that is not there (a leftover bias of 0.01 rad/s) does not enter the scale column
  // at rest: the error model's scale multiplies the true rate.
  const Eigen::Matrix3d c = inclined_attitude();
  const double w_ez = c.col(2).dot(wgs84_earth_rate_ned());
  const Eigen::Vector3d expected = c.col(2) * (w_ez * kSamples * kDt_s);
  const Column got = scale_column_after_one_epoch(false, 0.01, 0.0);
  EXPECT_LT((got.phi - expected).norm(), 1e-5 * expected.norm()) << got.phi.transpose();
}

TEST(StopLinearization, RotatingStopKeepsTheMeasuredSpinRate) {
  // Under R-IDA the measured rate (281.25 deg/s) is the rate to a part in 1e3: C e_z w T to
  // first order (the second-order term is 4e-6 of it).
  const Eigen::Matrix3d c = inclined_attitude();
  const double w = 281.25 * kPi / 180.0;
  const Eigen::Vector3d expected = c.col(2) * (w * kSamples * kDt_s);
  const Column got = scale_column_after_one_epoch(true, w, 0.0);
  EXPECT_LT((got.phi - expected).norm(), 1e-4 * expected.norm()) << got.phi.transpose();
}
