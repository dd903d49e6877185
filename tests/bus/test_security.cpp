// DDS Security on the bus (Fast DDS built-in plugins): a secured pair delivers; a participant
// whose certificate another CA signed, and one without security, never match; a valid identity
// is held to its grant (topic access control); Cyclone is refused with the reason. Material is
// made per test by bus::generate_security_material (the openssl CLI) in a temporary folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "services/bus/participant.hpp"
#include "services/bus/security_material.hpp"
#include "tests/bus/bus_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ridanet;
using namespace std::chrono_literals;
using test_support::in;

constexpr const char* kTopic = "sim/station_stats";

fs::path scratch(const std::string& name) {
  auto p = fs::temp_directory_path() /
           ("ridanet-sec-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" + name);
  fs::remove_all(p);
  return p;
}

bus::SecurityGrant full(const std::string& name) {
  return {name, bus::ridanet_topic_patterns(), bus::ridanet_topic_patterns()};
}

bus::NetworkProfile secured(const fs::path& dir, const std::string& name) {
  auto p = bus::NetworkProfile::loopback();
  p.security = bus::SecurityFiles::from_dir(dir.string(), name);
  return p;
}

StationStats stats(uint32_t k) {
  StationStats s{};
  s.station_id = 7;
  s.frames_tx = k;
  s.report_time_ns = 1000 + k;
  return s;
}

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch("run");
    bus::SecurityMaterialOptions o;
    o.dir = dir_.string();
    o.grants = {full("alpha"),
                full("beta"),
                {"observer", {}, bus::ridanet_topic_patterns()}};  // may only subscribe
    bus::generate_security_material(o);
  }
  void TearDown() override {
    fs::remove_all(dir_);
    fs::remove_all(rogue_);
  }
  fs::path dir_, rogue_;
};

TEST_F(Security, MaterialIsPrivateAndTheCaKeyIsGone) {
  EXPECT_FALSE(fs::exists(dir_ / "ca.key.pem"));
  for (const char* f : {"ca.pem", "governance.p7s", "permissions.p7s", "alpha.cert.pem"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  const auto perms = fs::status(dir_ / "alpha.key.pem").permissions();
  EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
}

TEST_F(Security, SecuredFastPairDelivers) {
  auto a = bus::Participant::create(bus::Vendor::fastdds, 0, secured(dir_, "alpha"));
  auto b = bus::Participant::create(bus::Vendor::fastdds, 0, secured(dir_, "beta"));
  auto w = a->writer<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  auto r = b->reader<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  ASSERT_TRUE(w.wait_for_readers(1, in(15s))) << "secured participants did not match";
  for (uint32_t k = 0; k < 20; ++k) w.write(stats(k));
  ASSERT_TRUE(r.wait_for_samples(20, in(10s)));
  const auto got = r.take();
  ASSERT_EQ(got.size(), 20u);
  for (uint32_t k = 0; k < 20; ++k) EXPECT_EQ(got[k].frames_tx, k);
}

TEST_F(Security, ForeignCertificateAndUnsecuredParticipantNeverMatch) {
  // Another run's material: same names, its own CA, so its certificates are not the run's.
  rogue_ = scratch("rogue");
  bus::SecurityMaterialOptions o;
  o.dir = rogue_.string();
  o.grants = {full("beta")};
  o.ca_name = "someone else's CA";
  bus::generate_security_material(o);

  auto a = bus::Participant::create(bus::Vendor::fastdds, 0, secured(dir_, "alpha"));
  auto w = a->writer<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  auto rogue = bus::Participant::create(bus::Vendor::fastdds, 0, secured(rogue_, "beta"));
  auto rr = rogue->reader<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  auto plain = bus::Participant::create(bus::Vendor::fastdds, 0);
  auto rp = plain->reader<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  auto good = bus::Participant::create(bus::Vendor::fastdds, 0, secured(dir_, "beta"));
  auto rg = good->reader<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  // The valid one matches: discovery works, so silence from the others is their rejection.
  ASSERT_TRUE(rg.wait_for_writers(1, in(15s)));
  // Both sides: volatile samples written before the writer has matched would never go out.
  ASSERT_TRUE(w.wait_for_readers(1, in(15s)));
  for (uint32_t k = 0; k < 10; ++k) w.write(stats(k));
  ASSERT_TRUE(rg.wait_for_samples(10, in(10s)));
  // Three more seconds (several SPDP periods and handshake attempts) with nothing.
  EXPECT_FALSE(rr.wait_for_writers(1, in(3s)));
  EXPECT_FALSE(rp.wait_for_writers(1, in(1s)));
  EXPECT_EQ(w.matched().current_count, 1);
  EXPECT_TRUE(rr.take().empty());
  EXPECT_TRUE(rp.take().empty());
}

TEST_F(Security, ObserverMaySubscribeButNotPublish) {
  auto obs = bus::Participant::create(bus::Vendor::fastdds, 0, secured(dir_, "observer"));
  EXPECT_THROW(obs->writer<StationStats>(kTopic, bus::Qos::reliable_keep_all()),
               std::runtime_error);
  auto r = obs->reader<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  // A topic outside every grant is denied even to a full identity.
  auto a = bus::Participant::create(bus::Vendor::fastdds, 0, secured(dir_, "alpha"));
  EXPECT_THROW(a->writer<StationStats>("rogue/topic", bus::Qos::reliable_keep_all()),
               std::runtime_error);
  auto w = a->writer<StationStats>(kTopic, bus::Qos::reliable_keep_all());
  ASSERT_TRUE(w.wait_for_readers(1, in(15s)));
  w.write(stats(3));
  ASSERT_TRUE(r.wait_for_samples(1, in(10s)));
  EXPECT_EQ(r.take().front().frames_tx, 3u);
}

TEST_F(Security, CycloneIsRefusedWithTheReason) {
  try {
    bus::Participant::create(bus::Vendor::cyclonedds, 0, secured(dir_, "alpha"));
    FAIL() << "a secured Cyclone participant was created";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no security plugin"), std::string::npos) << e.what();
  }
}

}  // namespace
