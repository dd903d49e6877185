#include "nav/consistency.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace ridanet::nav {

namespace {
constexpr double kZ975 = 1.959964;  // standard normal 97.5 % quantile
}  // namespace

double chi_square_quantile_wh(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

double standard_normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("standard_normal_quantile: p must be in (0, 1)");
  }
  // Phi(z) = erfc(-z / sqrt 2) / 2 is increasing in z.
  double lo = -40.0, hi = 40.0;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double bonferroni_z(double alpha, int tests) {
  return standard_normal_quantile(1.0 - alpha / (2.0 * tests));
}

NeesBand nees_band(int runs, int dof, double z) {
  const double k = static_cast<double>(runs) * dof;
  return {chi_square_quantile_wh(k, -z) / runs, chi_square_quantile_wh(k, z) / runs};
}

NeesBand nees_band_95(int runs, int dof) {
  return nees_band(runs, dof, kZ975);
}

std::string_view state_name(int i) {
  static constexpr std::array<std::string_view, kStateCount> kNames = {
      "vel_n",           "vel_e",          "vel_d",
      "att_n",           "att_e",          "att_d",
      "accel_bias_x",    "accel_bias_y",   "accel_bias_z",
      "gyro_bias_x",     "gyro_bias_y",    "gyro_bias_z",
      "gyro_scale_z",    "spin_reference", "accel_drift_x",
      "accel_drift_y",   "accel_drift_z",  "gyro_drift_x",
      "gyro_drift_y",    "gyro_drift_z",   "reference_tilt_x",
      "reference_tilt_y"};
  return i >= 0 && i < kStateCount ? kNames[static_cast<std::size_t>(i)] : "?";
}

void PerStateNees::add(const StateVector& e, const StateMatrix& p) {
  for (int i = 0; i < kStateCount; ++i) {
    if (p(i, i) > 0.0) {
      sum_[static_cast<std::size_t>(i)] += e(i) * e(i) / p(i, i);
      values_[static_cast<std::size_t>(i)].push_back(e(i) * e(i) / p(i, i));
      ++used_[static_cast<std::size_t>(i)];
    }
  }
  // Pooled over the states the filter holds (a zero-variance state is left out).
  int n = 0;
  for (int i = 0; i < kStateCount; ++i) n += p(i, i) > 0.0 ? 1 : 0;
  Eigen::MatrixXd ps(n, n);
  Eigen::VectorXd es(n);
  for (int i = 0, a = 0; i < kStateCount; ++i) {
    if (!(p(i, i) > 0.0)) continue;
    es(a) = e(i);
    for (int j = 0, b = 0; j < kStateCount; ++j) {
      if (!(p(j, j) > 0.0)) continue;
      ps(a, b++) = p(i, j);
    }
    ++a;
  }
  pooled_sum_ += es.dot(ps.ldlt().solve(es));
  ++runs_;
}

double PerStateNees::mean(int i) const {
  return runs_ > 0 ? sum_[static_cast<std::size_t>(i)] / runs_ : 0.0;
}

double PerStateNees::median(int i) const {
  std::vector<double> v = values_[static_cast<std::size_t>(i)];
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

double PerStateNees::pooled_mean() const {
  return runs_ > 0 ? pooled_sum_ / runs_ : 0.0;
}

}  // namespace ridanet::nav
