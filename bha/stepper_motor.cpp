#include "bha/stepper_motor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace ridanet::bha {

namespace {

constexpr double kMicrostepTolerance = 1e-6;  // of a microstep, for floating-point rounding

double sign_of(double v) {
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

std::int64_t microsteps_of(double angle_rad) {
  return static_cast<std::int64_t>(std::floor(angle_rad / kMicrostep_rad + kMicrostepTolerance));
}

// The microstep at or beyond x in direction dir (nearest one when dir is 0).
double snap_to_microstep(double x, double dir) {
  const double m = x / kMicrostep_rad;
  double k = 0.0;
  if (dir > 0.0) {
    k = std::ceil(m - kMicrostepTolerance);
  } else if (dir < 0.0) {
    k = std::floor(m + kMicrostepTolerance);
  } else {
    k = std::round(m);
  }
  return k * kMicrostep_rad;
}

// Appends constant-acceleration phases while tracking time, angle and rate.
struct PlanBuilder {
  double accel = 0.0;       // magnitude of every ramp
  double rate_limit = 0.0;  // for the creep onto a microstep from rest
  double t = 0.0, x = 0.0, v = 0.0;
  std::vector<std::array<double, 5>> phases;  // t0, dur, x0, v0, a

  void push(double dur, double a) {
    if (!(dur > 0.0)) return;
    phases.push_back({t, dur, x, v, a});
    x += v * dur + 0.5 * a * dur * dur;
    v += a * dur;
    t += dur;
  }
  // Ramp to v_target, for at most max_dur seconds.
  void ramp_to(double v_target, double max_dur = INFINITY) {
    const double dv = v_target - v;
    if (dv == 0.0) return;
    const double dur = std::abs(dv) / accel;
    if (dur <= max_dur) {
      push(dur, sign_of(dv) * accel);
      v = v_target;  // exact, not v + a dur
    } else {
      push(max_dur, sign_of(dv) * accel);
    }
  }
  void cruise(double dur) { push(dur, 0.0); }

  // Time-optimal move to rest exactly at target with |rate| <= vmax (vmax > 0).
  void move_to(double target, double vmax) {
    double d = target - x;
    if (v != 0.0) {
      const bool toward = d != 0.0 && sign_of(v) == sign_of(d);
      const double stop = v * v / (2.0 * accel);
      if (!toward || stop > std::abs(d) * (1.0 + 1e-9) + 1e-12) {
        ramp_to(0.0);  // would overshoot or points away: stop first, then come back
        d = target - x;
      }
    }
    if (d != 0.0) {
      const double s = sign_of(d);
      const double dist = std::abs(d);
      const double u = std::abs(v);
      const double peak = u <= vmax ? std::min(vmax, std::sqrt(accel * dist + 0.5 * u * u)) : vmax;
      const double d1 = std::abs(peak * peak - u * u) / (2.0 * accel);
      const double d3 = peak * peak / (2.0 * accel);
      ramp_to(s * peak);
      const double rest = dist - d1 - d3;
      if (rest > 0.0) cruise(rest / peak);
      ramp_to(0.0);
    }
    x = target;
    v = 0.0;
  }

  // Ramp down to rest on a microstep; never faster than now.
  void stop() {
    if (v == 0.0 && snap_to_microstep(x, 0.0) == x) return;
    const double natural = x + v * std::abs(v) / (2.0 * accel);
    move_to(snap_to_microstep(natural, sign_of(v)), v != 0.0 ? std::abs(v) : rate_limit);
  }
};

}  // namespace

StepperMotor::StepperMotor(MotorLimits limits, double encoder_phase_rad)
    : limits_(limits), encoder_(nav::kEncoderCountsPerRev, encoder_phase_rad) {
  if (!(limits.max_rate_radps > 0.0 && limits.max_accel_radps2 > 0.0 &&
        limits.max_duration_s > 0.0 && limits.max_angle_rad > 0.0) ||
      !std::isfinite(limits.max_rate_radps) || !std::isfinite(limits.max_accel_radps2)) {
    throw std::invalid_argument(
        "stepper_motor: MotorLimits must all be finite and > 0 (max_rate_radps, "
        "max_accel_radps2, max_duration_s, max_angle_rad)");
  }
}

CommandOutcome StepperMotor::command(const MotorCommand& cmd, std::int64_t t_ns) {
  if (!plans_.empty() && t_ns < plans_.back().origin_ns) {
    throw std::invalid_argument(fmt::format(
        "stepper_motor: command {} at t = {} ns comes before the previous command at {} ns",
        cmd.command_id, t_ns, plans_.back().origin_ns));
  }
  if (auto problem = check_motor_command(cmd, limits_)) return {false, *problem};

  const MotorState now = state_at(t_ns);
  PlanBuilder b;
  b.accel = limits_.max_accel_radps2;
  b.rate_limit = limits_.max_rate_radps;
  b.x = now.angle_rad;
  b.v = now.rate_radps;

  Plan plan;
  plan.origin_ns = t_ns;
  plan.mode = cmd.mode;
  plan.command_id = cmd.command_id;
  std::vector<std::array<double, 5>> cycle;
  double period = 0.0;
  std::int64_t cycles = 0;
  double cycle_x0 = 0.0;
  switch (cmd.mode) {
    case MotorMode::MOTOR_STOP:
      b.stop();
      break;
    case MotorMode::MOTOR_CONSTANT_RATE: {
      const double ramp_s = std::abs(cmd.rate_radps - b.v) / b.accel;
      b.ramp_to(cmd.rate_radps, cmd.duration_s);
      if (ramp_s < cmd.duration_s) b.cruise(cmd.duration_s - ramp_s);
      b.stop();
      break;
    }
    case MotorMode::MOTOR_RECIPROCATING: {
      b.stop();
      cycle_x0 = b.x;
      PlanBuilder c;
      c.accel = b.accel;
      c.rate_limit = b.rate_limit;
      const double n = std::round(cmd.amplitude_rad / kMicrostep_rad);
      c.move_to(sign_of(cmd.rate_radps) * n * kMicrostep_rad, std::abs(cmd.rate_radps));
      c.move_to(0.0, std::abs(cmd.rate_radps));
      cycle = std::move(c.phases);
      period = c.t;
      const double left = cmd.duration_s - b.t;
      cycles =
          std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(left / period - 1e-12)));
      break;
    }
    case MotorMode::MOTOR_STEP: {
      const double n = std::round(cmd.step_rad / kMicrostep_rad);
      const double start = static_cast<double>(now.microstep_count) * kMicrostep_rad;
      b.move_to(start + n * kMicrostep_rad, std::abs(cmd.rate_radps));
      break;
    }
  }
  for (const auto& p : b.phases) plan.lead.push_back({p[0], p[1], p[2], p[3], p[4]});
  plan.lead_end_s = b.t;
  for (const auto& p : cycle) plan.cycle.push_back({p[0], p[1], p[2], p[3], p[4]});
  plan.period_s = period;
  plan.cycles = cycles;
  plan.cycle_x0 = cycle_x0;
  plan.rest_x = b.x;
  // A command at the same instant as the previous one replaces it.
  if (!plans_.empty() && plans_.back().origin_ns == t_ns) plans_.pop_back();
  plans_.push_back(std::move(plan));
  return {true, {}};
}

