#include "bha/command_auth.hpp"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "bha/le_bytes.hpp"

namespace ridanet::bha {

namespace {

std::array<std::uint8_t, 8> tag_bytes(std::uint64_t tag) {
  std::array<std::uint8_t, 8> b{};
  for (std::size_t i = 0; i < 8; ++i) b[i] = static_cast<std::uint8_t>(tag >> (56 - 8 * i));
  return b;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Sha256Digest hmac_sha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> message) {
  Sha256Digest out{};
  unsigned int len = 0;
  // HMAC() copies a zero-length key fine but wants a non-null pointer.
  static const std::uint8_t kEmpty = 0;
  if (HMAC(EVP_sha256(), key.empty() ? &kEmpty : key.data(), static_cast<int>(key.size()),
           message.empty() ? &kEmpty : message.data(), message.size(), out.data(),
           &len) == nullptr ||
      len != out.size()) {
    throw std::runtime_error("command_auth: HMAC-SHA256 failed in libcrypto");
  }
  return out;
}

std::vector<std::uint8_t> canonical_command_bytes(const MotorCommand& cmd) {
  LeWriter w;
  for (char c : kCommandAuthDomain) w.put(static_cast<std::uint8_t>(c));
  w.put(std::uint8_t{0});
  w.put(cmd.motor_id);
  w.put(cmd.command_id);
  w.put(cmd.mode);
  w.put(cmd.rate_radps);
  w.put(cmd.amplitude_rad);
  w.put(cmd.step_rad);
  w.put(cmd.duration_s);
  w.put(cmd.issued_time_ns);
  return w.take();
}

std::uint64_t command_tag(const CommandKey& key, const MotorCommand& cmd) {
  const Sha256Digest mac = hmac_sha256(key.bytes, canonical_command_bytes(cmd));
  std::uint64_t tag = 0;
  for (std::size_t i = 0; i < 8; ++i) tag = (tag << 8) | mac[i];
  return tag;
}

void sign_command(const CommandKey& key, MotorCommand& cmd) {
  cmd.auth_tag = command_tag(key, cmd);
}

CommandKey generate_command_key() {
  CommandKey k;
  if (RAND_bytes(k.bytes.data(), static_cast<int>(k.bytes.size())) != 1) {
    throw std::runtime_error("command_auth: RAND_bytes failed (no entropy source?)");
  }
  return k;
}

void write_command_key_file(const std::string& path, const CommandKey& key) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    if (errno == EEXIST) {
      throw KeyFileError(fmt::format(
          "{}: key file exists already (a key is never replaced silently; remove it first)", path));
    }
    throw KeyFileError(fmt::format("{}: cannot create key file: {}", path, std::strerror(errno)));
  }
  // The umask can only remove bits; make sure of 0600 whatever it is.
  std::string text;
  for (std::uint8_t b : key.bytes) text += fmt::format("{:02x}", b);
  text += '\n';
  const bool ok = ::fchmod(fd, 0600) == 0 &&
                  ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  OPENSSL_cleanse(text.data(), text.size());
  if (!ok) {
    ::unlink(path.c_str());
    throw KeyFileError(fmt::format("{}: cannot write key file: {}", path, std::strerror(err)));
  }
}

CommandKey load_command_key_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    throw KeyFileError(
        fmt::format("{}: cannot open key file: {}{}", path, std::strerror(errno),
                    errno == ELOOP ? " (a symbolic link; give the file itself)" : ""));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw KeyFileError(fmt::format("{}: cannot stat key file: {}", path, std::strerror(errno)));
  }
  if (!S_ISREG(st.st_mode)) throw KeyFileError(fmt::format("{}: not a regular file", path));
  if ((st.st_mode & 077) != 0) {
    throw KeyFileError(fmt::format(
        "{}: key file mode is {:04o}, readable or writable by group/others; refusing to use it "
        "(chmod 600 {} if it has not leaked, otherwise make a new key)",
        path, st.st_mode & 07777, path));
  }
  char buf[130];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  if (n < 0)
    throw KeyFileError(fmt::format("{}: cannot read key file: {}", path, std::strerror(errno)));
  std::size_t len = static_cast<std::size_t>(n);
  while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r')) --len;
  CommandKey key;
  bool ok = len == 2 * kCommandKeyBytes;
  for (std::size_t i = 0; ok && i < kCommandKeyBytes; ++i) {
    const int hi = hex_value(buf[2 * i]), lo = hex_value(buf[2 * i + 1]);
    ok = hi >= 0 && lo >= 0;
    key.bytes[i] = static_cast<std::uint8_t>((hi << 4) | (lo & 0xF));
  }
  OPENSSL_cleanse(buf, sizeof buf);
  if (!ok) {
    throw KeyFileError(
        fmt::format("{}: key file must hold {} hex digits (a {}-byte key) and a "
                    "newline; found {} characters{}",
                    path, 2 * kCommandKeyBytes, kCommandKeyBytes, len,
                    len == 2 * kCommandKeyBytes ? " with a non-hex digit" : ""));
  }
  return key;
}

CommandVerifier::CommandVerifier(const CommandKey& key, std::uint32_t motor_id, MotorLimits limits,
                                 std::optional<std::uint32_t> last_accepted_id,
                                 std::optional<std::uint64_t> last_accepted_tag)
    : key_(key),
      motor_id_(motor_id),
      limits_(limits),
      last_accepted_(last_accepted_id),
      last_accepted_tag_(last_accepted_id ? last_accepted_tag : std::nullopt) {}

Verification CommandVerifier::verify(const MotorCommand& cmd) {
  Verification v;
  last_command_id_ = cmd.command_id;
  const auto expected = tag_bytes(command_tag(key_, cmd));
  const auto got = tag_bytes(cmd.auth_tag);
  if (CRYPTO_memcmp(expected.data(), got.data(), expected.size()) != 0) {
    v = {MotorVerdict::VERDICT_REJECTED_AUTH,
         fmt::format("command {}: authentication tag does not match", cmd.command_id)};
    ++counts_.rejected_auth;
  } else if (cmd.motor_id != motor_id_) {
    v = {MotorVerdict::VERDICT_REJECTED_AUTH,
         fmt::format("command {}: addressed to motor {}, this is motor {}", cmd.command_id,
                     cmd.motor_id, motor_id_)};
    ++counts_.rejected_auth;
  } else if (last_accepted_ && cmd.command_id == *last_accepted_ && last_accepted_tag_ &&
             cmd.auth_tag == *last_accepted_tag_) {
    // The same id under the same valid tag: the same command (the tag covers every field).
    v = {MotorVerdict::VERDICT_ACCEPTED,
         fmt::format("command {}: a copy of the accepted command, not run again", cmd.command_id),
         true};
    ++counts_.repeated;
  } else if (last_accepted_ && cmd.command_id <= *last_accepted_) {
    v = {MotorVerdict::VERDICT_REJECTED_REPLAY,
         fmt::format("command {}: not newer than the last accepted command {}", cmd.command_id,
                     *last_accepted_)};
    ++counts_.rejected_replay;
  } else if (auto problem = check_motor_command(cmd, limits_)) {
    v = {MotorVerdict::VERDICT_REJECTED_RANGE,
         fmt::format("command {}: {}", cmd.command_id, *problem)};
    ++counts_.rejected_range;
  } else {
    v = {MotorVerdict::VERDICT_ACCEPTED, {}};
    last_accepted_ = cmd.command_id;
    last_accepted_tag_ = cmd.auth_tag;
    ++counts_.accepted;
  }
  last_verdict_ = v.verdict;
  return v;
}

}  // namespace ridanet::bha
