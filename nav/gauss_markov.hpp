// First-order Gauss-Markov process x' = -x / tau + w, stationary variance sigma^2 (the drift
// the simulator adds to a bias, nav/imu_error_model.hpp, and the filter's drift states,
// nav/error_state_filter.hpp): its exact discretisation and the moments of its window mean, in
// one place so that the truth and the filter describe the same process.
//
// Over a step dt (Gelb, Applied Optimal Estimation, 1974, Table 3.8-1; Brown & Hwang, 4th ed.,
// sec. 2.9): x_k+1 = e^(-dt/tau) x_k + w_k, var(w_k) = sigma^2 (1 - e^(-2 dt/tau)), exact for
// any dt (a random-walk or Euler step is not: it over-states the variance for dt ~ tau).
#pragma once

#include <cmath>

namespace ridanet::nav {

// e^(-dt/tau); tau <= 0 (no process) gives 0.
inline double gauss_markov_transition(double dt_s, double tau_s) {
  return tau_s > 0.0 ? std::exp(-dt_s / tau_s) : 0.0;
}

// Variance of the driving noise of one exact step: sigma^2 (1 - e^(-2 dt/tau)).
inline double gauss_markov_step_variance(double sigma, double tau_s, double dt_s) {
  return tau_s > 0.0 ? sigma * sigma * -std::expm1(-2.0 * dt_s / tau_s) : 0.0;
}

// Variance of the mean of the process over a window T (double integral of the autocorrelation
// sigma^2 e^(-|t-s|/tau), divided by T^2): 2 sigma^2 (tau/T) [1 - (tau/T)(1 - e^(-T/tau))].
inline double gauss_markov_window_mean_variance(double sigma, double tau_s, double window_s) {
  if (!(tau_s > 0.0) || !(window_s > 0.0)) return 0.0;
  const double r = tau_s / window_s;
  return 2.0 * sigma * sigma * r * (1.0 - r * -std::expm1(-window_s / tau_s));
}

// Covariance of that window mean with the value at the window's end: sigma^2 (tau/T)
// (1 - e^(-T/tau)) (the integral of sigma^2 e^(-(T-t)/tau) over the window, divided by T).
inline double gauss_markov_window_mean_end_covariance(double sigma, double tau_s, double window_s) {
  if (!(tau_s > 0.0) || !(window_s > 0.0)) return 0.0;
  return sigma * sigma * tau_s / window_s * -std::expm1(-window_s / tau_s);
}

}  // namespace ridanet::nav
