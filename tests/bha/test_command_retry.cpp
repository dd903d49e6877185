// The navigator's re-send of an unacknowledged motor command (bha/command_retry.hpp), and the
// motor's side (bha/command_auth.hpp): a command whose first copy is lost is sent again, the
// same signed bytes, until a relayed status names it; the motor runs it once however many
// copies arrive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

// The fixed schedule (no random stretch), so that the times below are exact.
CommandRetryParams fixed() {
  CommandRetryParams p;
  p.random_factor = 1.0;
  return p;
}

TEST(CommandRetry, ALostCommandIsSentAgainUntilTheMotorAcceptsItAndRunsOnce) {
  CommandRetry retry(fixed());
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
  CommandRetry retry(fixed());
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

namespace {

// When copies of command `id`, first sent at `t0_ns`, are due over `span_ns` (polled every ms).
std::vector<std::int64_t> schedule(std::uint32_t id, std::int64_t t0_ns, std::int64_t span_ns,
                                   CommandRetryParams p = {}) {
  CommandRetry retry(p);
  retry.sent(rida(id), t0_ns, t0_ns + span_ns);
  std::vector<std::int64_t> at;
  for (std::int64_t t = t0_ns; t < t0_ns + span_ns; t += kS / 1000)
    if (retry.due(t)) at.push_back(t);
  return at;
}

}  // namespace

TEST(CommandRetry, EachWaitIsStretchedByCoapsRandomFactorAndARunReplays) {
  // RFC 7252 4.8: ACK_RANDOM_FACTOR 1.5 on a 2 s ACK_TIMEOUT, doubling; here every wait.
  for (std::uint32_t id = 1; id <= 50; ++id) {
    const auto at = schedule(id, 0, 40 * kS);
    ASSERT_GE(at.size(), 3u) << "command " << id;
    std::int64_t prev = 0, w = 2 * kS;
    for (const auto t : at) {
      EXPECT_GE(t - prev, w) << "command " << id << ": a wait shorter than its base";
      EXPECT_LE(t - prev, w + w / 2 + kS / 1000) << "command " << id << ": beyond 1.5 times";
      prev = t;
      w = std::min<std::int64_t>(2 * w, 16 * kS);
    }
    EXPECT_EQ(at, schedule(id, 0, 40 * kS)) << "the same command must repeat its schedule";
  }
  EXPECT_NE(schedule(1, 0, 40 * kS), schedule(2, 0, 40 * kS));
}

TEST(CommandRetry, CopiesDoNotKeepThePhaseOfAPeriodicOutage) {
  // The Fast DDS storm of BENCHMARKS.md section 10: a relay killed every 2 s, each kill taking
  // what is sent in the next 150 ms. A command first sent 30 ms after a kill: on the fixed
  // schedule every copy (2, 6, 14, 30 s later) lands 30 ms after a kill too.
  const auto lost = [](std::int64_t t) { return t % (2 * kS) < 150'000'000; };
  const std::int64_t t0 = 40 * kS + 30'000'000;
  const auto fixed_at = schedule(4031, t0, 31 * kS, fixed());
  ASSERT_EQ(fixed_at.size(), 4u);
  for (const auto t : fixed_at) EXPECT_TRUE(lost(t)) << "the premise: in phase with the kills";
  int all_lost = 0;
  for (std::uint32_t id = 1; id <= 200; ++id) {
    const auto at = schedule(id, t0, 31 * kS);
    all_lost += std::all_of(at.begin(), at.end(), lost) ? 1 : 0;
  }
  // Each drawn copy lands in an outage with probability 0.075 or so: all of them, almost never.
  EXPECT_LE(all_lost, 2) << all_lost << " of 200 commands lost every copy";
}
