// `ridanet verify RUN_DIR [--json]`: compares every sample the surface delivered
// (RUN_DIR/surface.sdlog) with the capsule's own record of the same sequence number
// (RUN_DIR/capsule.sdlog), bit for bit on what the radio carries: sequence_number,
// sample_time_ns, interval_ns, gyro_radps, accel_mps2, mag_ut and flags bit 0 (bit 1 marks a
// re-sent copy; temperature is not carried by the radio). Logs are read, never modified.
//
// Counts: matched / mismatched / not_in_capsule partition the delivered samples (status OK or
// duplicate); flagged_corrupt are deliveries the surface itself marked CRC-failed (not
// compared, not counted as delivered); missing = capsule sequences never delivered, with their
// ranges; backfilled = deliveries that came as backfill; duplicates = deliveries of a sequence
// beyond its first. A torn tail of either log (what a crash leaves) is tolerated and reported.
// Exit 0 all delivered samples match; 1 a mismatch (or the capsule logged one sequence with two
// different contents); 2 bad input: missing folder or file, a log damaged mid-file or with an
// undecodable record (file and offset are named).
#include <fmt/format.h>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bha/sample_log.hpp"
#include "tools/ridanet/commands.hpp"

namespace ridanet::cli {

namespace {

namespace fs = std::filesystem;
using bha::LogDamage;

struct VerifyArgs {
  std::string run_dir;
  bool json = false;
};

constexpr std::size_t kListedMismatches = 20;
constexpr std::size_t kListedRangesHuman = 20;

[[noreturn]] void bad_input(const std::string& what) {
  std::fprintf(stderr, "ridanet verify: error: %s\n", what.c_str());
  throw Exit{2};
}

struct LogInfo {
  std::string path;
  std::uint64_t records = 0;
  std::uint64_t file_bytes = 0;
  std::optional<LogDamage> torn_tail;
};

// Reads one log through the visitor; a damaged middle or an undecodable record is bad input.
LogInfo read_log(const fs::path& path, const bha::SampleVisitor& visitor) {
  LogInfo info;
  info.path = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) bad_input(fmt::format("{}: no such file", info.path));
  try {
    const bha::SampleLogReader reader(info.path);
    const bha::ScanResult scan = reader.visit(visitor);
    info.records = scan.records;
    info.file_bytes = scan.file_bytes;
    if (scan.damage) {
      const LogDamage& d = *scan.damage;
      if (!d.torn_tail()) {
        bad_input(fmt::format(
            "{}: damaged record at offset {} ({}); valid records resume at offset {}: the log "
            "is damaged mid-file, not torn by a crash",
            info.path, d.offset, d.reason, *d.next_valid_offset));
      }
      info.torn_tail = d;
    }
  } catch (const bha::RecordLogError& e) {
    bad_input(e.what());
  }
  return info;
}

// Names of the radio-carried fields in which a and b differ, bit for bit.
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

struct Mismatch {
  std::uint32_t sequence = 0;
  std::uint64_t surface_offset = 0;
  std::vector<std::string> fields;
};

struct Report {
  LogInfo capsule_log, surface_log;
  std::uint64_t capsule_samples = 0, capsule_resent = 0, capsule_conflicts = 0, raw_samples = 0;
  std::uint64_t surface_samples = 0, matched = 0, mismatched = 0, missing = 0, backfilled = 0;
  std::uint64_t duplicates = 0, not_in_capsule = 0, flagged_corrupt = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> missing_ranges;
  std::vector<Mismatch> mismatches;  // the first kListedMismatches
  [[nodiscard]] bool ok() const { return mismatched == 0 && capsule_conflicts == 0; }
};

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

void print_json(const Report& r) {
  nlohmann::json j;
  j["capsule_log"] = log_json(r.capsule_log);
  j["surface_log"] = log_json(r.surface_log);
  j["capsule_samples"] = r.capsule_samples;
  j["surface_samples"] = r.surface_samples;
  j["matched"] = r.matched;
  j["mismatched"] = r.mismatched;
  j["missing"] = r.missing;
  j["backfilled"] = r.backfilled;
  j["duplicates"] = r.duplicates;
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
  const std::string text = j.dump(2) + "\n";
  std::fwrite(text.data(), 1, text.size(), stdout);
}

std::string torn_text(const LogInfo& l) {
  if (!l.torn_tail) return "";
  return fmt::format("; torn tail ignored: {} bytes at offset {} ({})", l.torn_tail->bytes,
                     l.torn_tail->offset, l.torn_tail->reason);
}

void print_human(const Report& r) {
  std::string out;
  out += fmt::format("capsule  {}: {} output samples, {} raw samples{}\n", r.capsule_log.path,
                     r.capsule_samples + r.capsule_resent, r.raw_samples, torn_text(r.capsule_log));
  out += fmt::format("surface  {}: {} delivered samples{}\n", r.surface_log.path, r.surface_samples,
                     torn_text(r.surface_log));
  out += fmt::format("capsule_samples  {}\n", r.capsule_samples);
  out += fmt::format("surface_samples  {}\n", r.surface_samples);
  out += fmt::format("matched          {}\n", r.matched);
  out += fmt::format("mismatched       {}\n", r.mismatched);
  out += fmt::format("missing          {}\n", r.missing);
  if (!r.missing_ranges.empty()) {
    std::string ranges;
    for (std::size_t i = 0; i < r.missing_ranges.size() && i < kListedRangesHuman; ++i) {
      const auto& [first, last] = r.missing_ranges[i];
      ranges += (i > 0 ? ", " : "") +
                (first == last ? fmt::format("{}", first) : fmt::format("{}-{}", first, last));
    }
    if (r.missing_ranges.size() > kListedRangesHuman) {
      ranges += fmt::format(" and {} more ranges", r.missing_ranges.size() - kListedRangesHuman);
    }
    out += fmt::format("  missing ranges {}\n", ranges);
  }
  out += fmt::format("backfilled       {}\n", r.backfilled);
  out += fmt::format("duplicates       {}\n", r.duplicates);
  if (r.not_in_capsule > 0) out += fmt::format("not_in_capsule   {}\n", r.not_in_capsule);
  if (r.flagged_corrupt > 0) out += fmt::format("flagged_corrupt  {}\n", r.flagged_corrupt);
  if (r.capsule_resent > 0) out += fmt::format("capsule_resent   {}\n", r.capsule_resent);
  if (r.capsule_conflicts > 0) {
    out += fmt::format("capsule_conflicts {} (one sequence logged twice with different content)\n",
                       r.capsule_conflicts);
  }
  for (const auto& m : r.mismatches) {
    std::string fields;
    for (const auto& f : m.fields) fields += (fields.empty() ? "" : ", ") + f;
    out += fmt::format("mismatch: sequence {} (surface.sdlog offset {}): {}\n", m.sequence,
                       m.surface_offset, fields);
  }
  if (r.mismatched > r.mismatches.size()) {
    out += fmt::format("... and {} more mismatched samples (--json lists the first {})\n",
                       r.mismatched - r.mismatches.size(), kListedMismatches);
  }
  out += r.ok() ? "result: OK, every compared sample equals the capsule's, bit for bit\n"
                : "result: MISMATCH\n";
  std::fwrite(out.data(), 1, out.size(), stdout);
}

void run_verify(const VerifyArgs& args) {
  const fs::path dir(args.run_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) bad_input(fmt::format("{}: no such run folder", args.run_dir));

  Report r;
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

  std::map<std::uint32_t, std::uint32_t> deliveries;
  r.surface_log = read_log(dir / bha::kSurfaceLogName,
                           {{},
                            [&](const DeliveredImu& d, std::uint64_t offset) {
                              ++r.surface_samples;
                              if (d.backfilled) ++r.backfilled;
                              if (d.status == IntegrityStatus::INTEGRITY_CRC_FAILED) {
                                ++r.flagged_corrupt;
                                return;
                              }
                              const std::uint32_t seq = d.sample.sequence_number;
                              if (deliveries[seq]++ > 0) ++r.duplicates;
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

  if (args.json) {
    print_json(r);
  } else {
    print_human(r);
  }
  if (!r.ok()) throw Exit{1};
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto args = std::make_shared<VerifyArgs>();
  auto* cmd = app.add_subcommand(
      "verify",
      "Compare every IMU sample the surface delivered with the capsule's own log, bit for bit.\n"
      "Reads RUN_DIR/capsule.sdlog and RUN_DIR/surface.sdlog (never modifies them) and reports\n"
      "capsule_samples, surface_samples, matched, mismatched, missing (with ranges), backfilled,\n"
      "duplicates. Exit 0 all match, 1 a mismatch, 2 bad input (missing or damaged log).");
  cmd->add_option("run_dir", args->run_dir, "run folder holding capsule.sdlog and surface.sdlog")
      ->required();
  cmd->add_flag("--json", args->json, "print the report as JSON (for scripts)");
  cmd->callback([args] { run_verify(*args); });
}

}  // namespace ridanet::cli
