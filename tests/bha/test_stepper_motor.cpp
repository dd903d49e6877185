// The stepper controller against the thesis' numbers (281.25 deg/s = 5000 microsteps/s; a 120 s
// R-IDA run turns 33750 deg = 93.75 rev; 5000 encoder counts/rev) and against a second,
// independent implementation of the same trapezoids: nav::RidaTable's run and move profiles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "bha/motor_limits.hpp"
#include "bha/stepper_motor.hpp"
#include "nav/rida_table.hpp"

namespace {

using namespace ridanet;
using namespace ridanet::bha;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::int64_t kSec = 1'000'000'000;

MotorCommand constant_rate(std::uint32_t id, double rate_dps, double duration_s) {
  MotorCommand c;
  c.command_id = id;
  c.mode = MotorMode::MOTOR_CONSTANT_RATE;
  c.rate_radps = rate_dps * kDeg;
  c.duration_s = duration_s;
  return c;
}
MotorCommand reciprocating(std::uint32_t id, double rate_dps, double amplitude_deg,
                           double duration_s) {
  MotorCommand c;
  c.command_id = id;
  c.mode = MotorMode::MOTOR_RECIPROCATING;
  c.rate_radps = rate_dps * kDeg;
  c.amplitude_rad = amplitude_deg * kDeg;
  c.duration_s = duration_s;
  return c;
}
MotorCommand step(std::uint32_t id, double step_deg, double rate_dps) {
  MotorCommand c;
  c.command_id = id;
  c.mode = MotorMode::MOTOR_STEP;
  c.step_rad = step_deg * kDeg;
  c.rate_radps = rate_dps * kDeg;
  return c;
}
MotorCommand stop(std::uint32_t id) {
  MotorCommand c;
  c.command_id = id;
  c.mode = MotorMode::MOTOR_STOP;
  return c;
}

TEST(StepperMotor, ConstantsAreTheThesisOnes) {
  EXPECT_DOUBLE_EQ(kMicrostep_rad / kDeg, 0.05625);
  EXPECT_DOUBLE_EQ(kFullStep_rad / kMicrostep_rad, 16.0);
  EXPECT_EQ(nav::kEncoderCountsPerRev, 5000);
}

TEST(StepperMotor, RidaRateIs5000MicrostepsPerSecond) {
  StepperMotor m;
  ASSERT_TRUE(m.command(constant_rate(1, 281.25, 120.0), 0).accepted);
  const MotorState a = m.state_at(60 * kSec);
  EXPECT_NEAR(a.rate_radps / kDeg, 281.25, 1e-9);
  EXPECT_NEAR(a.rate_radps / kMicrostep_rad, 5000.0, 1e-9);
  EXPECT_EQ(a.accel_radps2, 0.0);
  EXPECT_EQ(a.mode, MotorMode::MOTOR_CONSTANT_RATE);
  EXPECT_EQ(m.state_at(61 * kSec).microstep_count - a.microstep_count, 5000);
}

TEST(StepperMotor, A120SecondRidaRunTurns33750Degrees) {
  StepperMotor m;
  ASSERT_TRUE(m.command(constant_rate(1, 281.25, 120.0), 0).accepted);
  const MotorState end = m.state_at(125 * kSec);
  EXPECT_NEAR(end.angle_rad / kDeg, 33750.0, 1e-9);
  EXPECT_NEAR(end.angle_rad / (2.0 * std::numbers::pi), 93.75, 1e-12);
  EXPECT_EQ(end.microstep_count, 600000);           // 33750 / 0.05625
  EXPECT_EQ(m.encoder_counts(125 * kSec), 468750);  // 93.75 rev x 5000 counts/rev
  EXPECT_EQ(end.rate_radps, 0.0);
  EXPECT_EQ(end.mode, MotorMode::MOTOR_STOP);
  EXPECT_LT(m.motion_end_ns(), 121 * kSec);
}

TEST(StepperMotor, RunMatchesRidaTableTrapezoid) {
  // RidaTable's run lasts duration_s including both ramps; ours ramps down after duration_s.
  const double a = MotorLimits{}.max_accel_radps2;
  const double rate = 281.25 * kDeg;
  nav::RidaTableConfig cfg;
  cfg.max_accel_radps2 = a;
  const nav::RidaTable table(cfg, {nav::ProfileSegment::run(rate, 120.0 + rate / a)});
  StepperMotor m;
  ASSERT_TRUE(m.command(constant_rate(1, 281.25, 120.0), 0).accepted);
  for (std::int64_t t = 0; t <= 121 * kSec; t += kSec / 7) {
    const double ts = static_cast<double>(t) * 1e-9;
    EXPECT_NEAR(m.state_at(t).angle_rad, table.angle_rad(ts), 1e-9) << ts;
    EXPECT_NEAR(m.state_at(t).rate_radps, table.rate_radps(ts), 1e-9) << ts;
  }
}

TEST(StepperMotor, ReciprocatingReturnsExactlyToTheStartCount) {
  StepperMotor m;
  ASSERT_TRUE(m.command(step(1, 123.75, 281.25), 0).accepted);  // 2200 microsteps away from 0
  const MotorState start = m.state_at(5 * kSec);
  ASSERT_EQ(start.microstep_count, 2200);
  const std::int64_t start_counts = m.encoder_counts(5 * kSec);
  ASSERT_TRUE(m.command(reciprocating(2, -281.25, 360.0, 20.0), 5 * kSec).accepted);
  std::int64_t lowest = start.microstep_count;
  for (std::int64_t t = 5 * kSec; t < 30 * kSec; t += kSec / 100) {
    lowest = std::min(lowest, m.state_at(t).microstep_count);
  }
  EXPECT_EQ(lowest, 2200 - 6400);  // one revolution CW first (negative rate), then back
  const std::int64_t end_t = m.motion_end_ns() + 1;
  const MotorState end = m.state_at(end_t);
  EXPECT_EQ(end.microstep_count, start.microstep_count);
  EXPECT_EQ(end.angle_rad, start.angle_rad);  // bit for bit
  EXPECT_EQ(m.encoder_counts(end_t), start_counts);
  EXPECT_EQ(end.mode, MotorMode::MOTOR_STOP);
  EXPECT_GE(end_t, 25 * kSec);  // whole cycles until at least command time + 20 s
}

TEST(StepperMotor, ReciprocatingMatchesRidaTableMoves) {
  const double a = MotorLimits{}.max_accel_radps2;
  const double rate = 281.25 * kDeg;
  nav::RidaTableConfig cfg;
  cfg.max_accel_radps2 = a;
  const nav::RidaTable table(cfg, nav::reciprocating_profile(3200, rate, 3));
  StepperMotor m;
  // Duration just below three periods: exactly three cycles.
  ASSERT_TRUE(m.command(reciprocating(1, 281.25, 180.0, table.duration_s() - 0.01), 0).accepted);
  EXPECT_NEAR(static_cast<double>(m.motion_end_ns()) * 1e-9, table.duration_s(), 1e-6);
  for (std::int64_t t = 0; t <= m.motion_end_ns(); t += kSec / 13) {
    const double ts = static_cast<double>(t) * 1e-9;
    EXPECT_NEAR(m.state_at(t).angle_rad, table.angle_rad(ts), 1e-9) << ts;
  }
  // At the end of every swing both rest on the same pulse position (RidaTable rounds, we floor;
  // at rest the two agree).
  double t_swing = 0.0;
  for (const auto& seg : nav::reciprocating_profile(3200, rate, 3)) {
    const double ramp = rate / a;
    t_swing += static_cast<double>(std::llabs(seg.microsteps)) * kMicrostep_rad / rate + ramp;
    const auto t = static_cast<std::int64_t>(std::llround(t_swing * 1e9)) + 1;
    EXPECT_EQ(m.state_at(t).microstep_count, table.microstep_count(static_cast<double>(t) * 1e-9))
        << t_swing;
  }
}

TEST(StepperMotor, RateAboveTheLimitIsRejectedAndChangesNothing) {
  StepperMotor m;
  ASSERT_TRUE(m.command(constant_rate(1, 281.25, 60.0), 0).accepted);
  const MotorState before = m.state_at(30 * kSec);
  const CommandOutcome r = m.command(constant_rate(2, 601.0, 10.0), 10 * kSec);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.problem.find("exceeds the limit"), std::string::npos) << r.problem;
  EXPECT_NE(r.problem.find("600 deg/s"), std::string::npos) << r.problem;
  const MotorState after = m.state_at(30 * kSec);
  EXPECT_EQ(after.angle_rad, before.angle_rad);
  EXPECT_EQ(after.command_id, 1u);
  // Exactly at the limit is accepted.
  EXPECT_TRUE(m.command(constant_rate(3, 600.0, 10.0), 40 * kSec).accepted);
}

