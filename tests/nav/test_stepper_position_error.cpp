// The stepper's shaft position error. Reference: Oriental Motor's stop position accuracy,
// +/-3 arcmin (0.05 deg) no load, as the width between the largest + and - deviations over a
// revolution (JEMA: half that width), i.e. max - min <= 6 arcmin; typed here from the source.
#include "nav/stepper_position_error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace ridanet::nav {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kArcmin = kPi / (180.0 * 60.0);
constexpr double kCatalogueWidth_rad = 6.0 * kArcmin;  // 2 x 3 arcmin

struct Span {
  double lo, hi;
};
// A grid unrelated to the class' own (7 x 6400 + 1 points, not a multiple of its 25600).
Span span_over_a_revolution(const StepperPositionError& e) {
  const int n = 44801;
  Span s{0.0, 0.0};
  for (int i = 0; i < n; ++i) {
    const double v = e.error_rad(2.0 * kPi * i / n);
    s.lo = std::min(s.lo, v);
    s.hi = std::max(s.hi, v);
  }
  return s;
}

TEST(StepperPositionError, DrawnUnitsStayWithinTheCatalogueWidthAndDoNotAccumulate) {
  double widest = 0.0, sum = 0.0;
  const int units = 40;
  for (std::uint64_t seed = 1; seed <= units; ++seed) {
    const StepperPositionError e = StepperPositionError::draw(seed);
    ASSERT_EQ(e.harmonics().size(), 5u);
    const Span s = span_over_a_revolution(e);
    const double width = s.hi - s.lo;
    EXPECT_LE(width, kCatalogueWidth_rad) << "seed " << seed;
    EXPECT_LE(width, e.width_bound_rad() + 1e-15) << "seed " << seed;
    widest = std::max(widest, width);
    sum += width;
    // Measured from the commanded 0, and the same after any number of turns (non-accumulative):
    // at 281.25 deg/s a 30-minute stop is 1406 turns.
    EXPECT_EQ(e.error_rad(0.0), 0.0);
    for (const double theta : {0.37, 2.0, 5.9}) {
      for (const int turns : {1, 10, 1406}) {
        EXPECT_NEAR(e.error_rad(theta + 2.0 * kPi * turns), e.error_rad(theta), 1e-12)
            << "seed " << seed << " turns " << turns;
        EXPECT_NEAR(e.error_rad(theta - 2.0 * kPi * turns), e.error_rad(theta), 1e-12);
      }
    }
  }
  // Units are spread over the specification (width fraction ~ U(0, 1)), not all at zero: the
  // widest of 40 is within a few percent of the bound, the mean near half of it.
  EXPECT_GT(widest, 0.85 * kCatalogueWidth_rad);
  EXPECT_NEAR(sum / units, 0.5 * kCatalogueWidth_rad, 0.15 * kCatalogueWidth_rad);
  EXPECT_NE(StepperPositionError::draw(1).error_rad(1.0),
            StepperPositionError::draw(2).error_rad(1.0));
}

TEST(StepperPositionError, OneHarmonicMatchesItsClosedFormAndDerivatives) {
  const double c = 2.0 * kArcmin, s = -1.0 * kArcmin;
  const int h = 100;  // the 3.6 deg electrical cycle of a 0.9 deg two-phase motor
  const StepperPositionError e({{h, c, s}});
  for (const double theta : {0.0, 0.01, 1.3, 40.0}) {
    const double closed = c * std::cos(h * theta) + s * std::sin(h * theta) - c;
    const StepperPositionError::Value v = e.at(theta);
    EXPECT_NEAR(v.error_rad, closed, 1e-14);
    const double step = 1e-6;
    EXPECT_NEAR(v.slope, (e.error_rad(theta + step) - e.error_rad(theta - step)) / (2 * step),
                1e-7);
    EXPECT_NEAR(v.curvature, (e.at(theta + step).slope - e.at(theta - step).slope) / (2 * step),
                1e-5);
  }
  // Width of one harmonic: 2 sqrt(c^2 + s^2); the bound is at most 0.1 % above it.
  EXPECT_GE(e.width_bound_rad(), 2.0 * std::hypot(c, s));
  EXPECT_LT(e.width_bound_rad(), 1.001 * 2.0 * std::hypot(c, s));
  EXPECT_TRUE(StepperPositionError().empty());
  EXPECT_EQ(StepperPositionError().error_rad(1.0), 0.0);
  EXPECT_THROW(StepperPositionError({{0, c, s}}), std::invalid_argument);
}

}  // namespace
}  // namespace ridanet::nav
