// Authenticated motor commands: HMAC-SHA256 (RFC 2104, FIPS 180-4; OpenSSL libcrypto) over a
// canonical serialization of a MotorCommand, truncated to 64 bits into its auth_tag.
//
// Canonical bytes (little-endian, 77 bytes): the domain-separation prefix
// "ridanet/motor-command/v1" and a NUL (25 bytes, so a tag for a command can never be a valid
// tag for another message under the same key), then motor_id u32, command_id u32, mode u32,
// rate_radps f64, amplitude_rad f64, step_rad f64, duration_s f64 (IEEE-754 bits), issued_time_ns
// u64. Every field except auth_tag is covered.
//
// auth_tag = the leftmost 64 bits of the HMAC (RFC 2104 §5 truncation), read big-endian: the
// tag printed in hex equals the first 16 hex digits of the HMAC.
//
// Why 64 bits is enough here. RFC 2104 §5 allows truncation to the leftmost t bits with
// t >= max(80, L/2) in general; NIST SP 800-107 Rev. 1 §5.3.4 accepts truncated tags of at
// least 32 bits where the number of verification attempts is limited, the chance of a forgery
// being 2^-t per attempt (no offline attack: the key is 256 bits). A
// forger must put each guess through the radio chain: 802.15.4 at 250 kb/s carries at most a
// few hundred 127-byte frames per second even with no other traffic, and the downlink shares
// it with the uplink stream. At 1000 guesses per second for 10 years (3e11 attempts) the chance
// of one accepted forgery is 3e11 / 2^64 = 1.7e-8. A guess also burns no replay state (a
// rejected command never moves the counter), so forging cannot deny service beyond the airtime
// it takes.
//
// Key: 32 random bytes (RAND_bytes), stored as 64 hex digits and a newline in a file created
// with mode 0600; a key file readable or writable by group or others is refused.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <ridanet/types.hpp>

#include "bha/motor_limits.hpp"

namespace ridanet::bha {

inline constexpr std::string_view kCommandAuthDomain = "ridanet/motor-command/v1";
inline constexpr std::size_t kCommandKeyBytes = 32;
inline constexpr std::size_t kCanonicalCommandBytes = 25 + 4 * 3 + 8 * 4 + 8;

using Sha256Digest = std::array<std::uint8_t, 32>;

struct CommandKey {
  std::array<std::uint8_t, kCommandKeyBytes> bytes{};
};

// Key file problems: "<path>: <what is wrong> (<what to do>)".
class KeyFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// HMAC-SHA256 of message under key (any key length, RFC 2104). Throws std::runtime_error if
// libcrypto fails.
Sha256Digest hmac_sha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> message);

std::vector<std::uint8_t> canonical_command_bytes(const MotorCommand& cmd);
std::uint64_t command_tag(const CommandKey& key, const MotorCommand& cmd);
// Sets cmd.auth_tag.
void sign_command(const CommandKey& key, MotorCommand& cmd);

// 32 bytes from RAND_bytes; throws std::runtime_error if the generator fails.
CommandKey generate_command_key();
// Creates path with mode 0600 (fails if it exists: a key is never silently replaced) and writes
// the key as hex. Throws KeyFileError.
void write_command_key_file(const std::string& path, const CommandKey& key);
// Throws KeyFileError naming the file and what is wrong: missing, not a regular file, readable
// or writable by group/others (with the mode and the chmod to fix it), not 64 hex digits.
CommandKey load_command_key_file(const std::string& path);

struct VerifierCounts {
  std::uint32_t accepted = 0;
  std::uint32_t rejected_auth = 0;
  std::uint32_t rejected_replay = 0;
  std::uint32_t rejected_range = 0;
  std::uint32_t repeated = 0;  // copies of the last accepted command, acknowledged, not run
};

struct Verification {
  MotorVerdict verdict = MotorVerdict::VERDICT_NONE;
  std::string reason;  // empty when accepted
  // Accepted as a copy of the last accepted command (a re-send whose first copy, or whose
  // verdict, the radio lost): acknowledged again, never run again.
  bool repeat = false;
};

// Checks, in this order: tag (constant-time compare) and motor id -> rejected_auth; command_id
// strictly greater than the last accepted one -> rejected_replay; the range check of
// bha/motor_limits.hpp -> rejected_range. Only an accepted command moves the replay counter.
// The counter lives in memory: a controller that restarts must restore last_accepted_id (e.g.
// from its log) or a recorded command could be replayed once.
class CommandVerifier {
 public:
  // `last_accepted_tag`: the tag of the command `last_accepted_id` names, so that a re-send of
  // it is still acknowledged after a restart.
  CommandVerifier(const CommandKey& key, std::uint32_t motor_id, MotorLimits limits = {},
                  std::optional<std::uint32_t> last_accepted_id = std::nullopt,
                  std::optional<std::uint64_t> last_accepted_tag = std::nullopt);

  Verification verify(const MotorCommand& cmd);

  [[nodiscard]] const VerifierCounts& counts() const { return counts_; }
  [[nodiscard]] std::optional<std::uint32_t> last_accepted_id() const { return last_accepted_; }
  [[nodiscard]] std::optional<std::uint64_t> last_accepted_tag() const {
    return last_accepted_tag_;
  }
  [[nodiscard]] MotorVerdict last_verdict() const { return last_verdict_; }
  [[nodiscard]] std::uint32_t last_command_id() const { return last_command_id_; }

 private:
  CommandKey key_;
  std::uint32_t motor_id_;
  MotorLimits limits_;
  std::optional<std::uint32_t> last_accepted_;
  std::optional<std::uint64_t> last_accepted_tag_;
  VerifierCounts counts_;
  MotorVerdict last_verdict_ = MotorVerdict::VERDICT_NONE;
  std::uint32_t last_command_id_ = 0;
};

}  // namespace ridanet::bha