TEST(StepperMotor, PreemptionRampsWithinTheAccelerationLimit) {
  const MotorLimits limits;
  StepperMotor m(limits);
  ASSERT_TRUE(m.command(constant_rate(1, 281.25, 60.0), 0).accepted);
  ASSERT_TRUE(m.command(constant_rate(2, -281.25, 60.0), 10 * kSec).accepted);   // reverse
  ASSERT_TRUE(m.command(step(3, -90.0, 100.0), 10 * kSec + kSec / 4).accepted);  // mid-ramp
  ASSERT_TRUE(m.command(stop(4), 12 * kSec).accepted);
  const std::int64_t dt = kSec / 1000;
  MotorState prev = m.state_at(9 * kSec);
  double worst = 0.0;
  for (std::int64_t t = 9 * kSec + dt; t < 20 * kSec; t += dt) {
    const MotorState s = m.state_at(t);
    const double accel = (s.rate_radps - prev.rate_radps) / 1e-3;
    worst = std::max(worst, std::abs(accel));
    EXPECT_LE(std::abs(s.accel_radps2), limits.max_accel_radps2);
    EXPECT_LE(std::abs(s.rate_radps), limits.max_rate_radps);
    EXPECT_LT(std::abs(s.angle_rad - prev.angle_rad), limits.max_rate_radps * 1e-3 + 1e-12);
    prev = s;
  }
  EXPECT_LE(worst, limits.max_accel_radps2 * (1.0 + 1e-6));
  EXPECT_GT(worst, 0.9 * limits.max_accel_radps2);  // it did ramp at the limit
  // At rest on a microstep after the stop.
  const MotorState end = m.state_at(20 * kSec);
  EXPECT_EQ(end.rate_radps, 0.0);
  EXPECT_NEAR(end.angle_rad / kMicrostep_rad, static_cast<double>(end.microstep_count), 1e-6);
}

