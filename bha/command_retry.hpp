// The sender's side of one motor command over the radio: a command, or the motor's verdict on
// it, can be lost on the way like any packet (BENCHMARKS.md section 10: the navigator's R-IDA
// command lost in a Fast DDS kill/restart storm, never accepted). The same signed command (same
// id, same tag) is sent again until a relayed motor status names it: accepted (the first copy
// or a repeat, bha/command_auth.hpp: the motor runs it once) or rejected. Re-sends wait
// `first_wait_ns`, then twice as long each time up to `max_wait_ns`, each wait stretched by a
// random factor in [1, random_factor]; after `give_up_ns` (the caller's deadline: a rotation
// that would end after the stop is of no use) it is abandoned.
#pragma once

#include <cstdint>
#include <optional>
#include <random>

#include <ridanet/types.hpp>

namespace ridanet::bha {

struct CommandRetryParams {
  // The motor publishes its status on every verdict and once a second, the BHA bridge relays
  // it on every change and once a second (services/motor/main.cpp, bha_bridge.cpp): twice that
  // period plus the string's round trip covers a lost verdict status.
  std::int64_t first_wait_ns = 2'000'000'000;
  std::int64_t max_wait_ns = 16'000'000'000;
  // Each wait is drawn in [w, random_factor * w]: RFC 7252 (CoAP) 4.8's ACK_RANDOM_FACTOR, 1.5,
  // for the same problem (confirmable messages on a lossy constrained network). CoAP draws only
  // the first wait; here every wait is drawn, because waits of exactly 2, 4, 8 s kept every copy
  // at one phase of a periodic outage: in a kill/restart storm of one relay every 2 s, all four
  // copies left the surface 30-100 ms after a kill and died at the killed hop (BENCHMARKS.md
  // section 10). 1.0 gives the fixed schedule.
  double random_factor = 1.5;
};

class CommandRetry {
 public:
  enum class Outcome { pending, accepted, rejected, abandoned, none };

  explicit CommandRetry(CommandRetryParams p = {}) : p_(p) {}

  // A new command (signed) was sent at `now_ns`; it replaces any earlier one still pending. The
  // waits' random factors come from a generator seeded by the command id: a run replays.
  void sent(const MotorCommand& c, std::int64_t now_ns, std::int64_t give_up_ns);
  // A motor status relayed from the BHA: accepted or rejected when it names the pending command.
  Outcome on_status(const MotorStatus& s);
  // The copy to send again at `now_ns`, if one is due.
  std::optional<MotorCommand> due(std::int64_t now_ns);
  // The caller gives the pending command up (its rotation would no longer fit).
  void abandon();
  // When due() next has something to do (INT64_MAX: nothing pending).
  [[nodiscard]] std::int64_t next_due_ns() const;

  [[nodiscard]] Outcome outcome() const { return outcome_; }
  [[nodiscard]] std::uint32_t resends() const { return resends_; }
  [[nodiscard]] std::uint32_t acknowledged() const { return acknowledged_; }
  [[nodiscard]] std::uint32_t abandoned() const { return abandoned_; }

 private:
  [[nodiscard]] std::int64_t drawn(std::int64_t wait_ns);

  CommandRetryParams p_;
  std::mt19937_64 rng_;
  std::optional<MotorCommand> pending_;
  std::int64_t next_ns_ = 0, wait_ns_ = 0, give_up_ns_ = 0;
  Outcome outcome_ = Outcome::none;
  std::uint32_t resends_ = 0, acknowledged_ = 0, abandoned_ = 0;
};

}  // namespace ridanet::bha
