// What `ridanet measure` shows, as pure functions of the latest surface/stream_stats and
// sim/station_stats samples: the per-hop table text, the end-to-end line, the accounting check
// and the summary JSON (same keys as `ridanet up --summary`). No DDS here, so it is testable.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ridanet/types.hpp"
#include "services/relay_station/wire_stats.hpp"

namespace ridanet::cli {

// One station as last heard, with how long ago (wall clock of the measuring process).
struct StationView {
  StationStats stats;
  double age_s = 0.0;
  double silent_after_s = 2.0;  // shown as silent once age_s exceeds this
  bool silent() const { return age_s > silent_after_s; }
};

// The accounting invariants of issue 4: sent = delivered + missing + in_flight, and no
// CRC-valid packet reached the surface with different bytes (undetected_corrupted == 0).
struct AccountingCheck {
  bool balanced = true;
  bool no_undetected_corruption = true;
  std::vector<std::string> problems;  // one sentence per violation, naming the stream
  bool ok() const { return balanced && no_undetected_corruption; }
};

// The end-to-end figures over all streams: counters summed, throughputs summed, latency
// percentiles the worst (largest) of the streams (percentiles of different streams cannot be
// merged from their summaries; with one stream they are that stream's).
struct EndToEnd {
  uint64_t sent = 0, delivered = 0, missing = 0, in_flight = 0;
  uint64_t corrupted_detected = 0, undetected_corrupted = 0, duplicates = 0;
  double offered_bps = 0.0, goodput_bps = 0.0;
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0, latency_max_ms = 0.0;
  uint64_t stream_route_changes = 0;
  uint64_t station_retries = 0;        // summed over stations
  uint64_t station_route_changes = 0;  // summed over stations
  // missing / (delivered + missing): the share of settled sequences that were lost, in %;
  // in-flight sequences are not yet lost or delivered. 0 when nothing has settled.
  double loss_pct = 0.0;
};

using station::kNoNextHop;

// How faithful the run was to the model: frames the stations could lock onto; those that
// reached a station after their start had been settled (late); and of those, the ones that came
// after an air decision at or after their start (CCA, preamble lock, reception, ACK timeout),
// which they might have changed (decisive). 0 decisive = the run is the model's; otherwise
// collisions and CCA outcomes are approximate, and running slower (--time-scale < 1) shrinks
// the delivery delay in model time.
struct Fidelity {
  uint64_t frames_heard = 0;
  uint64_t frames_late = 0;
  uint64_t frames_late_decisive = 0;
  // Conservative synchronisation (docs/station.md): messages on the air topic, promises broken
  // (0 unless a bug), and neighbours whose promise lost liveliness voided.
  uint64_t air_frames_sent = 0;
  uint64_t promises_sent = 0;
  uint64_t promise_violations = 0;
  uint64_t promise_voids = 0;
  // What the voids changed: frames not heard on either side of one, ACKs assumed.
  uint64_t frames_in_void = 0;
  uint64_t frames_deaf = 0;
  uint64_t acks_assumed = 0;
  [[nodiscard]] double late_share() const {
    return frames_heard == 0
               ? 0.0
               : static_cast<double>(frames_late_decisive) / static_cast<double>(frames_heard);
  }
};
Fidelity fidelity(const std::vector<StationView>& stations);

AccountingCheck check_accounting(const std::vector<StreamStats>& streams);
EndToEnd end_to_end(const std::vector<StreamStats>& streams,
                    const std::vector<StationView>& stations);

// The per-hop table, one row per station in station-id order, then the end-to-end line(s)
// and the accounting verdict. Plain text, no ANSI codes.
std::string render_view(const std::vector<StreamStats>& streams, std::vector<StationView> stations,
                        double elapsed_s);

// The summary: `sent`, `delivered`, `missing`, `in_flight`, `corrupted_detected`,
// `undetected_corrupted`, `duplicates`, `goodput_bps`, `latency_ms` {p50,p99,max}, `stations`
// [per-station counters], plus `offered_bps`, `loss_pct`, `retries`, `route_changes`,
// `streams` [per stream], `accounting` {balanced, undetected_zero, problems} and `fidelity`
// {frames_heard, frames_late, frames_late_decisive, late_share}.
nlohmann::json summary_json(const std::vector<StreamStats>& streams,
                            std::vector<StationView> stations, double elapsed_s);

}  // namespace ridanet::cli
