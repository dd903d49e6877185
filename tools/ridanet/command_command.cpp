// ridanet command RUN_DIR rida --rate-dps R --duration-s S [--key FILE]: sends a signed motor
// command into a running string (on surface/motor_cmd, down the relay chain to the motor) and
// waits for the motor's status, relayed up the chain to surface/motor_status, to confirm it.
// Exit 0 confirmed; 1 rejected (says why) or not confirmed in time; 2 bad input.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bha/command_auth.hpp"
#include "services/bus/participant.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/latest_by_key.hpp"
#include "tools/ridanet/commands.hpp"
#include "tools/ridanet/monitor_state.hpp"
#include "tools/ridanet/nav_view.hpp"

namespace ridanet::cli {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct CommandOptions {
  std::string run_dir;
  std::string action;
  double rate_dps = 281.25;
  double duration_s = 120.0;
  std::string key_file;
  std::string dds = "cyclonedds";
  int32_t domain = 0;
  uint32_t motor_id = 1;
  std::optional<uint32_t> command_id;
  double timeout_s = 30.0;
  bool tamper = false;
};

void run(const CommandOptions& o) {
  const fs::path dir(o.run_dir);
  if (!fs::is_directory(dir)) {
    fmt::print(stderr,
               "ridanet command: {}: not a run folder (give the folder `ridanet up` wrote)\n",
               o.run_dir);
    throw Exit{2};
  }
  const auto key_path = o.key_file.empty() ? (dir / "motor.key").string() : o.key_file;
  bha::CommandKey key;
  try {
    key = bha::load_command_key_file(key_path);
  } catch (const std::exception& e) {
    fmt::print(stderr, "ridanet command: {}\n", e.what());
    throw Exit{2};
  }
  const auto vendor = bus::parse_vendor(o.dds);
  if (!vendor) {
    fmt::print(stderr, "ridanet command: --dds '{}': use cyclonedds or fastdds\n", o.dds);
    throw Exit{2};
  }
  auto p = bus::Participant::create(*vendor, o.domain);
  kit::LatestByKey<MotorStatus> status([](const MotorStatus& s) { return s.motor_id; });
  bus::Reader<MotorStatus>::Handlers h;
  h.on_data = [&](const MotorStatus& s, const bus::SampleInfo&) {
    if (s.motor_id == o.motor_id) status.put(s);
  };
  auto status_in = kit::open_reader(*p, topics::surface_motor_status, std::move(h));
  auto cmd_out = kit::open_writer(*p, topics::surface_motor_cmd);
  // The surface relay must hear us before we speak (reliable, but not transient).
  if (!cmd_out.wait_for_readers(1, steady_clock::now() + seconds(10))) {
    fmt::print(stderr,
               "ridanet command: no surface relay reads surface/motor_cmd on domain {} ({}); "
               "is the string running?\n",
               o.domain, o.dds);
    throw Exit{1};
  }
  // The motor's last status tells which command id comes next (ids must increase).
  status.wait_until([&] { return status.get(o.motor_id).has_value(); },
                    steady_clock::now() + seconds(3));
  const auto before = status.get(o.motor_id);
  MotorCommand c;
  c.motor_id = o.motor_id;
  const auto wall_cs = static_cast<uint32_t>(
      duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count() / 10 %
      2000000000);
  c.command_id =
      o.command_id.value_or(std::max(before ? before->last_command_id + 1 : 1u, wall_cs));
  c.mode = o.rate_dps == 0.0 ? MotorMode::MOTOR_STOP : MotorMode::MOTOR_CONSTANT_RATE;
  c.rate_radps = o.rate_dps * kDeg;
  c.duration_s = o.duration_s;
  c.issued_time_ns = static_cast<uint64_t>(
      duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count());
  bha::sign_command(key, c);
  if (o.tamper) c.rate_radps *= 1.01;  // fault injection: a field changed after signing
  cmd_out.write(c);
  fmt::print(stderr, "ridanet command: sent command {} ({} °/s for {} s); waiting for the motor\n",
             c.command_id, o.rate_dps, o.duration_s);
  // The answer is the first status that has judged one more command than before, this one (a
  // replayed id equals the last one: only the count tells the new verdict from the old).
  const auto judged = [](const MotorStatus& s) {
    return uint64_t{s.accepted} + s.rejected_auth + s.rejected_replay + s.rejected_range;
  };
  const uint64_t judged_before = before ? judged(*before) : 0;
  const bool answered = status.wait_until(
      [&] {
        const auto s = status.get(o.motor_id);
        return s && judged(*s) > judged_before && s->last_command_id == c.command_id &&
               s->last_verdict != MotorVerdict::VERDICT_NONE;
      },
      steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(o.timeout_s)));
  if (!answered) {
    fmt::print(stderr,
               "ridanet command: not confirmed: no motor status for command {} reached the surface "
               "within {:.0f} s (the chain may have lost it; the motor's own log says whether it "
               "arrived)\n",
               c.command_id, o.timeout_s);
    throw Exit{1};
  }
  const auto s = *status.get(o.motor_id);
  if (s.last_verdict != MotorVerdict::VERDICT_ACCEPTED) {
    fmt::print(stderr, "ridanet command: command {} {}\n", c.command_id,
               motor_verdict_name(s.last_verdict));
    throw Exit{1};
  }
  fmt::print("command {} accepted by motor {}: {}\n", c.command_id, o.motor_id,
             render_motor_line(s));
}

}  // namespace

void add_command_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("command", "Send a signed motor command into a running string");
  static CommandOptions o;
  cmd->add_option("run_dir", o.run_dir, "The run folder (its motor.key signs the command)")
      ->required();
  cmd->add_option("action", o.action, "rida: rotate at --rate-dps for --duration-s (0 °/s: stop)")
      ->required()
      ->check(CLI::IsMember({"rida"}));
  cmd->add_option("--rate-dps", o.rate_dps, "Rotation rate (thesis R-IDA: 281.25)")
      ->capture_default_str();
  cmd->add_option("--duration-s", o.duration_s, "Rotation length")->capture_default_str();
  cmd->add_option("--key", o.key_file, "Key file (default: the run's own motor.key)");
  cmd->add_option("--dds", o.dds, "cyclonedds|fastdds")->capture_default_str();
  cmd->add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  cmd->add_option("--motor-id", o.motor_id)->capture_default_str();
  cmd->add_option("--command-id", o.command_id,
                  "Use this id (default: one above the motor's last); an id not above the last "
                  "accepted one is a replay and is rejected");
  cmd->add_option("--timeout-s", o.timeout_s, "How long to wait for the motor's confirmation")
      ->capture_default_str();
  cmd->add_flag("--tamper-after-signing", o.tamper,
                "Fault injection: change the rate after signing (the motor must reject it)");
  cmd->callback([] { run(o); });
}

}  // namespace ridanet::cli
