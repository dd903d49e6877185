// Encoder: 1250 CPR x 4 edges. References: the thesis' resolution figures (0.072° for x4
// counting, §2.1.3.3; 0.288° per cycle, App. A) and the counts of the thesis' 2 min run at
// 281.25 °/s, 281.25 * 120 / 360 * 5000 = 468 750 counts.
#include "nav/encoder_model.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "nav/rida_table.hpp"
#include "nav/stepper_position_error.hpp"

namespace ridanet::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(EncoderModel, ResolutionMatchesTheThesis) {
  const EncoderModel e;
  EXPECT_EQ(e.counts_per_rev(), 5000);
  EXPECT_NEAR(e.count_interval_rad() / kDeg, 0.072, 1e-12);      // §2.1.3.3
  EXPECT_NEAR(4 * e.count_interval_rad() / kDeg, 0.288, 1e-12);  // App. A, per cycle
}

TEST(EncoderModel, ThesisRunCounts) {
  const double rate = kRidaRate_dps * kDeg;
  RidaTableConfig c;
  const RidaTable table(c, {ProfileSegment::hold(120.0), ProfileSegment::run(rate, 120.0)});
  const EncoderModel e;
  EXPECT_EQ(e.counts(table.angle_rad(240.0)), 468750);
  EXPECT_EQ(e.counts(table.angle_rad(120.0)), 0);
}

TEST(EncoderModel, CountsFloorTheAngleBothWays) {
  const EncoderModel e(5000, 0.0);
  const double d = e.count_interval_rad();
  EXPECT_EQ(e.counts(0.4 * d), 0);
  EXPECT_EQ(e.counts(1.2 * d), 1);
  EXPECT_EQ(e.counts(-0.4 * d), -1);  // one edge passed going backwards
  EXPECT_EQ(e.counts(-1.2 * d), -2);
  const EncoderModel shifted(5000, 0.7 * d);
  EXPECT_EQ(shifted.counts(0.4 * d), 1);
  EXPECT_THROW(EncoderModel(5000, d), std::invalid_argument);
  EXPECT_THROW(EncoderModel(0, 0.0), std::invalid_argument);
}

TEST(EncoderModel, RateFromCountsWithinQuantisationBound) {
  const double rate = kRidaRate_dps * kDeg;
  const EncoderModel e;
  const double fs = 150.0;
  const int window = 15;
  EncoderRateEstimator est(e, window);
  const double bound = e.count_interval_rad() / (window / fs);  // one count over the window
  double max_err = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k / fs;
    const EncoderReading r = est.update(t, rate * t);
    if (k < window) {
      EXPECT_EQ(r.rate_radps, 0.0);
      continue;
    }
    max_err = std::max(max_err, std::abs(r.rate_radps - rate));
  }
  EXPECT_LE(max_err, bound * (1 + 1e-9));
  // With a 0.1 s window the quantisation bound is 0.72 °/s; over 1 s it is the thesis' order of
  // magnitude, 0.072 °/s (§2.1.3.4 quotes 0.07 °/s for its reference).
  EXPECT_NEAR(bound / kDeg, 0.72, 1e-9);
}

