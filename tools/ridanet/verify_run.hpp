// The comparison behind `ridanet verify` (and the `verify` block of a run's summary): every
// sample the surface delivered (RUN_DIR/surface.sdlog) against the capsule's own record of the
// same sequence number (RUN_DIR/capsule.sdlog), bit for bit on what the radio carries:
// sequence_number, sample_time_ns, interval_ns, gyro_radps, accel_mps2, mag_ut and flags bit 0
// (bit 1 marks a re-sent copy; temperature is not carried by the radio). Logs are read, never
// modified.
//
// Counts: matched / mismatched / not_in_capsule partition the delivered samples (status OK or
// duplicate); flagged_corrupt are deliveries the surface itself marked CRC-failed (not
// compared, not counted as delivered); missing = capsule sequences never delivered, with their
// ranges (capsule_last_sequence: the log's newest); backfilled = deliveries that came as
// backfill; duplicates = deliveries of a sequence beyond its first (the first
// kListedMismatches listed with both copies' arrival and kind); backfill_delay = what
// backfill costs in time: a backfilled sample's arrival at the surface minus its sample time
// (model s), median and maximum. A torn tail of either log (what a crash leaves) is tolerated
// and reported.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bha/record_log.hpp"
#include "ridanet/types.hpp"

namespace ridanet::cli {

// Bad input: a missing folder or file, a log damaged mid-file or with an undecodable record
// (the message names the file and offset).
class VerifyInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LogInfo {
  std::string path;
  std::uint64_t records = 0;
  std::uint64_t file_bytes = 0;
  std::optional<bha::LogDamage> torn_tail;
};

struct Mismatch {
  std::uint32_t sequence = 0;
  std::uint64_t surface_offset = 0;
  std::vector<std::string> fields;
};

// A second delivery of a sequence: when each copy arrived (model s) and whether it was re-sent
// from the capsule's log — which path delivered it twice.
struct Duplicate {
  std::uint32_t sequence = 0;
  double first_arrival_s = 0.0, arrival_s = 0.0;
  bool first_backfilled = false, backfilled = false;
};

struct VerifyReport {
  LogInfo capsule_log, surface_log;
  std::uint64_t capsule_samples = 0, capsule_resent = 0, capsule_conflicts = 0, raw_samples = 0;
  std::uint64_t surface_samples = 0, matched = 0, mismatched = 0, missing = 0, backfilled = 0;
  std::uint64_t duplicates = 0, not_in_capsule = 0, flagged_corrupt = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> missing_ranges;
  std::vector<Mismatch> mismatches;                                  // the first kListedMismatches
  std::vector<Duplicate> duplicate_copies;                           // the first kListedMismatches
  std::optional<double> backfill_delay_p50_s, backfill_delay_max_s;  // none backfilled: nullopt
  std::optional<std::uint32_t> capsule_last_sequence;  // the log's newest sample (none: empty)
  [[nodiscard]] bool ok() const { return mismatched == 0 && capsule_conflicts == 0; }
};

inline constexpr std::size_t kListedMismatches = 20;

// Throws VerifyInputError.
VerifyReport verify_run(const std::filesystem::path& run_dir);
nlohmann::json verify_json(const VerifyReport& r);
// Names of the radio-carried fields in which a and b differ, bit for bit.
std::vector<std::string> differing_fields(const ImuSample& a, const ImuSample& b);

}  // namespace ridanet::cli
