// The navigator's re-send of an unacknowledged motor command (bha/command_retry.hpp), and the
// motor's side (bha/command_auth.hpp): a command whose first copy is lost is sent again, the
// same signed bytes, until a relayed status names it; the motor runs it once however many
// copies arrive.
#include <gtest/gtest.h>

#include <cmath>

#include "bha/command_auth.hpp"
#include "bha/command_retry.hpp"

using namespace ridanet;
using namespace ridanet::bha;

namespace {

constexpr std::int64_t kS = 1'000'000'000;

CommandKey key() {
  CommandKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(7 * i);
  return k;
}

MotorCommand rida(std::uint32_t id) {
  MotorCommand c{};
  c.motor_id = 1;
  c.command_id = id;
  c.mode = MotorMode::MOTOR_CONSTANT_RATE;
  c.rate_radps = 281.25 * M_PI / 180.0;  // the thesis' R-IDA rate
  c.duration_s = 60.0;
  c.issued_time_ns = 120 * static_cast<std::uint64_t>(kS);
  sign_command(key(), c);
  return c;
}

MotorStatus status_after(CommandVerifier& v, const MotorCommand& c) {
  MotorStatus s{};
  s.motor_id = 1;
  const auto verdict = v.verify(c);
  s.last_command_id = c.command_id;
  s.last_verdict = verdict.verdict;
  s.accepted = v.counts().accepted;
  return s;
}

}  // namespace

TEST(CommandRetry, ALostCommandIsSentAgainUntilTheMotorAcceptsItAndRunsOnce) {
  CommandRetry retry;
  CommandVerifier motor(key(), 1);
  const auto c = rida(12000);
  retry.sent(c, 0, 60 * kS);  // the first copy is lost on the downlink
  EXPECT_FALSE(retry.due(1 * kS).has_value()) << "sent again before the status could return";
  auto again = retry.due(2 * kS);
  ASSERT_TRUE(again.has_value()) << "an unacknowledged command was not sent again";
  EXPECT_EQ(again->command_id, c.command_id);
  EXPECT_EQ(again->auth_tag, c.auth_tag) << "the re-send must be the same signed command";
  // This copy arrives and is accepted, but its status is lost too: one more copy at 6 s.
  const auto first_verdict = motor.verify(*again);
  EXPECT_EQ(first_verdict.verdict, MotorVerdict::VERDICT_ACCEPTED);
  EXPECT_FALSE(first_verdict.repeat);
  EXPECT_FALSE(retry.due(5 * kS).has_value());
  again = retry.due(6 * kS);
  ASSERT_TRUE(again.has_value());
  const auto s = status_after(motor, *again);
  EXPECT_EQ(s.last_verdict, MotorVerdict::VERDICT_ACCEPTED) << "a copy must be acknowledged";
  EXPECT_EQ(motor.counts().accepted, 1u) << "the motor must run one command once";
  EXPECT_EQ(motor.counts().repeated, 1u);
  EXPECT_EQ(motor.counts().rejected_replay, 0u);
  EXPECT_EQ(retry.on_status(s), CommandRetry::Outcome::accepted);
  EXPECT_FALSE(retry.due(100 * kS).has_value()) << "sent again after it was accepted";
  EXPECT_EQ(retry.resends(), 2u);
  EXPECT_EQ(retry.next_due_ns(), std::numeric_limits<std::int64_t>::max());
}

TEST(CommandRetry, BacksOffAndGivesUpAtTheDeadline) {
  CommandRetry retry;
  retry.sent(rida(5), 0, 40 * kS);
  std::vector<std::int64_t> at;
  for (std::int64_t t = 0; t <= 100 * kS; t += kS / 10)
    if (retry.due(t)) at.push_back(t);
  // 2, then 4, 8, 16 (the cap) s apart: 2, 6, 14, 30 s; the next (46 s) is past the deadline.
  EXPECT_EQ(at, (std::vector<std::int64_t>{2 * kS, 6 * kS, 14 * kS, 30 * kS}));
  EXPECT_EQ(retry.outcome(), CommandRetry::Outcome::abandoned);
  EXPECT_EQ(retry.abandoned(), 1u);
  // Given up by the caller (the rig's schedule): nothing more is sent.
  retry.sent(rida(6), 200 * kS, 260 * kS);
  retry.abandon();
  EXPECT_FALSE(retry.due(210 * kS).has_value());
  EXPECT_EQ(retry.abandoned(), 2u);
}

TEST(CommandRetry, ARejectionStopsTheResendsAndOtherCommandsStatusesAreIgnored) {
  CommandRetry retry;
  CommandVerifier motor(key(), 1, MotorLimits{}, 20u);  // it has accepted 20 already
  const auto c = rida(9);
  retry.sent(c, 0, 60 * kS);
  MotorStatus other{};
  other.last_command_id = 20;
  other.last_verdict = MotorVerdict::VERDICT_ACCEPTED;
  EXPECT_EQ(retry.on_status(other), CommandRetry::Outcome::pending);
  EXPECT_EQ(retry.on_status(status_after(motor, c)), CommandRetry::Outcome::rejected);
  EXPECT_FALSE(retry.due(10 * kS).has_value());
}
