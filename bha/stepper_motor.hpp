// The R-IDA stepper controller (thesis §2.1.3.2, App. A: PK245M 0.9 deg motor, CMD2112P driver
// at 16 microsteps of 0.05625 deg, SCX-11 controller) as a clock-free engine: the caller gives
// it commands with their model time and asks for the motion at any time at or after them.
//
// Kinematics are deterministic trapezoids at the acceleration limit: every command starts from
// the angle and rate the motor has at that instant and ramps from there, so a command preempts
// the running one without a rate jump (|d rate/dt| <= max_accel_radps2 always, rate continuous).
//   stop            ramp down and rest on the first microstep at or beyond the natural stopping
//                   point (a stepper holds on a pulse position); never speeds up.
//   constant rate   ramp to rate_radps, hold it until command time + duration_s, then stop as
//                   above. From rest this turns exactly rate * duration (the ramp-up deficit
//                   equals the ramp-down surplus), rounded up to a whole microstep.
//   reciprocating   come to rest on a microstep (as stop), then swings of N = round(amplitude /
//                   microstep) microsteps: +N in the direction of rate_radps and -N back, each at
//                   up to |rate_radps|; whole cycles until the first cycle end at or after command
//                   time + duration_s (at least one). Ends exactly on the start microstep.
//   step            move by round(step_rad / microstep) microsteps from the microstep position at
//                   the command time, at up to |rate_radps|, and rest there.
// angle_rad is the smooth motion (the rotor filters the microstep staircase); microstep_count is
// the driver's pulse position, floor(angle / microstep) (1e-6 microstep tolerance for rounding).
// Commands out of range (bha/motor_limits.hpp) are rejected and change nothing.
//
// Encoder view: the US Digital E5 on the back shaft, nav/encoder_model.hpp (1250 CPR x 4 = 5000
// counts/rev). A microstep is 0.05625 / 0.072 = 25/32 of a count, so rest positions fall on a
// 1/32-count grid; the encoder's first edge sits 1/64 count from the motor's zero by default,
// which keeps every rest position 1/64 count away from a count edge: counts at rest never
// flicker by rounding (93.75 rev = 468750 counts exactly).
#pragma once

#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <ridanet/types.hpp>

#include "bha/motor_limits.hpp"
#include "nav/encoder_model.hpp"

namespace ridanet::bha {

inline constexpr double kDefaultEncoderPhase_rad =
    2.0 * std::numbers::pi / nav::kEncoderCountsPerRev / 64.0;

struct MotorState {
  std::int64_t time_ns = 0;
  double angle_rad = 0.0;  // accumulated, not wrapped
  double rate_radps = 0.0;
  double accel_radps2 = 0.0;
  std::int64_t microstep_count = 0;
  // The running command's mode while its motion lasts; MOTOR_STOP once it has come to rest.
  MotorMode mode = MotorMode::MOTOR_STOP;
  std::uint32_t command_id = 0;  // of the command being executed (0 before any)
};

struct CommandOutcome {
  bool accepted = false;
  std::string problem;  // why it was rejected
};

class StepperMotor {
 public:
  // Throws std::invalid_argument for non-positive limits or an encoder phase outside one count.
  explicit StepperMotor(MotorLimits limits = {},
                        double encoder_phase_rad = kDefaultEncoderPhase_rad);

  // Executes cmd from t_ns on (preempting what runs). Throws std::invalid_argument when t_ns
  // lies before the previous command's time (commands come in time order).
  CommandOutcome command(const MotorCommand& cmd, std::int64_t t_ns);

  // The motion at t_ns; before the first command the motor rests at angle 0.
  [[nodiscard]] MotorState state_at(std::int64_t t_ns) const;

  [[nodiscard]] std::int64_t encoder_counts(std::int64_t t_ns) const;
  // An encoder sample as the motor controller publishes it: counts at t_ns, angle from counts,
  // rate from the count difference over the window [t_ns - window_ns, t_ns] (window clipped at
  // 0; rate 0 when the window is empty).
  [[nodiscard]] EncoderSample encoder_sample(std::int64_t t_ns, std::int64_t window_ns,
                                             std::uint32_t motor_id,
                                             std::uint32_t sequence_number) const;

  [[nodiscard]] const MotorLimits& limits() const { return limits_; }
  [[nodiscard]] const nav::EncoderModel& encoder() const { return encoder_; }
  // Time at which the current command's motion ends (rest afterwards), in ns.
  [[nodiscard]] std::int64_t motion_end_ns() const;

 private:
  // Constant acceleration a for dur_s from (x0, v0), starting t0_s after the plan's origin.
  struct Phase {
    double t0_s = 0.0;
    double dur_s = 0.0;
    double x0 = 0.0;
    double v0 = 0.0;
    double a = 0.0;
  };
  // Everything one command does, relative to its origin: lead-in phases, then `cycles`
  // repetitions of a periodic block (reciprocating) offset by cycle_x0, then rest at rest_x.
  struct Plan {
    std::int64_t origin_ns = 0;
    MotorMode mode = MotorMode::MOTOR_STOP;
    std::uint32_t command_id = 0;
    std::vector<Phase> lead;
    double lead_end_s = 0.0;
    std::vector<Phase> cycle;
    double period_s = 0.0;
    std::int64_t cycles = 0;
    double cycle_x0 = 0.0;
    double rest_x = 0.0;
    [[nodiscard]] double end_s() const {
      return lead_end_s + period_s * static_cast<double>(cycles);
    }
  };

  [[nodiscard]] MotorState evaluate(const Plan& plan, std::int64_t t_ns) const;

  MotorLimits limits_;
  nav::EncoderModel encoder_;
  std::vector<Plan> plans_;  // in time order; each runs until the next one's origin
};

}  // namespace ridanet::bha
