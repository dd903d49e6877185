// What the R-IDA stepper may be asked to do, and the range check of a MotorCommand against it.
// Both the motor controller (bha/stepper_motor.hpp) and the command verifier
// (bha/command_auth.hpp) apply the same check.
//
// Command fields by mode (angles and rates signed, right-handed about the spin axis):
//   MOTOR_STOP            ramp down and hold; other fields ignored (but must be finite)
//   MOTOR_CONSTANT_RATE   rate_radps (|rate| <= max), duration_s in (0, max_duration]
//   MOTOR_RECIPROCATING   rate_radps (0 < |rate| <= max; its sign is the first swing's
//                         direction), amplitude_rad in [one microstep, max_angle],
//                         duration_s in (0, max_duration]
//   MOTOR_STEP            step_rad (at least one microstep, |step| <= max_angle), moved at up to
//                         |rate_radps| (0 < |rate| <= max)
// A rate above the limit is rejected, not clamped: a command that cannot be executed as written
// is refused and the motor keeps doing what it did.
#pragma once

#include <numbers>
#include <optional>
#include <string>

#include <ridanet/types.hpp>

#include "nav/rida_table.hpp"

namespace ridanet::bha {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;
// Stepper geometry from nav/rida_table.hpp (thesis App. A): 0.9 deg full step, 16 microsteps.
inline constexpr double kMicrostep_rad = nav::kStepperMicrostep_deg * kDegToRad;
inline constexpr double kFullStep_rad = nav::kStepperFullStep_deg * kDegToRad;

struct MotorLimits {
  // The capsule's gyro range, 600 deg/s (Memsense IMU, thesis §2.1.3.1): spinning faster
  // saturates the gyro the R-IDA update relies on. (The SCX-11/CMD2112P pulse rate is not the
  // binding limit.)
  double max_rate_radps = 600.0 * kDegToRad;
  // A parameter, not a thesis figure (the thesis gives no ramp): 10 rad/s^2 reaches the R-IDA
  // rate of 281.25 deg/s in 0.49 s.
  double max_accel_radps2 = 10.0;
  // Parameters: longest single run (the thesis' runs last 2 minutes; connection stops about 2
  // minutes), and the largest step or swing (100 revolutions).
  double max_duration_s = 3600.0;
  double max_angle_rad = 100.0 * 2.0 * std::numbers::pi;
};

// Why the command cannot be executed within limits ("rate_radps = 11.0 exceeds the limit
// 10.47 rad/s (600 deg/s)"), or nothing when it can.
std::optional<std::string> check_motor_command(const MotorCommand& cmd, const MotorLimits& limits);

}  // namespace ridanet::bha
