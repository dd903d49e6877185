#include "tools/ridanet/verify_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <map>

#include "bha/sample_log.hpp"
#include "relay/median.hpp"
#include "relay/serial_throughput.hpp"

namespace ridanet::cli {

namespace fs = std::filesystem;
using bha::LogDamage;

namespace {

[[noreturn]] void throw_bad(const std::string& what) {
  throw VerifyInputError(what);
}

// Reads one log through the visitor; a damaged middle or an undecodable record is bad input.
LogInfo read_log(const fs::path& path, const bha::SampleVisitor& visitor) {
  LogInfo info;
  info.path = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw_bad(fmt::format("{}: no such file", info.path));
  try {
    const bha::SampleLogReader reader(info.path);
    const bha::ScanResult scan = reader.visit(visitor);
    info.records = scan.records;
    info.file_bytes = scan.file_bytes;
    if (scan.damage) {
      const LogDamage& d = *scan.damage;
      if (!d.torn_tail()) {
        throw_bad(fmt::format(
            "{}: damaged record at offset {} ({}); valid records resume at offset {}: the log "
            "is damaged mid-file, not torn by a crash",
            info.path, d.offset, d.reason, *d.next_valid_offset));
      }
      info.torn_tail = d;
    }
  } catch (const bha::RecordLogError& e) {
    throw_bad(e.what());
  }
  return info;
}

// Names of the radio-carried fields in which a and b differ, bit for bit.
}  // namespace

std::vector<std::string> differing_fields(const ImuSample& a, const ImuSample& b) {
  std::vector<std::string> out;
  if (a.sequence_number != b.sequence_number) out.emplace_back("sequence_number");
  if (a.sample_time_ns != b.sample_time_ns) out.emplace_back("sample_time_ns");
  if (a.interval_ns != b.interval_ns) out.emplace_back("interval_ns");
  const auto vec = [&](const char* name, const std::array<double, 3>& x,
                       const std::array<double, 3>& y) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::bit_cast<std::uint64_t>(x[i]) != std::bit_cast<std::uint64_t>(y[i])) {
        out.push_back(fmt::format("{}[{}]", name, i));
      }
    }
  };
  vec("gyro_radps", a.gyro_radps, b.gyro_radps);
  vec("accel_mps2", a.accel_mps2, b.accel_mps2);
  vec("mag_ut", a.mag_ut, b.mag_ut);
  if ((a.flags & 1u) != (b.flags & 1u)) out.emplace_back("flags.bit0");
  return out;
}

namespace {

nlohmann::json log_json(const LogInfo& l) {
  nlohmann::json j{{"path", l.path}, {"records", l.records}, {"file_bytes", l.file_bytes}};
  if (l.torn_tail) {
    j["torn_tail"] = {{"offset", l.torn_tail->offset},
                      {"bytes", l.torn_tail->bytes},
                      {"reason", l.torn_tail->reason}};
  } else {
    j["torn_tail"] = nullptr;
  }
  return j;
}

}  // namespace

nlohmann::json verify_json(const VerifyReport& r) {
  nlohmann::json j;
  j["capsule_log"] = log_json(r.capsule_log);
  j["surface_log"] = log_json(r.surface_log);
  j["capsule_samples"] = r.capsule_samples;
  j["capsule_last_sequence"] =
      r.capsule_last_sequence ? nlohmann::json(*r.capsule_last_sequence) : nlohmann::json(nullptr);
  j["surface_samples"] = r.surface_samples;
  j["matched"] = r.matched;
  j["mismatched"] = r.mismatched;
  j["missing"] = r.missing;
  j["backfilled"] = r.backfilled;
  j["backfill_delay_s"] = r.backfill_delay_p50_s ? nlohmann::json{{"p50", *r.backfill_delay_p50_s},
                                                                  {"max", *r.backfill_delay_max_s}}
                                                 : nlohmann::json(nullptr);
  j["duplicates"] = r.duplicates;
  j["duplicate_copies"] = nlohmann::json::array();
  for (const auto& d : r.duplicate_copies) {
    j["duplicate_copies"].push_back({{"sequence", d.sequence},
                                     {"first_arrival_s", d.first_arrival_s},
                                     {"first_backfilled", d.first_backfilled},
                                     {"arrival_s", d.arrival_s},
                                     {"backfilled", d.backfilled}});
  }
  j["not_in_capsule"] = r.not_in_capsule;
  j["flagged_corrupt"] = r.flagged_corrupt;
  j["capsule_resent"] = r.capsule_resent;
  j["capsule_conflicts"] = r.capsule_conflicts;
  j["raw_samples"] = r.raw_samples;
  j["missing_ranges"] = nlohmann::json::array();
  for (const auto& [first, last] : r.missing_ranges) {
    j["missing_ranges"].push_back({{"first", first}, {"last", last}});
  }
  j["mismatches"] = nlohmann::json::array();
  for (const auto& m : r.mismatches) {
    j["mismatches"].push_back(
        {{"sequence", m.sequence}, {"surface_offset", m.surface_offset}, {"fields", m.fields}});
  }
  j["ok"] = r.ok();
  return j;
}

