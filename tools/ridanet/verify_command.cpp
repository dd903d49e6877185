// `ridanet verify RUN_DIR [--json]`: every sample the surface delivered against the capsule's
// own log, bit for bit (tools/ridanet/verify_run.hpp says what is compared and counted).
// Exit 0 all delivered samples match; 1 a mismatch (or the capsule logged one sequence with two
// different contents); 2 bad input: missing folder or file, a log damaged mid-file or with an
// undecodable record (file and offset are named).
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>

#include "tools/ridanet/commands.hpp"
#include "tools/ridanet/verify_run.hpp"

namespace ridanet::cli {

namespace {

struct VerifyArgs {
  std::string run_dir;
  bool json = false;
};

constexpr std::size_t kListedRangesHuman = 20;

std::string torn_text(const LogInfo& l) {
  if (!l.torn_tail) return "";
  return fmt::format("; torn tail ignored: {} bytes at offset {} ({})", l.torn_tail->bytes,
                     l.torn_tail->offset, l.torn_tail->reason);
}

void print_human(const VerifyReport& r) {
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
  if (r.backfill_delay_p50_s)
    out += fmt::format("  backfill delay p50 {:.2f} s, max {:.2f} s (arrival - sample time)\n",
                       *r.backfill_delay_p50_s, *r.backfill_delay_max_s);
  out += fmt::format("duplicates       {}\n", r.duplicates);
  for (const auto& d : r.duplicate_copies) {
    out += fmt::format("  sequence {}: {} copy at {:.3f} s, {} copy at {:.3f} s\n", d.sequence,
                       d.first_backfilled ? "backfilled" : "live", d.first_arrival_s,
                       d.backfilled ? "backfilled" : "live", d.arrival_s);
  }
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
  VerifyReport r;
  try {
    r = verify_run(args.run_dir);
  } catch (const VerifyInputError& e) {
    std::fprintf(stderr, "ridanet verify: error: %s\n", e.what());
    throw Exit{2};
  }
  if (args.json) {
    const std::string text = verify_json(r).dump(2) + "\n";
    std::fwrite(text.data(), 1, text.size(), stdout);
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
