// The capsule's "SD card": an append-only file of self-checking records.
//
// Record layout (all integers little-endian):
//
//   offset  size  field
//   0       2     magic           0x4C52 (bytes 'R' 'L')
//   2       1     kind            what the payload is (bha/sample_log.hpp defines the kinds)
//   3       1     version         layout version of that kind's payload
//   4       4     payload_bytes   N, at most kMaxRecordPayloadBytes
//   8       N     payload
//   8+N     4     crc32           CRC-32/ISO-HDLC (relay/crc.hpp) over bytes [0, 8+N)
//
// Each record is handed to the kernel in one write() on an O_APPEND descriptor, so a process
// killed at any instant (kill -9) leaves at most one torn record, at the end. Opening a log for
// appending scans it from the start, keeps every valid record, and cuts (ftruncate) a torn or
// corrupt tail, reporting the offset and the number of bytes cut.
//
// Damage policy. Scanning stops at the first record that is short, has a bad magic, an
// impossible length or a bad CRC. What follows is searched for a later valid record:
//  - none: a torn tail (what a crash leaves). The writer cuts it; the reader ignores it. Both
//    report offset and bytes.
//  - some: the file was damaged in the middle (not a crash). The writer still cuts there, since
//    appending behind damage would make the damage permanent, but first copies every byte it
//    cuts to `<path>.cut-<offset>` so nothing is destroyed, and reports it. The reader reports
//    it with the offset of the damage and of the next valid record; read-only users (ridanet
//    verify) treat it as an unreadable log.
// A file whose first two bytes are not the magic is not a record log: the writer refuses it
// (RecordLogError) rather than truncate someone else's file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ridanet::bha {

inline constexpr std::uint16_t kRecordMagic = 0x4C52;  // "RL" as little-endian bytes 52 4C
inline constexpr std::size_t kRecordHeaderBytes = 8;
inline constexpr std::size_t kRecordTrailerBytes = 4;
// Far above any record this project writes (~120 bytes); a larger length is corruption.
inline constexpr std::uint32_t kMaxRecordPayloadBytes = 1u << 20;

// The whole record (header, payload, CRC) as it goes to the file.
std::vector<std::uint8_t> encode_record(std::uint8_t kind, std::uint8_t version,
                                        std::span<const std::uint8_t> payload);

struct RecordView {
  std::uint64_t offset = 0;  // of the magic, from the start of the file
  std::uint8_t kind = 0;
  std::uint8_t version = 0;
  std::span<const std::uint8_t> payload;  // valid while the reader lives
  [[nodiscard]] std::uint64_t end_offset() const {
    return offset + kRecordHeaderBytes + payload.size() + kRecordTrailerBytes;
  }
};

struct LogDamage {
  std::uint64_t offset = 0;  // first byte that is not part of a valid record
  std::uint64_t bytes = 0;   // from there to the end of the file
  std::string reason;        // "short header", "bad magic", "bad CRC", ...
  // Offset of the first valid record after the damage, if there is one (mid-file damage).
  std::optional<std::uint64_t> next_valid_offset;
  [[nodiscard]] bool torn_tail() const { return !next_valid_offset.has_value(); }
};

struct ScanResult {
  std::uint64_t records = 0;      // valid records from the start
  std::uint64_t valid_bytes = 0;  // end of the last valid record
  std::uint64_t file_bytes = 0;
  std::optional<LogDamage> damage;
};

// "<path>: <what> at offset N" etc.; offset() is where, when it is known.
class RecordLogError : public std::runtime_error {
 public:
  RecordLogError(const std::string& path, const std::string& what,
                 std::optional<std::uint64_t> offset = std::nullopt);
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::optional<std::uint64_t> offset() const { return offset_; }

 private:
  std::string path_;
  std::optional<std::uint64_t> offset_;
};

// Read-only view of a log (memory-mapped; the file is not modified).
class RecordLogReader {
 public:
  // Throws RecordLogError when the file cannot be opened or mapped.
  explicit RecordLogReader(const std::string& path);
  ~RecordLogReader();
  RecordLogReader(const RecordLogReader&) = delete;
  RecordLogReader& operator=(const RecordLogReader&) = delete;

  // Calls fn for every valid record from the start up to the first invalid one.
  ScanResult scan(const std::function<void(const RecordView&)>& fn = {}) const;
  // The valid record that starts at offset, if there is one.
  [[nodiscard]] std::optional<RecordView> read_at(std::uint64_t offset) const;

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return {data_, size_}; }

 private:
  std::string path_;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  void* map_ = nullptr;
};

struct OpenReport {
  bool created = false;  // the file did not exist (or was empty)
  std::uint64_t records_kept = 0;
  std::uint64_t bytes_kept = 0;
  std::optional<LogDamage> cut;  // what was cut off, if anything
  std::string cut_copy_path;     // mid-file damage: where the cut bytes were saved
};

// Offsets of records by (kind, sequence) for lookups of a sequence range. A sequence may occur
// more than once (a sample delivered twice); every offset is kept, in file order.
class RecordIndex {
 public:
  // The sequence a record carries, or nothing for records that are not indexed.
  using KeyFn = std::function<std::optional<std::uint32_t>(const RecordView&)>;

  static RecordIndex build(const RecordLogReader& reader, const KeyFn& key);

  void add(std::uint8_t kind, std::uint32_t sequence, std::uint64_t offset);
  // Offsets of every record of `kind` with first <= sequence <= last, by sequence then file
  // order.
  [[nodiscard]] std::vector<std::uint64_t> lookup(std::uint8_t kind, std::uint32_t first,
                                                  std::uint32_t last) const;
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  std::map<std::pair<std::uint8_t, std::uint32_t>, std::vector<std::uint64_t>> offsets_;
  std::size_t size_ = 0;
};

// A record copied out of the file.
struct OwnedRecord {
  std::uint64_t offset = 0;
  std::uint8_t kind = 0;
  std::uint8_t version = 0;
  std::vector<std::uint8_t> payload;
};

// Appends records. Not thread-safe; one writer per file. Keeps an index of what the file holds
// (when given a key function) so a writer can read its own records back, e.g. to re-send a
// missing range.
class RecordLogWriter {
 public:
  // Opens or creates path (mode 0644), scans it and cuts a damaged tail (see the policy above).
  // Throws RecordLogError naming the file for I/O errors and for a file that is not a log.
  explicit RecordLogWriter(const std::string& path, RecordIndex::KeyFn key = {});
  ~RecordLogWriter();
  RecordLogWriter(const RecordLogWriter&) = delete;
  RecordLogWriter& operator=(const RecordLogWriter&) = delete;

  // One write() of the whole record; returns its offset. Throws RecordLogError on I/O errors
  // (and leaves no partial record behind).
  std::uint64_t append(std::uint8_t kind, std::uint8_t version,
                       std::span<const std::uint8_t> payload);
  // fdatasync: survives power loss, not only a killed process.
  void sync();
  // The valid record at offset (pread; checks the CRC again), if there is one.
  [[nodiscard]] std::optional<OwnedRecord> read_at(std::uint64_t offset) const;

  [[nodiscard]] const OpenReport& open_report() const { return report_; }
  [[nodiscard]] const RecordIndex& index() const { return index_; }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  OpenReport report_;
  RecordIndex::KeyFn key_;
  RecordIndex index_;
};

}  // namespace ridanet::bha
