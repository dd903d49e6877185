// ridanet-motor: the R-IDA stepper controller and its quadrature encoder at the BHA. It takes
// commands on bha/motor_cmd, checks each (HMAC-SHA256 tag under the run's key, a strictly
// increasing command id, the motor's limits: bha/command_auth.hpp) and executes the accepted
// ones (bha/stepper_motor.hpp); a rejected command is counted by reason and never moves the
// motor. It publishes bha/encoder at 150 Hz of model time on the capsule's sensor grid (counts
// as the 1250-CPR encoder measures them; angle and rate as the controller drives the shaft,
// which is what the capsule on it follows) and bha/motor_status on every verdict and once a
// second.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>

#include "bha/command_auth.hpp"
#include "bha/stepper_motor.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/service_run.hpp"

using namespace ridanet;

namespace {

// The capsule's sensor rate (thesis §2.1.3.4): the encoder is sampled on the same instants.
constexpr double kEncoderRate_hz = 150.0;
constexpr int64_t kStatusPeriod_ns = 1'000'000'000;

struct Options {
  kit::ServiceOptions service;
  std::string run_dir = ".";
  std::string key_file;
  uint32_t motor_id = 1;
};

int64_t instant_ns(uint64_t k) {
  return std::llround(static_cast<double>(k) * 1e9 / kEncoderRate_hz);
}

// The replay counter survives a restart of the controller: the last accepted command id and its
// tag (so a re-send of it is still acknowledged, not run) are kept in RUN_DIR/motor.last_command
// (written whole, then renamed into place).
struct LastAccepted {
  std::optional<uint32_t> id;
  std::optional<uint64_t> tag;
};

LastAccepted load_last_accepted(const std::filesystem::path& p) {
  std::ifstream f(p);
  LastAccepted l;
  uint32_t id = 0;
  if (!(f >> id)) return l;
  l.id = id;
  uint64_t tag = 0;
  if (f >> std::hex >> tag) l.tag = tag;
  return l;
}

void store_last_accepted(const std::filesystem::path& p, uint32_t id, uint64_t tag) {
  const auto tmp = p.string() + ".tmp";
  std::ofstream(tmp) << id << " " << fmt::format("{:016x}", tag) << "\n";
  std::filesystem::rename(tmp, p);
}

int run(const Options& o, kit::ServiceRun& svc) {
  const std::filesystem::path dir(o.run_dir);
  const auto key_path = o.key_file.empty() ? (dir / "motor.key").string() : o.key_file;
  const auto counter_path = dir / "motor.last_command";
  const auto last_accepted = load_last_accepted(counter_path);
  if (last_accepted.id)
    fmt::print(stderr,
               "ridanet-motor: commands must be newer than {} (accepted before a restart)\n",
               *last_accepted.id);
  bha::CommandVerifier verifier(bha::load_command_key_file(key_path), o.motor_id,
                                bha::MotorLimits{}, last_accepted.id, last_accepted.tag);
  bha::StepperMotor motor;
  auto& p = svc.participant();
  std::mutex mu;
  std::deque<MotorCommand> inbox;
  bus::Reader<MotorCommand>::Handlers hc;
  hc.on_data = [&](const MotorCommand& c, const bus::SampleInfo&) {
    if (c.motor_id != o.motor_id) return;
    {
      std::lock_guard lk(mu);
      inbox.push_back(c);
    }
    svc.wake();
  };
  auto cmd_in = kit::open_reader(p, topics::bha_motor_cmd, std::move(hc));
  auto encoder_out = kit::open_writer(p, topics::bha_encoder);
  auto status_out = kit::open_writer(p, topics::bha_motor_status);

  MotorStatus status;
  status.motor_id = o.motor_id;
  const auto clock = svc.wait_for_start();
  if (!clock) return 0;
  const int64_t t0 = std::max<int64_t>(0, clock->now());
  auto k = static_cast<uint64_t>(std::ceil(static_cast<double>(t0) * kEncoderRate_hz * 1e-9));
  uint32_t seq = 0;
  int64_t next_status_mono = 0;
  int64_t last_command_t = 0;
  const auto publish_status = [&](int64_t t_ns) {
    const auto st = motor.state_at(t_ns);
    status.time_ns = static_cast<uint64_t>(t_ns);
    status.mode = st.mode;
    status.angle_rad = st.angle_rad;
    status.rate_radps = st.rate_radps;
    const auto& c = verifier.counts();
    status.accepted = c.accepted;
    status.rejected_auth = c.rejected_auth;
    status.rejected_replay = c.rejected_replay;
    status.rejected_range = c.rejected_range;
    status_out.write(status);
    next_status_mono = kit::monotonic_ns() + kStatusPeriod_ns;
  };
  while (!svc.stopping()) {
    const int64_t now = clock->now();
    std::deque<MotorCommand> cmds;
    {
      std::lock_guard lk(mu);
      cmds.swap(inbox);
    }
    for (const auto& c : cmds) {
      // A command takes effect at the next encoder instant not yet published: the motion the
      // capsule already sampled is never rewritten.
      const int64_t t = std::max({instant_ns(k), last_command_t, int64_t{0}});
      const auto v = verifier.verify(c);
      status.last_command_id = c.command_id;
      status.last_verdict = v.verdict;
      if (v.repeat) {
        // Acknowledged again (its status below), not run again: one rotation per command.
        fmt::print(stderr, "ridanet-motor: {}\n", v.reason);
      } else if (v.verdict == MotorVerdict::VERDICT_ACCEPTED) {
        const auto outcome = motor.command(c, t);
        last_command_t = t;
        store_last_accepted(counter_path, c.command_id, c.auth_tag);
        fmt::print(stderr, "ridanet-motor: command {} accepted at {:.3f} s{}\n", c.command_id,
                   static_cast<double>(t) * 1e-9,
                   outcome.accepted ? "" : " but not executable: " + outcome.problem);
      } else {
        fmt::print(stderr, "ridanet-motor: command {} rejected: {}\n", c.command_id, v.reason);
      }
      publish_status(t);
    }
    // The encoder up to now (no later: the capsule reads it as the shaft's present).
    while (instant_ns(k) <= now) {
      const int64_t t = instant_ns(k);
      auto e =
          motor.encoder_sample(t, static_cast<int64_t>(1e9 / kEncoderRate_hz), o.motor_id, seq++);
      const auto st = motor.state_at(t);
      e.angle_rad = st.angle_rad;
      e.rate_radps = st.rate_radps;
      e.mode = st.mode;
      encoder_out.write(e);
      ++k;
    }
    if (kit::monotonic_ns() >= next_status_mono) publish_status(instant_ns(k));
    svc.sleep_until(std::min(clock->monotonic_for(instant_ns(k)), next_status_mono));
  }
  const auto& c = verifier.counts();
  fmt::print(stderr,
             "ridanet-motor: accepted {} (and {} copies of them, not run again), rejected auth {} "
             "replay {} range {}\n",
             c.accepted, c.repeated, c.rejected_auth, c.rejected_replay, c.rejected_range);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ridanet-motor: the R-IDA stepper controller and encoder at the BHA"};
  Options o;
  kit::add_service_options(app, o.service);
  app.add_option("--run-dir", o.run_dir, "Run folder (its motor.key is the default key)")
      ->capture_default_str();
  app.add_option("--key", o.key_file, "Command key file (mode 0600)");
  app.add_option("--motor-id", o.motor_id)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  kit::ServiceRun svc("ridanet-motor");
  try {
    svc.start(o.service);
    return run(o, svc);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "ridanet-motor: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "ridanet-motor: error: {}\n", e.what());
    return 1;
  }
}