TEST(StepperMotor, StopFromFullSpeedNeverSpeedsUpAndRestsOnAMicrostep) {
  StepperMotor m;
  ASSERT_TRUE(m.command(constant_rate(1, 281.25, 60.0), 0).accepted);
  const std::int64_t t_stop = 7 * kSec + 123'456'789;
  ASSERT_TRUE(m.command(stop(2), t_stop).accepted);
  const double v0 = m.state_at(t_stop).rate_radps;
  for (std::int64_t t = t_stop; t < t_stop + kSec; t += kSec / 500) {
    EXPECT_LE(m.state_at(t).rate_radps, v0 + 1e-12);
  }
  const MotorState end = m.state_at(t_stop + kSec);
  EXPECT_EQ(end.rate_radps, 0.0);
  EXPECT_EQ(end.mode, MotorMode::MOTOR_STOP);
  // Rest within one microstep beyond the natural stopping point v^2 / 2a.
  const double natural =
      m.state_at(t_stop).angle_rad + v0 * v0 / (2.0 * MotorLimits{}.max_accel_radps2);
  EXPECT_GE(end.angle_rad, natural - 1e-9);
  EXPECT_LT(end.angle_rad, natural + kMicrostep_rad);
  EXPECT_NEAR(end.angle_rad / kMicrostep_rad, std::round(end.angle_rad / kMicrostep_rad), 1e-9);
}

TEST(StepperMotor, StepsAreWholeMicrostepsAndOneRevolutionIs5000Counts) {
  StepperMotor m;
  ASSERT_TRUE(m.command(step(1, 0.9, 10.0), 0).accepted);  // one full step
  EXPECT_EQ(m.state_at(kSec).microstep_count, 16);
  ASSERT_TRUE(m.command(step(2, -360.0, 281.25), kSec).accepted);
  const std::int64_t c0 = m.encoder_counts(kSec);
  EXPECT_EQ(m.state_at(4 * kSec).microstep_count, 16 - 6400);
  EXPECT_EQ(m.encoder_counts(4 * kSec) - c0, -5000);
  const EncoderSample e = m.encoder_sample(4 * kSec, kSec / 10, 7, 99);
  EXPECT_EQ(e.counts, m.encoder_counts(4 * kSec));
  EXPECT_EQ(e.motor_id, 7u);
  EXPECT_EQ(e.sequence_number, 99u);
  EXPECT_EQ(e.rate_radps, 0.0);
  EXPECT_NEAR(e.angle_rad, static_cast<double>(e.counts) * 2.0 * std::numbers::pi / 5000, 1e-12);
}

TEST(StepperMotor, EncoderRateDuringTheRunIsTheRidaRateWithinOneCount) {
  StepperMotor m;
  ASSERT_TRUE(m.command(constant_rate(1, 281.25, 120.0), 0).accepted);
  const EncoderSample e = m.encoder_sample(50 * kSec, kSec / 10, 1, 0);
  // Quantisation: at most one count (0.072 deg) over the 0.1 s window.
  EXPECT_NEAR(e.rate_radps / kDeg, 281.25, 0.072 / 0.1 + 1e-9);
  EXPECT_EQ(e.mode, MotorMode::MOTOR_CONSTANT_RATE);
}

TEST(StepperMotor, BadCommandsAreRejectedWithTheField) {
  StepperMotor m;
  auto c = constant_rate(1, 100.0, 0.0);
  EXPECT_NE(m.command(c, 0).problem.find("duration_s"), std::string::npos);
  c = constant_rate(1, NAN, 10.0);
  EXPECT_NE(m.command(c, 0).problem.find("not finite"), std::string::npos);
  c = step(1, 0.01, 100.0);  // below half a microstep
  EXPECT_NE(m.command(c, 0).problem.find("step_rad"), std::string::npos);
  c = reciprocating(1, 0.0, 90.0, 10.0);
  EXPECT_NE(m.command(c, 0).problem.find("non-zero"), std::string::npos);
  c.mode = static_cast<MotorMode>(9);
  EXPECT_NE(m.command(c, 0).problem.find("not a MotorMode"), std::string::npos);
  EXPECT_EQ(m.state_at(kSec).command_id, 0u);
  ASSERT_TRUE(m.command(stop(2), 5 * kSec).accepted);
  EXPECT_THROW(m.command(stop(3), 4 * kSec), std::invalid_argument);
}

}  // namespace
