#include "bha/motor_limits.hpp"

#include <cmath>

#include <fmt/format.h>

namespace ridanet::bha {

namespace {

std::string rate_text(double v) {
  return fmt::format("{:.6g} rad/s ({:.6g} deg/s)", v, v / kDegToRad);
}

std::optional<std::string> check_rate(const MotorCommand& c, const MotorLimits& l, bool nonzero) {
  if (std::abs(c.rate_radps) > l.max_rate_radps) {
    return fmt::format("rate_radps = {} exceeds the limit {}", rate_text(c.rate_radps),
                       rate_text(l.max_rate_radps));
  }
  if (nonzero && c.rate_radps == 0.0)
    return std::string("rate_radps must be non-zero in this mode");
  return std::nullopt;
}

std::optional<std::string> check_duration(const MotorCommand& c, const MotorLimits& l) {
  if (!(c.duration_s > 0.0 && c.duration_s <= l.max_duration_s)) {
    return fmt::format("duration_s = {} is outside (0, {}] s", c.duration_s, l.max_duration_s);
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> check_motor_command(const MotorCommand& c, const MotorLimits& l) {
  const struct {
    const char* name;
    double value;
  } fields[] = {{"rate_radps", c.rate_radps},
                {"amplitude_rad", c.amplitude_rad},
                {"step_rad", c.step_rad},
                {"duration_s", c.duration_s}};
  for (const auto& f : fields) {
    if (!std::isfinite(f.value)) return fmt::format("{} = {} is not finite", f.name, f.value);
  }
  switch (c.mode) {
    case MotorMode::MOTOR_STOP:
      return std::nullopt;
    case MotorMode::MOTOR_CONSTANT_RATE:
      if (auto p = check_rate(c, l, false)) return p;
      return check_duration(c, l);
    case MotorMode::MOTOR_RECIPROCATING:
      if (auto p = check_rate(c, l, true)) return p;
      if (!(std::round(c.amplitude_rad / kMicrostep_rad) >= 1.0 &&
            c.amplitude_rad <= l.max_angle_rad)) {
        return fmt::format("amplitude_rad = {} is outside [one microstep = {:.6g}, {}] rad",
                           c.amplitude_rad, kMicrostep_rad, l.max_angle_rad);
      }
      return check_duration(c, l);
    case MotorMode::MOTOR_STEP:
      if (auto p = check_rate(c, l, true)) return p;
      if (!(std::abs(std::round(c.step_rad / kMicrostep_rad)) >= 1.0 &&
            std::abs(c.step_rad) <= l.max_angle_rad)) {
        return fmt::format("|step_rad| = {} is outside [one microstep = {:.6g}, {}] rad",
                           std::abs(c.step_rad), kMicrostep_rad, l.max_angle_rad);
      }
      return std::nullopt;
  }
  return fmt::format("mode = {} is not a MotorMode (0..3)", static_cast<std::uint32_t>(c.mode));
}

}  // namespace ridanet::bha
