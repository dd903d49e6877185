// Authenticated motor commands: RFC 4231 HMAC-SHA256 test vectors through our HMAC function,
// the canonical bytes, each rejection reason, and the key file's mode and errors.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bha/command_auth.hpp"

namespace {

using namespace ridanet;
using namespace ridanet::bha;
namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}
std::vector<std::uint8_t> repeat(std::uint8_t b, std::size_t n) {
  return std::vector<std::uint8_t>(n, b);
}
std::string hex(const Sha256Digest& d) {
  std::string s;
  for (auto b : d) s += "0123456789abcdef"[b >> 4], s += "0123456789abcdef"[b & 15];
  return s;
}

// RFC 4231 §4.2-4.8 (case 5 is a truncation test and not asked for).
TEST(CommandAuth, Rfc4231HmacSha256Vectors) {
  EXPECT_EQ(hex(hmac_sha256(repeat(0x0b, 20), bytes_of("Hi There"))),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  EXPECT_EQ(hex(hmac_sha256(bytes_of("Jefe"), bytes_of("what do ya want for nothing?"))),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(hex(hmac_sha256(repeat(0xaa, 20), repeat(0xdd, 50))),
            "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe");
  std::vector<std::uint8_t> key4;
  for (std::uint8_t i = 1; i <= 25; ++i) key4.push_back(i);
  EXPECT_EQ(hex(hmac_sha256(key4, repeat(0xcd, 50))),
            "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b");
  EXPECT_EQ(hex(hmac_sha256(repeat(0xaa, 131),
                            bytes_of("Test Using Larger Than Block-Size Key - Hash Key First"))),
            "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
  EXPECT_EQ(hex(hmac_sha256(repeat(0xaa, 131),
                            bytes_of("This is a test using a larger than block-size key and a "
                                     "larger than block-size data. The key needs to be hashed "
                                     "before being used by the HMAC algorithm."))),
            "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2");
}

CommandKey test_key() {
  CommandKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i)
    k.bytes[i] = static_cast<std::uint8_t>(i * 7 + 1);
  return k;
}

MotorCommand rida_command(std::uint32_t id) {
  MotorCommand c;
  c.motor_id = 3;
  c.command_id = id;
  c.mode = MotorMode::MOTOR_CONSTANT_RATE;
  c.rate_radps = 281.25 * M_PI / 180.0;
  c.duration_s = 120.0;
  c.issued_time_ns = 5'000'000'000ull + id;
  return c;
}

TEST(CommandAuth, CanonicalBytesCoverEveryFieldButTheTag) {
  MotorCommand c = rida_command(0x01020304u);
  c.motor_id = 0x0A0B0C0Du;
  c.amplitude_rad = -0.0;
  c.step_rad = 1.0;
  c.issued_time_ns = 0x1122334455667788ull;
  const auto b = canonical_command_bytes(c);
  ASSERT_EQ(b.size(), kCanonicalCommandBytes);
  ASSERT_EQ(b.size(), 77u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 24), "ridanet/motor-command/v1");
  EXPECT_EQ(b[24], 0);
  EXPECT_EQ(b[25], 0x0D);           // motor_id LE
  EXPECT_EQ(b[29], 0x04);           // command_id LE
  EXPECT_EQ(b[33], 1);              // MOTOR_CONSTANT_RATE
  EXPECT_EQ(b[37 + 8 + 7], 0x80);   // amplitude -0.0: sign bit, distinct from +0.0
  EXPECT_EQ(b[37 + 16 + 7], 0x3F);  // step 1.0 = 3ff0...
  EXPECT_EQ(b[69], 0x88);           // issued_time_ns LE
  EXPECT_EQ(b[76], 0x11);
  c.auth_tag = 0xFFFF;
  EXPECT_EQ(canonical_command_bytes(c), b) << "the tag is not part of what is signed";
  // The tag is the leftmost 64 bits of the HMAC over these bytes, big-endian.
  const auto mac = hmac_sha256(test_key().bytes, b);
  std::uint64_t left = 0;
  for (int i = 0; i < 8; ++i) left = (left << 8) | mac[static_cast<std::size_t>(i)];
  EXPECT_EQ(command_tag(test_key(), c), left);
}

TEST(CommandAuth, SignedCommandIsAcceptedAndEachAttackRejectedForItsReason) {
  const CommandKey key = test_key();
  CommandVerifier v(key, 3);
  MotorCommand good = rida_command(10);
  sign_command(key, good);
  EXPECT_EQ(v.verify(good).verdict, MotorVerdict::VERDICT_ACCEPTED);
  EXPECT_EQ(v.last_accepted_id(), 10u);

  MotorCommand forged = rida_command(11);
  forged.auth_tag = good.auth_tag;  // someone else's tag
  const auto f = v.verify(forged);
  EXPECT_EQ(f.verdict, MotorVerdict::VERDICT_REJECTED_AUTH);
  EXPECT_NE(f.reason.find("tag does not match"), std::string::npos) << f.reason;

  // A copy of the last accepted command (a re-send: the first copy's verdict was lost) is
  // acknowledged again and marked a repeat, so the motor does not run it twice.
  const auto again = v.verify(good);
  EXPECT_EQ(again.verdict, MotorVerdict::VERDICT_ACCEPTED);
  EXPECT_TRUE(again.repeat);
  EXPECT_EQ(v.counts().accepted, 1u);
  EXPECT_EQ(v.counts().repeated, 1u);
  // The same id under another valid tag (another command that reuses the id) is a replay.
  MotorCommand reused = rida_command(10);
  reused.duration_s = 30.0;
  sign_command(key, reused);
  const auto r = v.verify(reused);
  EXPECT_EQ(r.verdict, MotorVerdict::VERDICT_REJECTED_REPLAY);
  EXPECT_NE(r.reason.find("last accepted command 10"), std::string::npos) << r.reason;

  MotorCommand tampered = rida_command(12);
  sign_command(key, tampered);
  tampered.duration_s = 3600.0;  // changed after signing
  EXPECT_EQ(v.verify(tampered).verdict, MotorVerdict::VERDICT_REJECTED_AUTH);
  MotorCommand flipped = rida_command(12);
  sign_command(key, flipped);
  flipped.auth_tag ^= 1;  // one bit of the tag
  EXPECT_EQ(v.verify(flipped).verdict, MotorVerdict::VERDICT_REJECTED_AUTH);

  MotorCommand fast = rida_command(13);
  fast.rate_radps = 601.0 * M_PI / 180.0;  // above the 600 deg/s limit, correctly signed
  sign_command(key, fast);
  const auto q = v.verify(fast);
  EXPECT_EQ(q.verdict, MotorVerdict::VERDICT_REJECTED_RANGE);
  EXPECT_NE(q.reason.find("exceeds the limit"), std::string::npos) << q.reason;
  MotorCommand nan_cmd = rida_command(14);
  nan_cmd.amplitude_rad = NAN;
  sign_command(key, nan_cmd);
  EXPECT_EQ(v.verify(nan_cmd).verdict, MotorVerdict::VERDICT_REJECTED_RANGE);

  MotorCommand other_motor = rida_command(15);
  other_motor.motor_id = 4;
  sign_command(key, other_motor);
  EXPECT_EQ(v.verify(other_motor).verdict, MotorVerdict::VERDICT_REJECTED_AUTH);

  MotorCommand wrong_key = rida_command(16);
  CommandKey k2 = key;
  k2.bytes[31] ^= 0x80;
  sign_command(k2, wrong_key);
  EXPECT_EQ(v.verify(wrong_key).verdict, MotorVerdict::VERDICT_REJECTED_AUTH);

  // None of the rejections moved the replay counter: command 11, properly signed, still passes.
  EXPECT_EQ(v.last_accepted_id(), 10u);
  MotorCommand next = rida_command(11);
  sign_command(key, next);
  EXPECT_EQ(v.verify(next).verdict, MotorVerdict::VERDICT_ACCEPTED);
  // Once a newer command is accepted, a copy of command 10 is a replay.
  EXPECT_EQ(v.verify(good).verdict, MotorVerdict::VERDICT_REJECTED_REPLAY);
  EXPECT_EQ(v.counts().accepted, 2u);
  EXPECT_EQ(v.counts().rejected_auth, 5u);
  EXPECT_EQ(v.counts().rejected_replay, 2u);
  EXPECT_EQ(v.counts().rejected_range, 2u);
  EXPECT_EQ(v.last_verdict(), MotorVerdict::VERDICT_REJECTED_REPLAY);
  EXPECT_EQ(v.last_command_id(), 10u);
}

TEST(CommandAuth, RestoredReplayCounterRejectsOldCommands) {
  const CommandKey key = test_key();
  CommandVerifier v(key, 3, MotorLimits{}, 100u);
  MotorCommand old = rida_command(100);
  sign_command(key, old);
  EXPECT_EQ(v.verify(old).verdict, MotorVerdict::VERDICT_REJECTED_REPLAY);
  // Restored with the tag too: a re-send of command 100 is acknowledged, not run.
  CommandVerifier w(key, 3, MotorLimits{}, 100u, old.auth_tag);
  const auto again = w.verify(old);
  EXPECT_EQ(again.verdict, MotorVerdict::VERDICT_ACCEPTED);
  EXPECT_TRUE(again.repeat);
  EXPECT_EQ(w.counts().accepted, 0u);
}

std::string temp_path(const std::string& name) {
  const std::string p = ::testing::TempDir() + "bha_command_auth_" + name;
  fs::remove(p);
  return p;
}

TEST(CommandAuth, KeyFileIsMode0600AndRoundTrips) {
  const auto path = temp_path("key");
  const CommandKey key = generate_command_key();
  const CommandKey other = generate_command_key();
  EXPECT_NE(key.bytes, other.bytes);
  write_command_key_file(path, key);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(fs::file_size(path), 65u);  // 64 hex digits + newline
  EXPECT_EQ(load_command_key_file(path).bytes, key.bytes);
  // Never replaced silently.
  EXPECT_THROW(write_command_key_file(path, other), KeyFileError);
  EXPECT_EQ(load_command_key_file(path).bytes, key.bytes);
}

TEST(CommandAuth, KeyFileReadableByOthersIsRefusedWithTheFix) {
  const auto path = temp_path("loose");
  write_command_key_file(path, test_key());
  ASSERT_EQ(chmod(path.c_str(), 0644), 0);
  try {
    load_command_key_file(path);
    FAIL() << "loaded a world-readable key";
  } catch (const KeyFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ": key file mode is 0644"), std::string::npos) << what;
    EXPECT_NE(what.find("chmod 600"), std::string::npos) << what;
  }
  ASSERT_EQ(chmod(path.c_str(), 0640), 0);
  EXPECT_THROW(load_command_key_file(path), KeyFileError);
}

TEST(CommandAuth, BadKeyFilesNameTheProblem) {
  const auto missing = temp_path("missing");
  try {
    load_command_key_file(missing);
    FAIL();
  } catch (const KeyFileError& e) {
    EXPECT_NE(std::string(e.what()).find(missing + ": cannot open key file"), std::string::npos);
  }
  const auto short_key = temp_path("short");
  std::ofstream(short_key) << "abcd\n";
  fs::permissions(short_key, fs::perms::owner_read | fs::perms::owner_write);
  try {
    load_command_key_file(short_key);
    FAIL();
  } catch (const KeyFileError& e) {
    EXPECT_NE(std::string(e.what()).find("64 hex digits"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("found 4 characters"), std::string::npos) << e.what();
  }
  const auto not_hex = temp_path("nothex");
  std::ofstream(not_hex) << std::string(63, 'a') << "g\n";
  fs::permissions(not_hex, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_THROW(load_command_key_file(not_hex), KeyFileError);
}

}  // namespace
