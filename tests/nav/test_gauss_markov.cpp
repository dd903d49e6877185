// The exact discretisation of a first-order Gauss-Markov process (nav/gauss_markov.hpp) against
// the closed forms of its continuous model: transition e^(-dt/tau), driving variance
// sigma^2 (1 - e^(-2 dt/tau)), composition of steps, a simulated sequence's variance and
// autocorrelation, and the window-mean moments against a direct sum of the autocorrelation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "nav/gauss_markov.hpp"
#include "nav/imu_preset.hpp"

using namespace ridanet::nav;

namespace {
// Memsense gyro drift (thesis App. C: tau 5 s; sigma = 30 deg/h / the Allan peak 0.61736).
const double kTau = 5.0;
const double kSigma = units::dph_to_radps(30.0) / kGaussMarkovAllanPeak;
}  // namespace

TEST(GaussMarkov, StepMatchesTheClosedForm) {
  for (const double dt : {1.0 / 150.0, 0.1, 5.0, 60.0}) {
    EXPECT_NEAR(gauss_markov_transition(dt, kTau), std::exp(-dt / kTau), 1e-15);
    EXPECT_NEAR(gauss_markov_step_variance(kSigma, kTau, dt),
                kSigma * kSigma * (1.0 - std::exp(-2.0 * dt / kTau)), 1e-15 * kSigma * kSigma);
    // Stationary: phi^2 sigma^2 + q = sigma^2 for any dt (an Euler step q = 2 sigma^2 dt / tau
    // is not: 2 % too much at dt = 0.1 s, 100 % at dt = tau / 2).
    const double phi = gauss_markov_transition(dt, kTau);
    EXPECT_NEAR(phi * phi * kSigma * kSigma + gauss_markov_step_variance(kSigma, kTau, dt),
                kSigma * kSigma, 1e-14 * kSigma * kSigma);
  }
  EXPECT_EQ(gauss_markov_transition(0.1, 0.0), 0.0);  // no process
  EXPECT_EQ(gauss_markov_step_variance(kSigma, 0.0, 0.1), 0.0);
}

TEST(GaussMarkov, StepsComposeExactly) {
  // 150 steps of 1/150 s are one step of 1 s: x_n = phi^n x_0 + sum phi^(n-1-k) w_k.
  const double dt = 1.0 / 150.0;
  double phi_n = 1.0, var_n = 0.0;
  for (int k = 0; k < 150; ++k) {
    const double phi = gauss_markov_transition(dt, kTau);
    phi_n *= phi;
    var_n = phi * phi * var_n + gauss_markov_step_variance(kSigma, kTau, dt);
  }
  EXPECT_NEAR(phi_n, gauss_markov_transition(1.0, kTau), 1e-13);
  EXPECT_NEAR(var_n / gauss_markov_step_variance(kSigma, kTau, 1.0), 1.0, 1e-12);
}

TEST(GaussMarkov, SimulatedSequenceHasSigmaAndLagTauAutocorrelationOfOneOverE) {
  // A sequence drawn with the filter's discretisation at its epoch (0.1 s): sample variance
  // sigma^2 and autocorrelation e^(-1) at lag tau, e^(-2) at 2 tau.
  const double dt = 0.1;
  const double phi = gauss_markov_transition(dt, kTau);
  const double drive = std::sqrt(gauss_markov_step_variance(kSigma, kTau, dt));
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n01;
  const std::size_t n = 2'000'000;  // 40 000 correlation times
  std::vector<double> x(n);
  x[0] = kSigma * n01(rng);
  for (std::size_t k = 1; k < n; ++k) x[k] = phi * x[k - 1] + drive * n01(rng);
  auto corr = [&x](std::size_t lag) {
    double s = 0.0, s0 = 0.0;
    for (std::size_t k = 0; k + lag < x.size(); ++k) s += x[k] * x[k + lag];
    for (const double v : x) s0 += v * v;
    return (s / static_cast<double>(x.size() - lag)) / (s0 / static_cast<double>(x.size()));
  };
  double ss = 0.0;
  for (const double v : x) ss += v * v;
  // Spreads: variance sqrt(2 tau / T) = 0.7 % (tolerance 4 %); correlation ~0.5 % (0.03).
  EXPECT_NEAR(std::sqrt(ss / static_cast<double>(n)) / kSigma, 1.0, 0.04);
  const auto lag = static_cast<std::size_t>(std::lround(kTau / dt));
  EXPECT_NEAR(corr(lag), std::exp(-1.0), 0.03);
  EXPECT_NEAR(corr(2 * lag), std::exp(-2.0), 0.03);
}

TEST(GaussMarkov, WindowMeanMomentsMatchADirectSumOfTheAutocorrelation) {
  // Var(mean over T) = (1/T^2) sum sum sigma^2 e^(-|t_i - t_j| / tau) dt^2 and
  // Cov(mean, x(T)) = (1/T) sum sigma^2 e^(-(T - t_i) / tau) dt, on a midpoint grid (error
  // O((dt/tau)^2)): the Memsense accelerometer's 15 s drift over the 120 s alignment.
  const double tau = 15.0, window = 120.0, sigma = 2.03e-3;
  const int m = 2400;
  const double dt = window / m;
  double var = 0.0, cov = 0.0;
  for (int i = 0; i < m; ++i) {
    const double ti = (i + 0.5) * dt;
    cov += sigma * sigma * std::exp(-(window - ti) / tau) * dt;
    for (int j = 0; j < m; ++j) {
      var += sigma * sigma * std::exp(-std::abs(ti - (j + 0.5) * dt) / tau) * dt * dt;
    }
  }
  var /= window * window;
  cov /= window;
  EXPECT_NEAR(gauss_markov_window_mean_variance(sigma, tau, window) / var, 1.0, 1e-3);
  EXPECT_NEAR(gauss_markov_window_mean_end_covariance(sigma, tau, window) / cov, 1.0, 1e-3);
  // Long windows: the mean's variance tends to 2 sigma^2 tau / T (the folded white density).
  EXPECT_NEAR(
      gauss_markov_window_mean_variance(sigma, tau, 1e6) / (2.0 * sigma * sigma * tau / 1e6), 1.0,
      1e-4);
}
