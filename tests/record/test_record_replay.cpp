// ridanet record and ridanet replay on a real bus, in this test's own network namespace
// (netns_exec.sh). This process publishes K samples on every recorded topic (the air in two
// partitions) with the catalogue's QoS; `ridanet record` (a child, stopped by SIGTERM once every
// reliable sample is acknowledged) writes them to an MCAP file. Checked:
//  - every reliable channel holds K messages, the best-effort air at least 3/4 of K (DDS may drop
//    best-effort samples; the loss is printed), one schema per type (omgidl, the DDS type name);
//  - the bytes are the XCDR1 wire form: for ImuSample the encapsulation header and every field
//    at the offset XCDR1's alignment rules put it (DDS-XTypes 1.3, 7.4.1.1), worked out here;
//  - @mcap/core (npm) reads every record and agrees with ridanet's reader (mcap_core_check.mjs),
//    and Foxglove's omgidl parser and CDR reader decode every message, bha/imu to the values sent;
//  - RadioFrame's bytes likewise (its bounded sequence: length and octets);
//  - record -> replay -> record gives the same messages, channel by channel, byte for byte (the
//    air: the recording's frames, in order, byte for byte, at least 3/4 of them);
//  - a cut or corrupted file is refused by `ridanet replay` and `recording-info`, exit 2, with
//    the byte offset.
// Parameterised by the vendor of the publisher, the recorder and the replay.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "record/idl_schema.hpp"
#include "record/mcap_reader.hpp"
#include "record/mcap_writer.hpp"
#include "ridanet_test_gen/sample_factory.hpp"
#include "services/bus/participant.hpp"
#include "tools/ridanet/recorded_topics.hpp"

namespace {

using namespace std::chrono;
namespace fs = std::filesystem;
using ridanet::bus::Participant;
using ridanet::bus::Vendor;

constexpr uint32_t kRounds = 20;
constexpr int kTopics = 16 + 2;  // the catalogue, and the air in partitions air.1 and air.2

const std::string kBin = RIDANET_BIN_DIR;

// A child process, stopped (SIGTERM, then SIGKILL) by PID if the test ends before it does. Its
// stderr and stdin are pipes: the test waits for its lines and writes to it.
class Child {
 public:
  explicit Child(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int err[2], in[2];
    if (pipe(err) != 0 || pipe(in) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(err[1], STDERR_FILENO);
      dup2(in[0], STDIN_FILENO);
      close(err[0]);
      close(in[1]);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(err[1]);
    close(in[0]);
    err_ = err[0];
    in_ = in[1];
  }
  ~Child() {
    if (pid_ > 0 && status_ < 0) {
      kill(pid_, SIGTERM);
      // Wait on the process itself (pidfd) with a deadline, as tests/support/child_process.hpp.
      const int fd = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
      pollfd p{fd, POLLIN, 0};
      if (fd < 0 || poll(&p, 1, 5000) <= 0) kill(pid_, SIGKILL);
      waitpid(pid_, &raw_, 0);
      if (fd >= 0) close(fd);
    }
    if (err_ >= 0) close(err_);
    if (in_ >= 0) close(in_);
  }
  // Reads stderr until a line contains `text`; false at the deadline or the end of the output.
  bool wait_for_line(const std::string& text, steady_clock::time_point deadline) {
    for (;;) {
      for (std::size_t nl; (nl = buf_.find('\n')) != std::string::npos;) {
        const std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        log_ += line + "\n";
        if (line.find(text) != std::string::npos) return true;
      }
      const auto left = duration_cast<milliseconds>(deadline - steady_clock::now()).count();
      if (left <= 0) return false;
      pollfd p{err_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(left)) <= 0) return false;
      char b[1024];
      const ssize_t n = read(err_, b, sizeof b);
      if (n <= 0) return false;
      buf_.append(b, static_cast<std::size_t>(n));
    }
  }
  void say(const std::string& line) {
    const std::string l = line + "\n";
    EXPECT_EQ(write(in_, l.data(), l.size()), static_cast<ssize_t>(l.size()));
  }
  // The exit code, or -1 if it has not ended by the deadline. Keeps reading its stderr.
  int wait(steady_clock::time_point deadline) {
    while (status_ < 0) {
      const pid_t r = waitpid(pid_, &raw_, WNOHANG);
      if (r == pid_) {
        status_ = WIFEXITED(raw_) ? WEXITSTATUS(raw_) : 128 + WTERMSIG(raw_);
        break;
      }
      if (steady_clock::now() > deadline) return -1;
      // Waits on the child's output, at most 20 ms: there is no waitpid with a timeout.
      pollfd p{err_, POLLIN, 0};
      if (poll(&p, 1, 20) > 0) {
        char b[1024];
        const ssize_t n = read(err_, b, sizeof b);
        if (n > 0) buf_.append(b, static_cast<std::size_t>(n));
      }
    }
    return status_;
  }
  // SIGTERM (ridanet record closes its file and exits 0), then wait() for it.
  int stop(steady_clock::time_point deadline) {
    if (status_ < 0) kill(pid_, SIGTERM);
    return wait(deadline);
  }
  std::string log() const { return log_ + buf_; }

