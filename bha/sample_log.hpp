// Typed records on the record log (bha/record_log.hpp): what the capsule measured and published,
// and what the surface delivered, byte-exact (doubles bit for bit), so a run can be compared
// sample by sample afterwards (`ridanet verify`) and missing ranges re-sent from the capsule.
//
// The capsule writes RUN_DIR/capsule.sdlog: every raw sensor sample at the full 150 Hz
// (kind raw_sample) and every output sample it published (kind output_sample, ImuSample).
// The surface writes RUN_DIR/surface.sdlog: every sample it delivered (kind delivered_sample,
// DeliveredImu).
//
// Payloads, version 1, little-endian, no padding:
//   output_sample (1), 100 bytes: capsule_id u32, sequence_number u32, sample_time_ns u64,
//     interval_ns u32, gyro_radps f64[3], accel_mps2 f64[3], mag_ut f64[3],
//     temperature_degc f32, flags u32
//   delivered_sample (2), 117 bytes: capsule_id u32, sample (the 100 bytes above),
//     arrival_time_ns u64, status u32 (IntegrityStatus), backfilled u8 (0 or 1)
//   raw_sample (3), 88 bytes: sequence u32, time_ns u64, gyro_radps f64[3], accel_mps2 f64[3],
//     mag_ut f64[3], temperature_degc f32
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <ridanet/types.hpp>

#include "bha/record_log.hpp"

namespace ridanet::bha {

inline constexpr std::string_view kCapsuleLogName = "capsule.sdlog";
inline constexpr std::string_view kSurfaceLogName = "surface.sdlog";

enum class SampleRecordKind : std::uint8_t {
  output_sample = 1,     // ImuSample the capsule published
  delivered_sample = 2,  // DeliveredImu the surface delivered
  raw_sample = 3,        // RawImuSample at the sensor rate
};
inline constexpr std::uint8_t kSampleRecordVersion = 1;
inline constexpr std::size_t kOutputSamplePayloadBytes = 100;
inline constexpr std::size_t kDeliveredSamplePayloadBytes = 117;
inline constexpr std::size_t kRawSamplePayloadBytes = 88;

// One sensor reading at the full sensor rate (150 Hz, thesis §2.1.3.4), before any averaging.
struct RawImuSample {
  std::uint32_t sequence = 0;  // counts raw samples from 0; the index key of raw records
  std::uint64_t time_ns = 0;
  std::array<double, 3> gyro_radps{};
  std::array<double, 3> accel_mps2{};
  std::array<double, 3> mag_ut{};
  float temperature_degc = 0.0f;
  bool operator==(const RawImuSample&) const = default;
};

std::vector<std::uint8_t> encode_payload(const ImuSample& s);
std::vector<std::uint8_t> encode_payload(const DeliveredImu& s);
std::vector<std::uint8_t> encode_payload(const RawImuSample& s);

// Decoding fails (std::nullopt, and *why says what) on a wrong length or an invalid bool.
std::optional<ImuSample> decode_output_sample(std::span<const std::uint8_t> payload,
                                              std::string* why = nullptr);
std::optional<DeliveredImu> decode_delivered_sample(std::span<const std::uint8_t> payload,
                                                    std::string* why = nullptr);
std::optional<RawImuSample> decode_raw_sample(std::span<const std::uint8_t> payload,
                                              std::string* why = nullptr);

// The sequence a record is indexed by (for RecordIndex): sequence_number of output and
// delivered samples, sequence of raw samples; nothing for other kinds or undecodable records.
std::optional<std::uint32_t> sample_record_sequence(const RecordView& record);

class SampleLogWriter {
 public:
  // Opens or creates the log; a torn tail is cut (open_report() says what). Throws
  // RecordLogError.
  explicit SampleLogWriter(const std::string& path);

  std::uint64_t append(const ImuSample& s);
  std::uint64_t append(const DeliveredImu& s);
  std::uint64_t append(const RawImuSample& s);
  void sync() { log_.sync(); }

  // What this log holds (read back through the writer's own index, e.g. for a backfill
  // request), by sequence, then file order.
  std::vector<ImuSample> output_samples(std::uint32_t first, std::uint32_t last) const;

  [[nodiscard]] const OpenReport& open_report() const { return log_.open_report(); }
  [[nodiscard]] const std::string& path() const { return log_.path(); }

 private:
  RecordLogWriter log_;
};

// Thrown for a record whose CRC is right but whose payload does not decode (wrong length for
// its kind and version, an unknown version): the writer and reader disagree.
class SampleLogError : public RecordLogError {
 public:
  using RecordLogError::RecordLogError;
};

struct SampleVisitor {
  std::function<void(const ImuSample&, std::uint64_t offset)> output;
  std::function<void(const DeliveredImu&, std::uint64_t offset)> delivered;
  std::function<void(const RawImuSample&, std::uint64_t offset)> raw;
};

struct SampleLogCounts {
  std::uint64_t output = 0;
  std::uint64_t delivered = 0;
  std::uint64_t raw = 0;
  std::uint64_t other = 0;  // records of kinds this reader does not know (skipped)
};

class SampleLogReader {
 public:
  // Throws RecordLogError when the file cannot be opened.
  explicit SampleLogReader(const std::string& path);

  // Visits every valid record in file order, up to the first damaged one. Throws
  // SampleLogError (path, offset) for a record of a known kind that does not decode.
  ScanResult visit(const SampleVisitor& visitor, SampleLogCounts* counts = nullptr) const;

  // Records of one kind whose sequence lies in [first, last], by sequence, then file order.
  std::vector<ImuSample> output_samples(std::uint32_t first, std::uint32_t last) const;
  std::vector<DeliveredImu> delivered_samples(std::uint32_t first, std::uint32_t last) const;
  std::vector<RawImuSample> raw_samples(std::uint32_t first, std::uint32_t last) const;

  [[nodiscard]] const RecordLogReader& records() const { return reader_; }
  // Built on first use (a plain visit() does not need it).
  [[nodiscard]] const RecordIndex& index() const;

 private:
  RecordLogReader reader_;
  mutable std::optional<RecordIndex> index_;
};

}  // namespace ridanet::bha
