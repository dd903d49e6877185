// The record log: byte layout (checked against a bitwise CRC-32 written here, independent of
// Boost), torn tails at every byte offset, flipped bytes at the tail and in the middle, a file
// that is not a log, a writer killed with SIGKILL while appending, and the sequence index.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bha/record_log.hpp"

namespace {

using namespace ridanet::bha;
namespace fs = std::filesystem;

// CRC-32/ISO-HDLC bit by bit (poly 0xEDB88320 reflected, init and xorout 0xFFFFFFFF).
std::uint32_t reference_crc32(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_file(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

std::string temp_path(const std::string& name) {
  const std::string p = ::testing::TempDir() + "bha_record_log_" + name;
  fs::remove(p);
  return p;
}

std::vector<std::uint8_t> payload_of(std::uint32_t seq, std::size_t n) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(seq * 31 + i * 7);
  if (n >= 4) {
    for (int i = 0; i < 4; ++i)
      p[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(seq >> (8 * i));
  }
  return p;
}

struct Written {
  std::vector<std::uint64_t> offsets;
  std::vector<std::vector<std::uint8_t>> payloads;
};

// Three records of different lengths: the last one is 8 + 21 + 4 = 33 bytes.
Written write_three(const std::string& path) {
  Written w;
  RecordLogWriter log(path);
  for (std::uint32_t i = 0; i < 3; ++i) {
    w.payloads.push_back(payload_of(i, 10 + 5 * i + (i == 2 ? 1 : 0)));
    w.offsets.push_back(log.append(static_cast<std::uint8_t>(1 + i), 1, w.payloads.back()));
  }
  return w;
}

std::vector<std::vector<std::uint8_t>> payloads_in(const std::string& path, ScanResult* scan) {
  std::vector<std::vector<std::uint8_t>> out;
  const RecordLogReader reader(path);
  *scan = reader.scan(
      [&](const RecordView& r) { out.emplace_back(r.payload.begin(), r.payload.end()); });
  return out;
}

TEST(RecordLog, ByteLayoutIsMagicKindVersionLengthPayloadCrc) {
  const std::vector<std::uint8_t> payload = {0xDE, 0xAD, 0xBE, 0xEF, 0x01};
  const auto rec = encode_record(7, 3, payload);
  ASSERT_EQ(rec.size(), 8u + 5u + 4u);
  EXPECT_EQ(rec[0], 0x52);  // 'R'
  EXPECT_EQ(rec[1], 0x4C);  // 'L'
  EXPECT_EQ(rec[2], 7);
  EXPECT_EQ(rec[3], 3);
  EXPECT_EQ(rec[4], 5);
  EXPECT_EQ(rec[5], 0);
  EXPECT_EQ(rec[6], 0);
  EXPECT_EQ(rec[7], 0);
  for (std::size_t i = 0; i < payload.size(); ++i) EXPECT_EQ(rec[8 + i], payload[i]);
  const std::uint32_t crc = reference_crc32({rec.begin(), rec.begin() + 13});
  EXPECT_EQ(rec[13], crc & 0xFF);
  EXPECT_EQ(rec[14], (crc >> 8) & 0xFF);
  EXPECT_EQ(rec[15], (crc >> 16) & 0xFF);
  EXPECT_EQ(rec[16], crc >> 24);
  // The check value of CRC-32/ISO-HDLC ("123456789" -> cbf43926) pins the reference itself.
  EXPECT_EQ(reference_crc32({'1', '2', '3', '4', '5', '6', '7', '8', '9'}), 0xCBF43926u);
}

TEST(RecordLog, WriterAppendsAndReaderReadsBack) {
  const auto path = temp_path("roundtrip");
  const Written w = write_three(path);
  EXPECT_EQ(w.offsets[0], 0u);
  EXPECT_EQ(w.offsets[1], 8u + 10u + 4u);
  ScanResult scan;
  const auto got = payloads_in(path, &scan);
  EXPECT_EQ(got, w.payloads);
  EXPECT_EQ(scan.records, 3u);
  EXPECT_FALSE(scan.damage.has_value());
  EXPECT_EQ(scan.valid_bytes, fs::file_size(path));

  // Reopening a clean log cuts nothing and appends behind the last record.
  RecordLogWriter again(path);
  EXPECT_FALSE(again.open_report().created);
  EXPECT_EQ(again.open_report().records_kept, 3u);
  EXPECT_FALSE(again.open_report().cut.has_value());
  EXPECT_EQ(again.append(9, 1, payload_of(9, 3)), scan.valid_bytes);
}

TEST(RecordLog, TruncationAtEveryOffsetOfTheLastRecordIsCut) {
  const auto path = temp_path("torn_src");
  const Written w = write_three(path);
  const auto full = read_file(path);
  const std::uint64_t last = w.offsets[2];
  ASSERT_EQ(full.size() - last, 33u);
  const auto work = temp_path("torn");
  for (std::uint64_t end = last + 1; end < full.size(); ++end) {
    write_file(work, {full.begin(), full.begin() + static_cast<std::ptrdiff_t>(end)});
    {
      RecordLogWriter log(work);
      const OpenReport& rep = log.open_report();
      ASSERT_TRUE(rep.cut.has_value()) << "cut at " << end;
      EXPECT_EQ(rep.cut->offset, last) << end;
      EXPECT_EQ(rep.cut->bytes, end - last) << end;
      EXPECT_TRUE(rep.cut->torn_tail()) << end << ": " << rep.cut->reason;
      EXPECT_TRUE(rep.cut_copy_path.empty());
      EXPECT_EQ(rep.records_kept, 2u);
      EXPECT_EQ(fs::file_size(work), last) << end;
      log.append(5, 1, payload_of(5, 4));
    }
    ScanResult scan;
    const auto got = payloads_in(work, &scan);
    ASSERT_EQ(got.size(), 3u) << end;
    EXPECT_EQ(got[0], w.payloads[0]);
    EXPECT_EQ(got[1], w.payloads[1]);
    EXPECT_EQ(got[2], payload_of(5, 4));
    EXPECT_FALSE(scan.damage.has_value());
  }
}

TEST(RecordLog, FlippedByteAnywhereInTheLastRecordIsCut) {
  const auto path = temp_path("flip_src");
  const Written w = write_three(path);
  const auto full = read_file(path);
  const auto work = temp_path("flip");
  for (std::size_t i = w.offsets[2]; i < full.size(); ++i) {
    auto bytes = full;
    bytes[i] ^= 0x10;
    write_file(work, bytes);
    RecordLogWriter log(work);
    const OpenReport& rep = log.open_report();
    ASSERT_TRUE(rep.cut.has_value()) << "flip at " << i;
    EXPECT_EQ(rep.cut->offset, w.offsets[2]) << i;
    EXPECT_EQ(rep.cut->bytes, full.size() - w.offsets[2]) << i;
    EXPECT_TRUE(rep.cut->torn_tail()) << i;
    EXPECT_EQ(rep.records_kept, 2u);
    EXPECT_EQ(fs::file_size(work), w.offsets[2]);
  }
}

TEST(RecordLog, FlippedByteInAMiddleRecordIsReportedSavedAndCut) {
  const auto path = temp_path("mid");
  const Written w = write_three(path);
  auto bytes = read_file(path);
  const std::size_t flip = w.offsets[1] + 9;  // a payload byte of the middle record
  bytes[flip] ^= 0x01;
  write_file(path, bytes);

  {  // The reader (read-only) sees the damage, where it is, and that valid records follow.
    ScanResult scan;
    const auto got = payloads_in(path, &scan);
    ASSERT_EQ(got.size(), 1u);
    ASSERT_TRUE(scan.damage.has_value());
    EXPECT_EQ(scan.damage->offset, w.offsets[1]);
    EXPECT_NE(scan.damage->reason.find("bad CRC"), std::string::npos) << scan.damage->reason;
    ASSERT_TRUE(scan.damage->next_valid_offset.has_value());
    EXPECT_EQ(*scan.damage->next_valid_offset, w.offsets[2]);
    EXPECT_FALSE(scan.damage->torn_tail());
    EXPECT_EQ(fs::file_size(path), bytes.size()) << "the reader must not modify the file";
  }
  for (const auto& e : fs::directory_iterator(::testing::TempDir())) {
    if (e.path().string().rfind(path + ".cut-", 0) == 0) fs::remove(e.path());
  }
  RecordLogWriter log(path);
  const OpenReport& rep = log.open_report();
  ASSERT_TRUE(rep.cut.has_value());
  EXPECT_EQ(rep.cut->offset, w.offsets[1]);
  EXPECT_EQ(rep.cut->bytes, bytes.size() - w.offsets[1]);
  EXPECT_FALSE(rep.cut->torn_tail());
  EXPECT_EQ(rep.records_kept, 1u);
  EXPECT_EQ(fs::file_size(path), w.offsets[1]);
  // Nothing is destroyed: the cut bytes are beside the log, byte for byte.
  ASSERT_EQ(rep.cut_copy_path, path + ".cut-" + std::to_string(w.offsets[1]));
  const auto saved = read_file(rep.cut_copy_path);
  EXPECT_EQ(saved, std::vector<std::uint8_t>(
                       bytes.begin() + static_cast<std::ptrdiff_t>(w.offsets[1]), bytes.end()));
}

TEST(RecordLog, AFileThatIsNotALogIsRefusedAndLeftAlone) {
  const auto path = temp_path("notalog");
  std::ofstream(path) << "md_m,inc_deg,azi_deg\n0,0,0\n";
  const auto before = read_file(path);
  try {
    RecordLogWriter log(path);
    FAIL() << "opened a CSV file as a record log";
  } catch (const RecordLogError& e) {
    EXPECT_NE(std::string(e.what()).find("not a record log"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(path), before);
}

TEST(RecordLog, MissingFileIsAnErrorNamingIt) {
  const auto path = temp_path("absent");
  try {
    RecordLogReader reader(path);
    FAIL();
  } catch (const RecordLogError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot open"), std::string::npos) << e.what();
  }
}

TEST(RecordLog, WriterKilledWhileAppendingLeavesAtMostATornTail) {
  const auto path = temp_path("killed");
  // The child says on a pipe when it has written 2 MB, and goes on appending until killed.
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(ready[0]);
    RecordLogWriter log(path);
    bool told = false;
    for (std::uint32_t i = 0;; ++i) {
      const auto end = log.append(1, 1, payload_of(i, 100 + i % 200));
      if (!told && end > 2'000'000) {
        told = write(ready[1], "x", 1) == 1;
      }
    }
  }
  close(ready[1]);
  struct KillOnExit {  // the child never outlives the test, whatever fails
    pid_t pid;
    ~KillOnExit() {
      if (pid > 0 && kill(pid, SIGKILL) == 0) waitpid(pid, nullptr, 0);
    }
  } guard{pid};
  // Wait (with a deadline) until the child has written a good amount, then kill it mid-stream.
  pollfd pfd{ready[0], POLLIN, 0};
  ASSERT_EQ(poll(&pfd, 1, 20'000), 1) << "child wrote too little within 20 s";
  close(ready[0]);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  guard.pid = 0;
  ASSERT_TRUE(WIFSIGNALED(status));

  RecordLogWriter log(path);
  const OpenReport& rep = log.open_report();
  EXPECT_GT(rep.records_kept, 1000u);
  if (rep.cut) {
    EXPECT_TRUE(rep.cut->torn_tail()) << rep.cut->reason;
  }
  ScanResult scan;
  const auto got = payloads_in(path, &scan);
  EXPECT_FALSE(scan.damage.has_value());
  for (std::uint32_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], payload_of(i, 100 + i % 200));
}

TEST(RecordLog, IndexFindsASequenceRange) {
  const auto path = temp_path("index");
  {
    RecordLogWriter log(path);
    for (std::uint32_t i = 0; i < 50; ++i) {
      log.append(1, 1, payload_of(i, 12));
      if (i % 10 == 0) log.append(2, 1, payload_of(i, 6));  // other kind, same sequence
    }
    log.append(1, 1, payload_of(17, 12));  // sequence 17 a second time, at the end
  }
  const RecordLogReader reader(path);
  const auto key = [](const RecordView& r) -> std::optional<std::uint32_t> {
    return static_cast<std::uint32_t>(r.payload[0] | (r.payload[1] << 8) | (r.payload[2] << 16) |
                                      (r.payload[3] << 24));
  };
  const RecordIndex index = RecordIndex::build(reader, key);
  EXPECT_EQ(index.size(), 56u);
  const auto hits = index.lookup(1, 15, 19);
  ASSERT_EQ(hits.size(), 6u);
  std::vector<std::uint32_t> seqs;
  for (auto off : hits) {
    const auto r = reader.read_at(off);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->kind, 1);
    seqs.push_back(*key(*r));
  }
  EXPECT_EQ(seqs, (std::vector<std::uint32_t>{15, 16, 17, 17, 18, 19}));
  EXPECT_GT(hits[3], hits[2]) << "a repeated sequence comes in file order";
  EXPECT_EQ(index.lookup(2, 0, 49).size(), 5u);
  EXPECT_TRUE(index.lookup(1, 60, 70).empty());
  EXPECT_TRUE(index.lookup(1, 20, 10).empty());
  EXPECT_FALSE(reader.read_at(hits[0] + 1).has_value());
}

}  // namespace