 private:
  pid_t pid_ = -1;
  int raw_ = 0;
  int status_ = -1;
  int err_ = -1, in_ = -1;
  std::string buf_, log_;
};

// Runs a command, its output to `out`; the exit code.
int run(const std::string& cmd, std::string* out = nullptr) {
  std::string text;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int st = pclose(p);
  if (out) *out = text;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string vendor_name(Vendor v) {
  return std::string(ridanet::bus::to_string(v));
}

// Publishes kRounds samples on every recorded topic, each round acknowledged before the next
// (so no keep-last writer overwrites a sample a reader has not got).
struct Publisher {
  std::unique_ptr<Participant> p;
  std::vector<std::function<void(uint32_t)>> write;
  std::vector<std::function<bool(steady_clock::time_point)>> matched;
  std::vector<std::function<void()>> acks;
  std::vector<std::shared_ptr<void>> keep;

  Publisher(Vendor v, int32_t domain) : p(Participant::create(v, domain)) {
    ridanet::cli::for_each_recorded_topic([&](const auto& t) {
      using T = typename std::decay_t<decltype(t)>::Type;
      const std::vector<std::string> parts = t.partitions.empty()
                                                 ? std::vector<std::string>{""}
                                                 : std::vector<std::string>{"air.1", "air.2"};
      for (const auto& part : parts) {
        auto q = t.qos();
        if (!part.empty()) q.partitions = {part};
        auto w = std::make_shared<ridanet::bus::Writer<T>>(p->writer<T>(t.name, q));
        keep.push_back(w);
        write.push_back([w](uint32_t k) { w->write(ridanet::samples::make_sample<T>(k)); });
        matched.push_back([w](steady_clock::time_point d) { return w->wait_for_readers(1, d); });
        acks.push_back([w] { w->wait_for_acks(seconds(5)); });
      }
    });
  }
  bool all_matched(steady_clock::time_point d) {
    for (auto& m : matched)
      if (!m(d)) return false;
    return true;
  }
  void publish() {
    for (uint32_t k = 0; k < kRounds; ++k) {
      for (auto& w : write) w(k);
      for (auto& a : acks) a();
    }
  }
};

std::map<std::string, std::vector<std::vector<uint8_t>>> by_channel(
    const ridanet::record::McapFile& f) {
  std::map<std::string, std::vector<std::vector<uint8_t>>> out;
  for (const auto& m : f.messages) out[f.channels.at(m.channel_id).topic].push_back(m.data);
  return out;
}

uint64_t le(const std::vector<uint8_t>& b, std::size_t at, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= uint64_t{b.at(at + static_cast<std::size_t>(i))} << (8 * i);
  return v;
}
double le_double(const std::vector<uint8_t>& b, std::size_t at) {
  const uint64_t u = le(b, at, 8);
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}

struct Case {
  Vendor publisher, recorder;
};

class RecordReplay : public ::testing::TestWithParam<Case> {};

TEST_P(RecordReplay, RecordsEveryTopicAndReplaysTheSameMessages) {
  const auto c = GetParam();
  const int32_t domain = 3;
  const fs::path dir = fs::temp_directory_path() / ("ridanet_rr_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string a = (dir / "a.mcap").string(), b = (dir / "b.mcap").string();
  const std::string rec_vendor = vendor_name(c.recorder);

  {
    Publisher pub(c.publisher, domain);
    Child rec({kBin + "/ridanet", "record", "--dds", rec_vendor, "--domain", std::to_string(domain),
               "--out", a, "--duration", "120"});
    ASSERT_TRUE(pub.all_matched(steady_clock::now() + seconds(30)))
        << "the recorder's readers did not match every topic";
    // Both sides matched: a best-effort reader drops what a writer sends before it knows it.
    ASSERT_TRUE(rec.wait_for_line(std::to_string(kTopics) + " writers matched",
                                  steady_clock::now() + seconds(30)))
        << rec.log();
    pub.publish();  // every reliable sample acknowledged by the recorder
    ASSERT_EQ(rec.stop(steady_clock::now() + seconds(30)), 0) << "ridanet record (first)\n"
                                                              << rec.log();
  }

  const auto fa = ridanet::record::read_mcap(a);
  ASSERT_EQ(fa.channels.size(), static_cast<std::size_t>(kTopics));
  uint64_t air_lost = 0;
  for (const auto& [id, n] : fa.message_counts) {
    const auto& topic = fa.channels.at(id).topic;
    if (topic.ends_with("/air")) {
      // Best-effort: DDS may drop a sample (the radio model decides loss, not DDS); on one host
      // it seldom does, so more than a quarter lost is a failure.
      EXPECT_GE(n, kRounds * 3 / 4) << topic;
      air_lost += kRounds - n;
    } else {
      EXPECT_EQ(n, kRounds) << topic;
    }
  }
  std::printf("best-effort air samples lost by DDS in the first recording: %llu of %u\n",
              static_cast<unsigned long long>(air_lost), 2 * kRounds);
  EXPECT_EQ(fa.schemas.size(), 14u);  // one per type: 16 topics + air use 14 types
  for (const auto& [id, s] : fa.schemas) {
    EXPECT_EQ(s.encoding, "omgidl");
    EXPECT_EQ(s.name.rfind("ridanet::wire::", 0), 0u);
  }
  const auto chans = by_channel(fa);
  ASSERT_TRUE(chans.contains("air.1/air") && chans.contains("air.2/air"));
  // ImuSample in XCDR1 little-endian: header 00 01 00 00, then (body offsets) capsule_id 0,
  // sequence_number 4, sample_time_ns 8, interval_ns 16, gyro 24, accel 48, mag 72 (doubles
  // aligned to 8), temperature 96, flags 100: 104 bytes of body.
  const auto& imu = chans.at("bha/imu");
  ASSERT_EQ(imu.size(), kRounds);
  for (uint32_t k = 0; k < kRounds; ++k) {
    const auto& m = imu[k];
    const auto s = ridanet::samples::make_sample<ridanet::ImuSample>(k);
    ASSERT_GE(m.size(), 108u);
    EXPECT_EQ(m[0], 0x00);
    EXPECT_EQ(m[1], 0x01);
    EXPECT_EQ(le(m, 4 + 0, 4), s.capsule_id);
    EXPECT_EQ(le(m, 4 + 4, 4), s.sequence_number);
    EXPECT_EQ(le(m, 4 + 8, 8), s.sample_time_ns);
    EXPECT_EQ(le(m, 4 + 16, 4), s.interval_ns);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(le_double(m, 4 + 24 + 8 * static_cast<std::size_t>(i)), s.gyro_radps[i]);
      EXPECT_EQ(le_double(m, 4 + 48 + 8 * static_cast<std::size_t>(i)), s.accel_mps2[i]);
      EXPECT_EQ(le_double(m, 4 + 72 + 8 * static_cast<std::size_t>(i)), s.mag_ut[i]);
    }
    EXPECT_EQ(le(m, 4 + 100, 4), s.flags);
  }

  // RadioFrame (XCDR1 LE): station_id 0, frame_counter 4, tx_start_ns 8, airtime_ns 16,
  // tx_power_dbm 24, channel 28, psdu: length at 32 (aligned to 4), octets from 36. Each
  // recorded frame is one the test sent (k found by frame_counter), in the order sent.
  for (const char* ch : {"air.1/air", "air.2/air"}) {
    int64_t last_k = -1;
    for (const auto& m : chans.at(ch)) {
      ASSERT_GE(m.size(), 40u);
      const auto fc = static_cast<uint32_t>(le(m, 4 + 4, 4));
      ASSERT_EQ((fc - 18u) % 131u, 0u) << ch;
      const uint32_t k = (fc - 18u) / 131u;
      EXPECT_GT(static_cast<int64_t>(k), last_k) << ch;
      last_k = k;
      const auto f = ridanet::samples::make_sample<ridanet::RadioFrame>(k);
      EXPECT_EQ(le(m, 4 + 0, 4), f.station_id);
      EXPECT_EQ(le(m, 4 + 8, 8), f.tx_start_ns);
      EXPECT_EQ(le(m, 4 + 16, 8), f.airtime_ns);
      EXPECT_EQ(m[4 + 28], f.channel);
      ASSERT_EQ(le(m, 4 + 32, 4), f.psdu.size());
      ASSERT_GE(m.size(), 4 + 36 + f.psdu.size());
      EXPECT_TRUE(std::equal(f.psdu.begin(), f.psdu.end(), m.begin() + 40)) << ch;
    }
  }

  // @mcap/core reads every record and agrees with ridanet's reader.
  std::string out;
  const std::string node_check =
      std::string("node ") + RIDANET_SOURCE_DIR + "/tests/record/mcap_core_check.mjs --modules " +
      RIDANET_SOURCE_DIR + "/tools/monitor/node_modules --ridanet " + kBin + "/ridanet ";
  EXPECT_EQ(run(node_check + "--decode bha/imu " + a, &out), 0) << out;
  // Foxglove's own omgidl + cdr reader decodes the schema and bytes to the values sent.
  const auto at = out.find("decoded: ");
  ASSERT_NE(at, std::string::npos) << out;
  const auto v = nlohmann::json::parse(out.substr(at + 9, out.find('\n', at) - at - 9));
  const auto s0 = ridanet::samples::make_sample<ridanet::ImuSample>(0);
  EXPECT_EQ(v.at("capsule_id").get<uint32_t>(), s0.capsule_id);
  EXPECT_EQ(v.at("sequence_number").get<uint32_t>(), s0.sequence_number);
  EXPECT_EQ(v.at("sample_time_ns").get<std::string>(), std::to_string(s0.sample_time_ns));
  EXPECT_EQ(v.at("gyro_radps").at("2").get<double>(), s0.gyro_radps[2]);
  EXPECT_EQ(v.at("mag_ut").at("0").get<double>(), s0.mag_ut[0]);
  EXPECT_EQ(v.at("temperature_degc").get<double>(), static_cast<double>(s0.temperature_degc));
  EXPECT_EQ(v.at("flags").get<uint32_t>(), s0.flags);

  // Round trip: record what replay publishes.
  {
    Child rec({kBin + "/ridanet", "record", "--dds", rec_vendor, "--domain", std::to_string(domain),
               "--out", b, "--duration", "120"});
    Child replay({kBin + "/ridanet", "replay", a, "--dds", vendor_name(c.publisher), "--domain",
                  std::to_string(domain), "--wait-readers-s", "20", "--start-on-input"});
    ASSERT_TRUE(replay.wait_for_line("ready", steady_clock::now() + seconds(30))) << replay.log();
    ASSERT_TRUE(rec.wait_for_line(std::to_string(kTopics) + " writers matched",
                                  steady_clock::now() + seconds(30)))
        << rec.log();
    replay.say("go");
    // replay ends once every reliable reader acknowledged every sample.
    EXPECT_EQ(replay.wait(steady_clock::now() + seconds(90)), 0) << "ridanet replay\n"
                                                                 << replay.log();
    ASSERT_EQ(rec.stop(steady_clock::now() + seconds(30)), 0) << "ridanet record (second)\n"
                                                              << rec.log();
  }
  const auto fb = ridanet::record::read_mcap(b);
  const auto chans_b = by_channel(fb);
  ASSERT_EQ(chans_b.size(), chans.size());
  for (const auto& [topic, msgs] : chans) {
    ASSERT_TRUE(chans_b.contains(topic)) << topic;
    const auto& got = chans_b.at(topic);
    if (!topic.ends_with("/air")) {
      EXPECT_EQ(got, msgs) << topic << ": replayed messages differ from the recorded ones";
      continue;
    }
    // Best-effort again: what arrived is the recording's frames, in order, byte for byte.
    std::size_t i = 0;
    for (const auto& m : got) {
      while (i < msgs.size() && msgs[i] != m) ++i;
      EXPECT_LT(i, msgs.size()) << topic << ": a replayed frame that is not in the recording";
      ++i;
    }
    EXPECT_GE(got.size(), msgs.size() * 3 / 4) << topic;
  }

  // A cut file and a corrupted file: refused, exit 2, with where.
  std::vector<uint8_t> bytes;
  {
    std::ifstream in(a, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string cut = (dir / "cut.mcap").string(), bad = (dir / "bad.mcap").string();
  std::ofstream(cut, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size() / 2));
  auto flipped = bytes;
  flipped[bytes.size() / 3] ^= 0x10;
  std::ofstream(bad, std::ios::binary)
      .write(reinterpret_cast<const char*>(flipped.data()),
             static_cast<std::streamsize>(flipped.size()));
  for (const auto& f : {cut, bad}) {
    EXPECT_EQ(run(kBin + "/ridanet replay " + f + " --domain 3", &out), 2) << out;
    EXPECT_NE(out.find("byte "), std::string::npos) << out;
    EXPECT_EQ(run(kBin + "/ridanet recording-info " + f, &out), 2) << out;
    EXPECT_NE(out.find("record"), std::string::npos) << out;
  }
  fs::remove_all(dir);
}

// Valid MCAP whose message is not a valid sample of its type (a RadioFrame's psdu over its IDL
// bound of 127; a body cut short): each vendor's replay refuses it, exit 2, naming the byte.
TEST(Replay, RefusesBytesThatAreNotTheType) {
  const fs::path dir = fs::temp_directory_path() / ("ridanet_rb_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto make = [&](const std::string& name, uint32_t psdu_len, std::size_t keep) {
    const std::string path = (dir / name).string();
    ridanet::record::McapWriter w(path);
    const auto schema =
        ridanet::record::idl_schema(ridanet::record::ridanet_idl_text(), "RadioFrame");
    const auto sid = w.add_schema(schema.name, "omgidl", schema.text);
    const auto ch =
        w.add_channel(sid, "air.1/air", "cdr", {{"dds_topic", "air"}, {"partition", "air.1"}});
    // Body: ids, times, power, channel, psdu (length at 32), then the promise fields (four
    // u64, 8-aligned), the sender's firmware (one octet) and how the promise was made, from
    // the promise fields' start P: need_from at P+36, promise_derived P+40, five u64 from P+48,
    // in_flight and digimesh P+88, two u64 from P+96, address P+112, the next hops (two i32)
    // at P+116 and P+120, reroute_ns (u64) at P+128, the three input sequences' lengths
    // (empty) at P+136, P+140, P+144, then the awaited ACK: its sender (i32) at P+148, three
    // octets, a double at P+160 and four u64 from P+168 to P+200; last the deaf stations'
    // sequence length (empty) at P+200.
    const std::size_t body = (36 + psdu_len + 7) / 8 * 8 + 204;
    std::vector<uint8_t> d(4 + body, 0);
    d[1] = 0x01;                                 // XCDR1 little-endian
    d[4 + 32] = static_cast<uint8_t>(psdu_len);  // psdu length (body offset 32)
    d[4 + 33] = static_cast<uint8_t>(psdu_len >> 8);
    d.resize(std::min(d.size(), keep));
    w.write(ch, 1, 1, d);
    w.close();
    return path;
  };
  const std::string good = make("good.mcap", 10, 1000), over = make("over.mcap", 200, 1000),
                    cut = make("cut.mcap", 10, 30);
  for (const char* v : {"cyclonedds", "fastdds"}) {
    std::string out;
    const std::string replay = kBin + "/ridanet replay --wait-readers-s 0 --domain 4 --dds " + v;
    EXPECT_EQ(run(replay + " " + good, &out), 0) << v << ": " << out;
    for (const auto& f : {over, cut}) {
      EXPECT_EQ(run(replay + " " + f, &out), 2) << v << " " << f << ": " << out;
      EXPECT_NE(out.find("not a valid ridanet::wire::RadioFrame"), std::string::npos) << out;
      EXPECT_NE(out.find("message at byte"), std::string::npos) << out;
    }
  }
  fs::remove_all(dir);
}

// `ridanet up --record`: a short synthetic-load string (2 stations) recorded on the launcher's
// participant. The launcher's three run-control states (waiting, running, stopping: RunControl
// body offset 4) are in the file in that order, every station's air and stats are there, and
// @mcap/core and Foxglove's decoding agree with ridanet's reader.
TEST(UpRecord, RecordsTheWholeRun) {
  const fs::path dir = fs::temp_directory_path() / ("ridanet_ur_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "run.mcap").string();
  std::string out;
  ASSERT_EQ(run(kBin + "/ridanet up --source synthetic --duration 5 --quiet --domain 6 --run-dir " +
                    (dir / "run").string() + " --record " + file,
                &out),
            0)
      << out;
  const auto f = ridanet::record::read_mcap(file);
  const auto chans = by_channel(f);
  ASSERT_TRUE(chans.contains("sim/run_control")) << out;
  std::vector<uint64_t> states;
  for (const auto& m : chans.at("sim/run_control")) states.push_back(le(m, 4 + 4, 4));
  EXPECT_EQ(states, (std::vector<uint64_t>{0, 1, 2}));  // RUN_WAITING, RUN_RUNNING, RUN_STOPPING
  std::set<uint64_t> stations;
  for (const auto& m : chans.at("sim/station_stats")) stations.insert(le(m, 4, 4));
  EXPECT_EQ(stations, (std::set<uint64_t>{0, 1}));
  EXPECT_FALSE(chans.at("air.0/air").empty());
  EXPECT_FALSE(chans.at("air.1/air").empty());
  EXPECT_FALSE(chans.at("surface/stream_stats").empty());
  EXPECT_EQ(run(std::string("node ") + RIDANET_SOURCE_DIR +
                    "/tests/record/mcap_core_check.mjs --modules " + RIDANET_SOURCE_DIR +
                    "/tools/monitor/node_modules --ridanet " + kBin + "/ridanet " + file,
                &out),
            0)
      << out;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Vendors, RecordReplay,
                         ::testing::Values(Case{Vendor::cyclonedds, Vendor::cyclonedds},
                                           Case{Vendor::fastdds, Vendor::fastdds},
                                           Case{Vendor::fastdds, Vendor::cyclonedds}),
                         [](const auto& param_info) {
                           return vendor_name(param_info.param.publisher) + "_to_" +
                                  vendor_name(param_info.param.recorder);
                         });

}  // namespace
