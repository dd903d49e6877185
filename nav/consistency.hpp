// Filter consistency over a Monte Carlo: per-state NEES and its chi-square band.
//
// For N independent runs and one scalar state with error e_i and filter variance P_ii, the sum
// of e_i^2 / P_ii over the runs is chi-square with N degrees of freedom when the filter is
// consistent (Bar-Shalom, Li & Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", 2001, section 5.4.2). The 95 % band of the mean is [chi2_0.025(N), chi2_0.975(N)]/N,
// e.g. [0.80, 1.20] for N = 200. Pooled NEES over all states hides over- and under-confident
// states that cancel, so every state is reported and tested on its own.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "nav/state_index.hpp"

namespace ridanet::nav {

// Chi-square quantile by the Wilson-Hilferty approximation (Wilson & Hilferty 1931):
// chi2_p(k) ~= k (1 - 2/(9k) + z_p sqrt(2/(9k)))^3, good to < 0.1 % for k >= 20.
double chi_square_quantile_wh(double dof, double standard_normal_quantile);

// Standard-normal quantile: the z with Phi(z) = p, 0 < p < 1 (bisection on std::erfc to
// 1e-12; for the per-test z of a family of tests, e.g. Bonferroni 1 - alpha / (2 m)).
double standard_normal_quantile(double p);
// Two-sided z for m tests sharing a family-wise false-alarm rate alpha (Bonferroni):
// Phi^-1(1 - alpha / (2 m)).
double bonferroni_z(double alpha, int tests);

struct NeesBand {
  double low = 0.0;
  double high = 0.0;
  bool contains(double mean_nees) const { return mean_nees >= low && mean_nees <= high; }
};

// Two-sided 95 % band of the mean of `runs` independent NEES values of `dof` degrees each.
NeesBand nees_band_95(int runs, int dof = 1);
// The same for a two-sided band at standard-normal quantile z (e.g. a Bonferroni-widened band
// when many states are tested at once: 28 tests at 5 % family-wise, z = 2.91).
NeesBand nees_band(int runs, int dof, double z);

// Names of the error states, as printed in reports ("vel_n", "att_d", "gyro_bias_y", ...).
std::string_view state_name(int index);

// Per-state accumulation of e_i^2 / P_ii.
class PerStateNees {
 public:
  void add(const StateVector& error, const StateMatrix& p);
  int runs() const { return runs_; }
  // Whether the state had a non-zero variance in every run (else its mean is not reported).
  bool used(int index) const {
    return runs_ > 0 && used_[static_cast<std::size_t>(index)] == runs_;
  }
  double mean(int index) const;  // 0 when no runs
  // Median over the runs of e_i^2 / P_ii (0 when no runs). For a consistent state it is the
  // chi-square(1) median, 0.4549 (= 0.67449^2, the normal upper quartile squared): a mean above its
  // band with the median at 0.45 says a few runs are far out (heavy tails, e.g. beyond the
  // small-angle model); a median scaled with the mean says the variance itself is too small.
  double median(int index) const;
  // Pooled mean NEES over all states (sum of e^T P^-1 e over runs / runs), for comparison.
  double pooled_mean() const;

 private:
  std::array<double, kStateCount> sum_{};
  std::array<std::vector<double>, kStateCount> values_{};
  std::array<int, kStateCount> used_{};
  double pooled_sum_ = 0.0;
  int runs_ = 0;
};

}  // namespace ridanet::nav