TEST(EncoderModel, ReverseRotationGivesNegativeRate) {
  const EncoderModel e;
  EncoderRateEstimator est(e, 150);
  EncoderReading r;
  const double rate = -kRidaRate_dps * kDeg;
  for (int k = 0; k <= 300; ++k) r = est.update(k / 150.0, rate * k / 150.0);
  EXPECT_NEAR(r.rate_radps, rate, e.count_interval_rad() / 1.0 + 1e-12);
  EXPECT_LT(r.counts, 0);
}

}  // namespace
// Why a white R undersells the encoder under the thesis' constant spin (docs/nav-results.md,
// branch reftilt): 281.25 deg/s at the filter's 0.1 s epochs is 390.625 counts per epoch, so
// the truncation error repeats every 8 epochs, while the spin (the frequency an x/y gyro bias
// shows at through a tilted reference axis) has a period of 12.8 epochs. Over their common
// period of 64 epochs the error's Fourier component at the spin frequency is exactly zero
// (the 8-periodic error has lines at k/8 per epoch only); a white error of the same variance,
// count^2 / 12, would have a mean square of N count^2 / 12 there.
TEST(EncoderModel, TruncationUnderTheThesisSpinHasNoErrorAtTheSpinFrequency) {
  const EncoderModel e;
  const double d = e.count_interval_rad();
  const double w = kRidaRate_dps * kDeg;
  const double epoch_s = 0.1;
  EXPECT_NEAR(w * epoch_s / d, 390.625, 1e-9);
  const int n = 64;
  const double spin_per_epoch = w * epoch_s / (2.0 * std::numbers::pi);  // 1/12.8 turn
  double re = 0.0, im = 0.0, power = 0.0;
  for (int k = 0; k < n; ++k) {
    const double theta = w * epoch_s * k + 0.3 * d;  // any start within a count
    const double err = e.angle_from_counts(e.counts(theta)) - theta;
    ASSERT_LE(err, 1e-12);
    ASSERT_GT(err, -d - 1e-12);
    const double phase = 2.0 * std::numbers::pi * spin_per_epoch * k;
    re += err * std::cos(phase);
    im += err * std::sin(phase);
    power += err * err;
  }
  // Its variance is the white one's (8 levels equally spaced in a count: (1 - 1/64) d^2 / 12
  // about the mean) ...
  const double mean_sq = power / n;
  EXPECT_GT(mean_sq, d * d / 12.0);  // plus the -d/2 mean
  // ... but none of it is at the spin frequency (white: sqrt(n / 12) d = 2.3 d in magnitude).
  EXPECT_LT(std::hypot(re, im), 1e-9 * d * n);
}

namespace {
// The spin-frequency Fourier magnitude of the truncation error over 64 epochs of 0.1 s at the
// thesis rate (64 epochs = 5 turns: the whole sequence repeats), with the shaft off its
// commanded angle by `error`, in counts (x epochs).
double spin_component_counts(const StepperPositionError& error) {
  const EncoderModel e;
  const double d = e.count_interval_rad();
  const double w = kRidaRate_dps * kDeg;
  const int n = 64;
  const double spin_per_epoch = w * 0.1 / (2.0 * std::numbers::pi);
  double re = 0.0, im = 0.0;
  for (int k = 0; k < n; ++k) {
    const double commanded = w * 0.1 * k;
    const double shaft = commanded + error.error_rad(commanded) + 0.3 * d;
    const double err = e.angle_from_counts(e.counts(shaft)) - shaft;
    const double phase = 2.0 * std::numbers::pi * spin_per_epoch * k;
    re += err * std::cos(phase);
    im += err * std::sin(phase);
  }
  return std::hypot(re, im) / d;
}
}  // namespace

// With the stepper's position error (nav/stepper_position_error.hpp) the encoder reads a shaft
// whose angle at the epochs is no longer 390.625 counts apart: its once-per-revolution part
// moves the truncation's 8-epoch pattern at the spin frequency, and the error gains a component
// there -- the frequency at which the x/y gyro bias shows through the tilted residual axis.
// The per-step parts (100, 200, 400 per revolution) do not: at 5000 microsteps/s they advance
// by 13/16, 5/8 and 1/4 of a cycle per epoch, periodic with the truncation, so the error stays
// off the spin frequency (docs/nav-results.md, branch stepper).
TEST(EncoderModel, TruncationUnderAStepperPositionErrorHasErrorAtTheSpinFrequency) {
  const double quarter_spec = 0.25 * kStepperStopPositionAccuracy_deg * kDeg;
  const double none = spin_component_counts(StepperPositionError());
  EXPECT_LT(none, 1e-9 * 64);
  const double per_rev =
      spin_component_counts(StepperPositionError({{1, quarter_spec, quarter_spec}}));
  RecordProperty("per_rev_counts", std::to_string(per_rev));
  // White: sqrt(64 / 12) = 2.3 counts.
  EXPECT_GT(per_rev, 0.3) << "once per revolution";
  const double per_step = spin_component_counts(StepperPositionError(
      {{100, quarter_spec, 0.0}, {200, 0.0, quarter_spec}, {400, quarter_spec, quarter_spec}}));
  EXPECT_LT(per_step, 1e-9 * 64) << "per step only";
  // A drawn unit has all of them, so the component is there.
  int with_component = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const double c = spin_component_counts(StepperPositionError::draw(seed));
    RecordProperty("drawn_" + std::to_string(seed), std::to_string(c));
    if (c > 0.05) ++with_component;
  }
  EXPECT_GE(with_component, 8);
}

}  // namespace ridanet::nav
