// ridanet-motor as a process on the bus: a command sent twice (the navigator re-sends one whose
// verdict it has not seen, bha/command_retry.hpp) is acknowledged twice and run once. Runs
// inside its own network namespace (tests/bus/netns_exec.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <mutex>

#include "bha/command_auth.hpp"
#include "services/bus/participant.hpp"
#include "services/kit/endpoints.hpp"
#include "services/topics.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/fresh_dir.hpp"

using namespace ridanet;
using namespace std::chrono_literals;
using test_support::ChildProcess;
using test_support::slurp_file;

namespace {

const std::string kMotor = std::string(RIDANET_BIN_DIR) + "/ridanet-motor";
constexpr double kPi = 3.14159265358979323846;
// The thesis' R-IDA rate (281.25 °/s), for 0.5 s: 140.625° of shaft.
constexpr double kRate_radps = 281.25 * kPi / 180.0;
constexpr double kDuration_s = 0.5;

struct Seen {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<MotorStatus> statuses;
  double angle_rad = 0.0;
  uint64_t encoder_time_ns = 0;
};

}  // namespace

TEST(Motor, ACommandSentTwiceIsAcknowledgedTwiceAndRunOnce) {
  const auto dir = test_support::fresh_dir("ridanet_motor_twice");
  const auto key = bha::generate_command_key();
  bha::write_command_key_file((dir / "motor.key").string(), key);
  auto p = bus::Participant::create(bus::Vendor::cyclonedds, 0);
  Seen seen;
  bus::Reader<MotorStatus>::Handlers hs;
  hs.on_data = [&](const MotorStatus& s, const bus::SampleInfo&) {
    std::lock_guard lk(seen.mu);
    seen.statuses.push_back(s);
    seen.cv.notify_all();
  };
  auto status_in = kit::open_reader(*p, topics::bha_motor_status, std::move(hs));
  bus::Reader<EncoderSample>::Handlers he;
  he.on_data = [&](const EncoderSample& e, const bus::SampleInfo&) {
    std::lock_guard lk(seen.mu);
    seen.angle_rad = e.angle_rad;
    seen.encoder_time_ns = e.sample_time_ns;
    seen.cv.notify_all();
  };
  auto encoder_in = kit::open_reader(*p, topics::bha_encoder, std::move(he));
  auto cmd_out = kit::open_writer(*p, topics::bha_motor_cmd);
  ChildProcess motor(
      {kMotor, "--run-dir", dir.string(), "--dds", "cyclonedds", "--autostart-after-s", "0"},
      (dir / "motor.log").string());
  ASSERT_TRUE(cmd_out.wait_for_readers(1, std::chrono::steady_clock::now() + 20s))
      << slurp_file((dir / "motor.log").string());
  const auto wait = [&](auto pred, std::chrono::seconds within) {
    std::unique_lock lk(seen.mu);
    return seen.cv.wait_for(lk, within, [&] { return pred(); });
  };
  ASSERT_TRUE(wait([&] { return seen.encoder_time_ns > 0; }, 10s)) << "no encoder samples";

  MotorCommand c{};
  c.motor_id = 1;
  c.command_id = 7;
  c.mode = MotorMode::MOTOR_CONSTANT_RATE;
  c.rate_radps = kRate_radps;
  c.duration_s = kDuration_s;
  bha::sign_command(key, c);
  const auto verdicts_for = [&](uint32_t id) {
    std::size_t n = 0;
    for (const auto& s : seen.statuses)
      n += s.last_command_id == id && s.last_verdict == MotorVerdict::VERDICT_ACCEPTED ? 1 : 0;
    return n;
  };
  cmd_out.write(c);
  ASSERT_TRUE(wait([&] { return verdicts_for(7) >= 1; }, 10s))
      << slurp_file((dir / "motor.log").string());
  uint64_t accepted_at_ns = 0;
  {
    std::lock_guard lk(seen.mu);
    accepted_at_ns = seen.statuses.back().time_ns;
  }
  // The rotation done (its encoder past the end), the same command again: a re-send.
  ASSERT_TRUE(
      wait([&] { return seen.encoder_time_ns > accepted_at_ns + uint64_t{1'000'000'000}; }, 10s));
  double angle_after_one = 0.0;
  std::size_t statuses_before = 0;
  {
    std::lock_guard lk(seen.mu);
    angle_after_one = seen.angle_rad;
    statuses_before = seen.statuses.size();
  }
  EXPECT_NEAR(angle_after_one, kRate_radps * kDuration_s, 1e-6) << "one rotation";
  cmd_out.write(c);
  // Its verdict: accepted again (acknowledged), and the counters say it was not run: accepted
  // stays 1, no replay rejection.
  ASSERT_TRUE(wait(
      [&] {
        for (std::size_t i = statuses_before; i < seen.statuses.size(); ++i)
          if (seen.statuses[i].time_ns > accepted_at_ns + uint64_t{1'000'000'000} &&
              seen.statuses[i].last_command_id == 7 &&
              (seen.statuses[i].last_verdict != MotorVerdict::VERDICT_ACCEPTED ||
               seen.statuses[i].rejected_replay > 0))
            return true;
        return slurp_file((dir / "motor.log").string()).find("not run again") != std::string::npos;
      },
      10s))
      << slurp_file((dir / "motor.log").string());
  // The next status after the copy's rotation would have ended (the motor reports once a
  // second): the shaft has not turned again.
  uint64_t copy_seen_ns = 0;
  {
    std::lock_guard lk(seen.mu);
    copy_seen_ns = seen.encoder_time_ns;
  }
  ASSERT_TRUE(wait(
      [&] {
        return seen.statuses.back().time_ns > copy_seen_ns + uint64_t{1'000'000'000} &&
               seen.encoder_time_ns > copy_seen_ns + uint64_t{1'000'000'000};
      },
      10s));
  std::lock_guard lk(seen.mu);
  const auto& last = seen.statuses.back();
  EXPECT_EQ(last.last_command_id, 7u);
  EXPECT_EQ(last.last_verdict, MotorVerdict::VERDICT_ACCEPTED) << "the copy was not acknowledged";
  EXPECT_EQ(last.accepted, 1u);
  EXPECT_EQ(last.rejected_replay, 0u);
  EXPECT_NEAR(seen.angle_rad, angle_after_one, 1e-9) << "the motor ran the command twice";
  motor.signal(SIGTERM);
  EXPECT_TRUE(motor.wait_exit(10s));
}
