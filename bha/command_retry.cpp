#include "bha/command_retry.hpp"

#include <algorithm>
#include <limits>

namespace ridanet::bha {

void CommandRetry::sent(const MotorCommand& c, std::int64_t now_ns, std::int64_t give_up_ns) {
  if (pending_) ++abandoned_;  // superseded before any verdict came back
  pending_ = c;
  rng_.seed(c.command_id);
  wait_ns_ = p_.first_wait_ns;
  next_ns_ = now_ns + drawn(wait_ns_);
  give_up_ns_ = give_up_ns;
  outcome_ = Outcome::pending;
}

CommandRetry::Outcome CommandRetry::on_status(const MotorStatus& s) {
  if (!pending_ || s.last_command_id != pending_->command_id) return outcome_;
  if (s.last_verdict == MotorVerdict::VERDICT_ACCEPTED) {
    outcome_ = Outcome::accepted;
    ++acknowledged_;
  } else if (s.last_verdict == MotorVerdict::VERDICT_REJECTED_AUTH ||
             s.last_verdict == MotorVerdict::VERDICT_REJECTED_REPLAY ||
             s.last_verdict == MotorVerdict::VERDICT_REJECTED_RANGE) {
    outcome_ = Outcome::rejected;  // sending it again would be rejected again
  } else {
    return outcome_;
  }
  pending_.reset();
  return outcome_;
}

std::optional<MotorCommand> CommandRetry::due(std::int64_t now_ns) {
  if (!pending_) return std::nullopt;
  if (now_ns >= give_up_ns_) {
    pending_.reset();
    outcome_ = Outcome::abandoned;
    ++abandoned_;
    return std::nullopt;
  }
  if (now_ns < next_ns_) return std::nullopt;
  wait_ns_ = std::min(2 * wait_ns_, p_.max_wait_ns);
  next_ns_ = now_ns + drawn(wait_ns_);
  ++resends_;
  return pending_;
}

std::int64_t CommandRetry::drawn(std::int64_t wait_ns) {
  if (!(p_.random_factor > 1.0)) return wait_ns;
  // 53 random bits as a fraction in [0, 1): the same on every standard library, unlike
  // uniform_real_distribution.
  const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  return static_cast<std::int64_t>(static_cast<double>(wait_ns) *
                                   (1.0 + (p_.random_factor - 1.0) * u));
}

void CommandRetry::abandon() {
  if (!pending_) return;
  pending_.reset();
  outcome_ = Outcome::abandoned;
  ++abandoned_;
}

std::int64_t CommandRetry::next_due_ns() const {
  if (!pending_) return std::numeric_limits<std::int64_t>::max();
  return std::min(next_ns_, give_up_ns_);
}

}  // namespace ridanet::bha
