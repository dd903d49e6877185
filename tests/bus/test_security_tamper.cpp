// A tampered datagram is dropped on a secured bus. Two "hosts" (tests/support/hosts_sandbox.sh
// --unbridged 2) are joined by a bump in the wire (wire_tap bump) that inverts one octet of
// every user-data datagram to the reader's port. The same writer, reader and tampering run
// twice: without security the reader takes every altered sample as real (the control: the bump
// reaches the application, and RTPS has no integrity check of its own); with DDS Security
// (rtps_protection ENCRYPT: AES-GCM over each message) it takes none, although it is matched
// and the datagrams reach it, and the marker in the samples never crosses the wire in clear.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "services/bus/security_material.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ridanet;
using namespace std::chrono_literals;
using test_support::ChildProcess;

const std::string kTests = std::string(RIDANET_BIN_DIR) + "/../tests";
// RTPS 2.2 9.6.1.1: user unicast port of participant index 0 in domain 0 with the bus's port
// mapping (PB 7400, d3 11): each host runs one participant, so index 0.
constexpr int kUserPort = 7411;
constexpr uint32_t kCount = 40;
// The writer's marker (secure_peer.cpp, frames_tx) as CDR little-endian octets.
constexpr const char* kMarkerHex = "8877665544332211";

fs::path fresh(const std::string& name) {
  const auto d = fs::path(::testing::TempDir()) / ("ridanet_tamper_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string profile(const fs::path& dir, int k) {
  const auto p = dir / ("h" + std::to_string(k) + ".toml");
  std::ofstream(p) << "name = \"tamper-h" << k << "\"\ninterface_address = \"10.77.0." << k + 1
                   << "\"\npeers = [\"10.77.0.1\", \"10.77.0.2\"]\nmax_participants_per_host = 20\n";
  return p.string();
}

struct Outcome {
  nlohmann::json reader, bump;
};

// The octet the bump inverts: 92 is where the sample's marker starts in a plain DATA datagram
// of Fast DDS 2.9 (RTPS header 20, INFO_DST 16, INFO_TS 12, DATA header 24, encapsulation 4,
// station_id 4 + padding 4, report_time_ns 8: dump.txt in the test's folder shows one). Fast
// appends a statistics submessage (id 0x80) to every message, so the end is not the sample's.
// On the secured bus octet 92 lies in the SEC_BODY ciphertext (RTPS header, SRTPS_PREFIX 24,
// SEC_BODY header 8 end before octet 70 even with an INFO_DST).
constexpr int kFlipAt = 92;

Outcome run(const fs::path& dir, bool secure) {
  std::vector<std::string> sec_w, sec_r;
  if (secure) {
    bus::SecurityMaterialOptions o;
    o.dir = (dir / "security").string();
    o.grants = {{"writer", bus::ridanet_topic_patterns(), bus::ridanet_topic_patterns()},
                {"reader", bus::ridanet_topic_patterns(), bus::ridanet_topic_patterns()}};
    bus::generate_security_material(o);
    sec_w = {"--security-dir", o.dir, "--identity", "writer"};
    sec_r = {"--security-dir", o.dir, "--identity", "reader"};
  }
  const auto bump_json = (dir / "bump.json").string();
  ChildProcess bump(
      {kTests + "/wire_tap", "bump", "--a", "h0-sw", "--b", "h1-sw", "--udp-port",
       std::to_string(kUserPort), "--flip-at", std::to_string(kFlipAt), "--min-payload", "100",
       "--marker", kMarkerHex, "--out", bump_json, "--dump", (dir / "dump.txt").string()},
      (dir / "bump.log").string());
  const auto reader_json = (dir / "reader.json").string();
  std::vector<std::string> r = {"/usr/bin/env",  "ip",         "netns",
                                "exec",          "ridanet-h1", kTests + "/secure_peer",
                                "--role",        "reader",     "--profile",
                                profile(dir, 1), "--count",    std::to_string(kCount),
                                "--out",         reader_json};
  r.insert(r.end(), sec_r.begin(), sec_r.end());
  std::vector<std::string> w = {
      "/usr/bin/env", "ip",     "netns",     "exec",          "ridanet-h0", kTests + "/secure_peer",
      "--role",       "writer", "--profile", profile(dir, 0), "--count",    std::to_string(kCount)};
  w.insert(w.end(), sec_w.begin(), sec_w.end());
  ChildProcess reader(r, (dir / "reader.log").string());
  ChildProcess writer(w, (dir / "writer.log").string());
  EXPECT_TRUE(reader.wait_exit(60s)) << test_support::slurp_file((dir / "reader.log").string());
  writer.signal(SIGTERM);
  EXPECT_TRUE(writer.wait_exit(10s));
  bump.signal(SIGTERM);
  EXPECT_TRUE(bump.wait_exit(10s));
  Outcome out;
  out.reader = nlohmann::json::parse(test_support::slurp_file(reader_json));
  out.bump = nlohmann::json::parse(test_support::slurp_file(bump_json));
  std::printf("%s: reader %s bump %s\n", secure ? "secured" : "plain", out.reader.dump().c_str(),
              out.bump.dump().c_str());
  return out;
}

TEST(Tamper, PlainRtpsDeliversTheAlteredSamples) {
  const auto o = run(fresh("plain"), false);
  ASSERT_TRUE(o.reader.at("matched").get<bool>());
  EXPECT_GE(o.bump.at("tampered").get<uint64_t>(), kCount / 2);
  EXPECT_GE(o.bump.at("marker_seen").get<uint64_t>(), kCount / 2) << "samples cross in clear";
  EXPECT_GE(o.reader.at("altered").get<uint64_t>(), kCount / 2);
  EXPECT_EQ(o.reader.at("intact").get<uint64_t>(), 0u);
}

TEST(Tamper, SecuredBusDropsEveryTamperedDatagram) {
  const auto o = run(fresh("secure"), true);
  ASSERT_TRUE(o.reader.at("matched").get<bool>()) << "the reader must be matched to prove it";
  EXPECT_GE(o.bump.at("tampered").get<uint64_t>(), kCount / 2);
  EXPECT_EQ(o.bump.at("marker_seen").get<uint64_t>(), 0u) << "plaintext on the wire";
  EXPECT_EQ(o.reader.at("altered").get<uint64_t>(), 0u);
  EXPECT_EQ(o.reader.at("intact").get<uint64_t>(), 0u);
}

}  // namespace
