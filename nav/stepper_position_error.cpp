#include "nav/stepper_position_error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace ridanet::nav {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Grid of the width search: 64 points per period of the highest drawn harmonic (400 / rev).
constexpr int kWidthGridPoints = 64 * 400;

double raw_sum(const std::vector<StepperHarmonic>& hs, double theta) {
  double v = 0.0;
  for (const StepperHarmonic& h : hs) {
    const double a = h.per_rev * theta;
    v += h.cos_rad * std::cos(a) + h.sin_rad * std::sin(a);
  }
  return v;
}

}  // namespace

StepperPositionError::StepperPositionError(std::vector<StepperHarmonic> harmonics)
    : harmonics_(std::move(harmonics)) {
  for (std::size_t i = 0; i < harmonics_.size(); ++i) {
    const StepperHarmonic& h = harmonics_[i];
    if (h.per_rev < 1) {
      throw std::invalid_argument(fmt::format(
          "stepper_position_error: harmonic {}: per_rev must be >= 1, got {}", i, h.per_rev));
    }
    if (!std::isfinite(h.cos_rad) || !std::isfinite(h.sin_rad)) {
      throw std::invalid_argument(
          fmt::format("stepper_position_error: harmonic {}: coefficients must be finite", i));
    }
  }
  offset_rad_ = raw_sum(harmonics_, 0.0);
}

std::vector<int> StepperPositionError::drawn_harmonics() {
  return {1, 2, 100, 200, 400};
}

StepperPositionError StepperPositionError::draw(std::uint64_t seed, double width_rad) {
  const double width = width_rad >= 0.0
                           ? width_rad
                           : 2.0 * kStepperStopPositionAccuracy_deg * std::numbers::pi / 180.0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<StepperHarmonic> hs;
  for (const int h : drawn_harmonics()) {
    StepperHarmonic s;
    s.per_rev = h;
    s.cos_rad = n01(rng);
    s.sin_rad = n01(rng);
    hs.push_back(s);
  }
  const double fraction = u01(rng);
  const StepperPositionError unit_shape(hs);
  const double shape_width = unit_shape.width_bound_rad();
  const double scale = shape_width > 0.0 ? fraction * width / shape_width : 0.0;
  for (StepperHarmonic& s : hs) {
    s.cos_rad *= scale;
    s.sin_rad *= scale;
  }
  return StepperPositionError(std::move(hs));
}

StepperPositionError::Value StepperPositionError::at(double theta) const {
  Value v;
  if (harmonics_.empty()) return v;
  // Reduce to one turn first: h theta stays small, so its rounding does not grow with the
  // number of turns.
  const double t = std::fmod(theta, kTwoPi);
  for (const StepperHarmonic& h : harmonics_) {
    const double n = h.per_rev;
    const double c = std::cos(n * t);
    const double s = std::sin(n * t);
    v.error_rad += h.cos_rad * c + h.sin_rad * s;
    v.slope += n * (h.sin_rad * c - h.cos_rad * s);
    v.curvature -= n * n * (h.cos_rad * c + h.sin_rad * s);
  }
  v.error_rad -= offset_rad_;
  return v;
}

double StepperPositionError::error_rad(double theta) const {
  if (harmonics_.empty() || theta == 0.0) return 0.0;
  return raw_sum(harmonics_, std::fmod(theta, kTwoPi)) - offset_rad_;
}

double StepperPositionError::width_bound_rad() const {
  if (harmonics_.empty()) return 0.0;
  double lo = 0.0, hi = 0.0, curvature = 0.0;
  for (const StepperHarmonic& h : harmonics_) {
    curvature += h.per_rev * h.per_rev * std::hypot(h.cos_rad, h.sin_rad);
  }
  for (int i = 0; i < kWidthGridPoints; ++i) {
    const double e = raw_sum(harmonics_, kTwoPi * i / kWidthGridPoints);
    if (i == 0 || e < lo) lo = e;
    if (i == 0 || e > hi) hi = e;
  }
  // At an extremum the slope is 0, so the nearest grid point (at most half a spacing s away)
  // is within max|error''| (s/2)^2 / 2 of it; on the maximum and on the minimum alike.
  const double half_spacing = 0.5 * kTwoPi / kWidthGridPoints;
  return hi - lo + curvature * half_spacing * half_spacing;
}

}  // namespace ridanet::nav
