// What `ridanet sweep` writes, as pure functions: one row per run read from its summary JSON,
// the CSV (and its reader, so the file round-trips), and a self-contained SVG 1.1 plot of goodput
// and loss against the swept variable. No processes here, so it is testable.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ridanet::cli {

// One run of a sweep. A failed run keeps its value and exit code; its numbers are meaningless.
struct SweepRow {
  std::string value;  // the varied value as given on the command line
  bool ok = false;
  int exit_code = 0;
  uint64_t sent = 0;
  uint64_t delivered = 0;
  double loss_pct = 0.0;  // missing / (delivered + missing), as `ridanet measure` defines it
  double goodput_bps = 0.0;
  double latency_p50_ms = 0.0;
  double latency_p99_ms = 0.0;
  uint64_t retries = 0;  // summed over the stations of the run
  // Frames heard after a decision they could have changed, % of frames heard (summary
  // fidelity.late_share): above 0 the point is not exactly the model's.
  double late_pct = 0.0;
};

// A row from a run's summary (`ridanet up --summary`); throws std::runtime_error naming the
// missing or mistyped key.
SweepRow row_from_summary(const std::string& value, int exit_code, const nlohmann::json& summary);

// CSV, header first: `<variable>,status,exit_code,sent,delivered,loss_pct,goodput_bps,
// latency_p50_ms,latency_p99_ms,retries,late_pct`; status is `ok` or `failed` (numbers left
// empty).
std::string sweep_csv(const std::string& variable, const std::vector<SweepRow>& rows);
// Reads what sweep_csv wrote; throws std::runtime_error naming the line and field.
std::vector<SweepRow> parse_sweep_csv(const std::string& text, std::string* variable = nullptr);

// A linear axis from data to pixels, with "nice" ticks (1, 2, 5 x 10^k steps) that cover the data.
struct LinearAxis {
  double lo = 0.0, hi = 1.0;        // data range shown (first and last tick)
  double px_lo = 0.0, px_hi = 1.0;  // pixels of lo and hi (px_hi < px_lo for a y axis)
  std::vector<double> ticks;
  double to_px(double v) const { return px_lo + (v - lo) / (hi - lo) * (px_hi - px_lo); }
};
LinearAxis nice_axis(double data_min, double data_max, double px_lo, double px_hi,
                     int target_ticks = 5);

// The plot: x is the varied value (numeric when every value parses as a number, else one slot
// per value in order), left y goodput in kb/s, right y loss in %. Polylines id="goodput" and
// id="loss" join the successful runs; failed runs are marked on the x axis with their exit code.
// Tick labels carry class="tick-x", "tick-goodput", "tick-loss" so a reader can recover the axes.
std::string sweep_svg(const std::string& variable, const std::vector<SweepRow>& rows);

}  // namespace ridanet::cli
