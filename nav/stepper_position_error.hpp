// The position error of the R-IDA table's stepper motor: the shaft does not sit exactly at the
// commanded angle, and its error is a fixed, non-accumulative function of the commanded angle,
// periodic over a revolution.
//
// Size (sourced): Oriental Motor, the thesis motor's maker, states the stop position accuracy
// of its stepping motors as "within +/-3 minutes (0.05 deg) with no load", measured one step at
// a time over 360 deg from an arbitrary stop position as the width between the largest (+) and
// (-) deviations (Oriental Motor glossary, "Stop Position Accuracy",
// https://orientalmotor.eu/it/tech/glossary/sa23). JEMA defines positional accuracy as half that
// width (https://www.pulsemotor.com/global/Engineering/Glossary/positional_accuracy.html), so
// max - min of the error over a revolution is at most 2 x 0.05 deg = 0.1 deg. (MinebeaMitsumi
// states +/-5 % of the step angle, +/-0.045 deg for a 0.9 deg motor: the same order.) The figure
// is Oriental's general one, not a PK245M-01BA datasheet value; none was found.
//
// Pattern (assumed; no measured curve of the thesis unit exists): the sources name the
// stator/rotor's mechanical accuracy and the winding's variation as the causes, and a
// microstep driver's positions "bunch together" within each full step (Geckodrive, "Accuracy
// and Resolution", https://www.geckodrive.com/support/accuracy-and-resolution). The error is
// therefore drawn, per unit, as Fourier harmonics of the shaft angle at
//   1 and 2 per revolution        (stator/rotor geometry: eccentricity, ovality),
//   100 and 200 per revolution    (the two-phase electrical cycle of 4 full steps, 3.6 deg, and
//                                  its second harmonic: phase current / winding imbalance),
//   400 per revolution            (each 0.9 deg full step: microstep non-linearity, detent),
// with independent N(0, 1) cosine and sine coefficients, then scaled so that its width over a
// revolution is a fraction u ~ U(0, 1) of the catalogue's 0.1 deg (a unit anywhere within its
// specification), and measured from the commanded angle 0 (the shaft's position at power-up is
// the table's zero: error(0) = 0).
//
// The error is a static (no-load, at rest) figure. At 281.25 deg/s the 400-per-revolution part
// is at 312.5 Hz and the 100-per-revolution part at 78 Hz; the rotor and table inertia filter
// them (their motion above the drive's natural frequency is smaller than the static pattern), so
// applying the static pattern at speed overstates the high-frequency part: an upper bound.
#pragma once

#include <cstdint>
#include <vector>

namespace ridanet::nav {

// Oriental Motor glossary "Stop Position Accuracy": +/-3 arcmin = +/-0.05 deg (no load).
inline constexpr double kStepperStopPositionAccuracy_deg = 0.05;

struct StepperHarmonic {
  int per_rev = 1;       // cycles per shaft revolution (>= 1)
  double cos_rad = 0.0;  // coefficient of cos(per_rev theta)
  double sin_rad = 0.0;  // coefficient of sin(per_rev theta)
};

class StepperPositionError {
 public:
  // No error.
  StepperPositionError() = default;
  // error(theta) = sum_h c_h cos(h theta) + s_h sin(h theta) - (the same at theta = 0).
  // Throws std::invalid_argument for a harmonic with per_rev < 1 or a non-finite coefficient.
  explicit StepperPositionError(std::vector<StepperHarmonic> harmonics);

  // One unit's error drawn from `seed` (the pattern and scaling of the file comment); the width
  // over a revolution is at most width_rad (default: the catalogue's 2 x 0.05 deg).
  static StepperPositionError draw(std::uint64_t seed, double width_rad = -1.0);
  // The harmonics drawn (1, 2, 100, 200, 400 per revolution).
  static std::vector<int> drawn_harmonics();

  bool empty() const { return harmonics_.empty(); }
  const std::vector<StepperHarmonic>& harmonics() const { return harmonics_; }

  struct Value {
    double error_rad = 0.0;  // true shaft angle - commanded angle
    double slope = 0.0;      // d error / d theta
    double curvature = 0.0;  // d^2 error / d theta^2 (1/rad)
  };
  // At commanded shaft angle theta (accumulated, any number of turns).
  Value at(double commanded_angle_rad) const;
  // The error alone (cheaper than at(); exactly 0 at the commanded 0, where a table holds).
  double error_rad(double commanded_angle_rad) const;
  // An upper bound on max - min of the error over a revolution: a grid search (64 points per
  // period of a 400-per-revolution harmonic) plus what the curvature allows between points.
  double width_bound_rad() const;

 private:
  std::vector<StepperHarmonic> harmonics_;
  double offset_rad_ = 0.0;  // the raw sum at theta = 0
};

}  // namespace ridanet::nav