VerifyReport verify_run(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_bad(fmt::format("{}: no such run folder", dir.string()));

  VerifyReport r;
  std::map<std::uint32_t, ImuSample> capsule;
  r.capsule_log = read_log(dir / bha::kCapsuleLogName,
                           {[&](const ImuSample& s, std::uint64_t) {
                              const auto [it, fresh] = capsule.emplace(s.sequence_number, s);
                              if (!fresh) {
                                ++r.capsule_resent;
                                if (!differing_fields(it->second, s).empty()) ++r.capsule_conflicts;
                              }
                            },
                            {},
                            [&](const bha::RawImuSample&, std::uint64_t) { ++r.raw_samples; }});
  r.capsule_samples = capsule.size();
  if (!capsule.empty()) r.capsule_last_sequence = capsule.rbegin()->first;

  struct FirstCopy {
    std::uint32_t copies = 0;
    double arrival_s = 0.0;
    bool backfilled = false;
  };
  std::map<std::uint32_t, FirstCopy> deliveries;
  std::vector<double> backfill_delays_s;
  r.surface_log =
      read_log(dir / bha::kSurfaceLogName,
               {{},
                [&](const DeliveredImu& d, std::uint64_t offset) {
                  ++r.surface_samples;
                  if (d.backfilled) {
                    ++r.backfilled;
                    backfill_delays_s.push_back((static_cast<double>(d.arrival_time_ns) -
                                                 static_cast<double>(d.sample.sample_time_ns)) *
                                                1e-9);
                  }
                  if (d.status == IntegrityStatus::INTEGRITY_CRC_FAILED) {
                    ++r.flagged_corrupt;
                    return;
                  }
                  const std::uint32_t seq = d.sample.sequence_number;
                  const double arrival_s = static_cast<double>(d.arrival_time_ns) * 1e-9;
                  FirstCopy& first = deliveries[seq];
                  if (first.copies++ == 0) {
                    first.arrival_s = arrival_s;
                    first.backfilled = d.backfilled;
                  } else {
                    ++r.duplicates;
                    if (r.duplicate_copies.size() < kListedMismatches)
                      r.duplicate_copies.push_back(
                          {seq, first.arrival_s, arrival_s, first.backfilled, d.backfilled});
                  }
                  const auto it = capsule.find(seq);
                  if (it == capsule.end()) {
                    ++r.not_in_capsule;
                    return;
                  }
                  auto fields = differing_fields(it->second, d.sample);
                  if (fields.empty()) {
                    ++r.matched;
                    return;
                  }
                  ++r.mismatched;
                  if (r.mismatches.size() < kListedMismatches) {
                    r.mismatches.push_back({seq, offset, std::move(fields)});
                  }
                },
                {}});

  for (const auto& [seq, sample] : capsule) {
    if (deliveries.count(seq) != 0) continue;
    ++r.missing;
    if (!r.missing_ranges.empty() && r.missing_ranges.back().second + 1 == seq) {
      r.missing_ranges.back().second = seq;
    } else {
      r.missing_ranges.emplace_back(seq, seq);
    }
  }
  if (!backfill_delays_s.empty()) {
    r.backfill_delay_p50_s = relay::median(backfill_delays_s);
    r.backfill_delay_max_s = *std::max_element(backfill_delays_s.begin(), backfill_delays_s.end());
  }

  return r;
}

}  // namespace ridanet::cli