MotorState StepperMotor::evaluate(const Plan& plan, std::int64_t t_ns) const {
  MotorState s;
  s.time_ns = t_ns;
  s.command_id = plan.command_id;
  const double tau = static_cast<double>(t_ns - plan.origin_ns) * 1e-9;
  const auto at = [&](const std::vector<Phase>& phases, double u, double offset) {
    // Last phase starting at or before u.
    auto it = std::upper_bound(phases.begin(), phases.end(), u,
                               [](double val, const Phase& p) { return val < p.t0_s; });
    const Phase& p = *(it == phases.begin() ? it : it - 1);
    const double dt = std::clamp(u - p.t0_s, 0.0, p.dur_s);
    s.angle_rad = offset + p.x0 + p.v0 * dt + 0.5 * p.a * dt * dt;
    s.rate_radps = p.v0 + p.a * dt;
    s.accel_radps2 = p.a;
  };
  const double cycles_end = plan.end_s();
  if (tau < plan.lead_end_s && !plan.lead.empty()) {
    at(plan.lead, tau, 0.0);
    s.mode = plan.mode;
  } else if (plan.cycles > 0 && tau < cycles_end && !plan.cycle.empty()) {
    const double since = tau - plan.lead_end_s;
    const double k =
        std::min(std::floor(since / plan.period_s), static_cast<double>(plan.cycles - 1));
    at(plan.cycle, since - k * plan.period_s, plan.cycle_x0);
    s.mode = plan.mode;
  } else {
    s.angle_rad = plan.rest_x;
    s.mode = MotorMode::MOTOR_STOP;
  }
  s.microstep_count = microsteps_of(s.angle_rad);
  return s;
}

MotorState StepperMotor::state_at(std::int64_t t_ns) const {
  auto it = std::upper_bound(plans_.begin(), plans_.end(), t_ns,
                             [](std::int64_t t, const Plan& p) { return t < p.origin_ns; });
  if (it == plans_.begin()) {
    MotorState rest;
    rest.time_ns = t_ns;
    return rest;
  }
  return evaluate(*(it - 1), t_ns);
}

std::int64_t StepperMotor::motion_end_ns() const {
  if (plans_.empty()) return 0;
  const Plan& p = plans_.back();
  return p.origin_ns + static_cast<std::int64_t>(std::ceil(p.end_s() * 1e9));
}

std::int64_t StepperMotor::encoder_counts(std::int64_t t_ns) const {
  return encoder_.counts(state_at(t_ns).angle_rad);
}

EncoderSample StepperMotor::encoder_sample(std::int64_t t_ns, std::int64_t window_ns,
                                           std::uint32_t motor_id,
                                           std::uint32_t sequence_number) const {
  const MotorState s = state_at(t_ns);
  EncoderSample e;
  e.motor_id = motor_id;
  e.sequence_number = sequence_number;
  e.sample_time_ns = static_cast<std::uint64_t>(std::max<std::int64_t>(t_ns, 0));
  e.counts = encoder_.counts(s.angle_rad);
  e.angle_rad = encoder_.angle_from_counts(e.counts);
  const std::int64_t from = std::max<std::int64_t>(0, t_ns - std::max<std::int64_t>(window_ns, 0));
  if (t_ns > from) {
    const std::int64_t before = encoder_counts(from);
    e.rate_radps = static_cast<double>(e.counts - before) * encoder_.count_interval_rad() /
                   (static_cast<double>(t_ns - from) * 1e-9);
  }
  e.mode = s.mode;
  return e;
}

}  // namespace ridanet::bha
