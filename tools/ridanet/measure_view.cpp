#include "tools/ridanet/measure_view.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace ridanet::cli {
namespace {

void sort_by_id(std::vector<StationView>& stations) {
  std::sort(stations.begin(), stations.end(), [](const StationView& a, const StationView& b) {
    return a.stats.station_id < b.stats.station_id;
  });
}

std::string kbps(double bps) {
  return fmt::format("{:.2f} kb/s", bps / 1000.0);
}

nlohmann::json station_json(const StationView& v) {
  const auto& s = v.stats;
  return {
      {"station_id", s.station_id},
      {"frames_tx", s.frames_tx},
      {"frames_rx_ok", s.frames_rx_ok},
      {"frames_rx_fcs_error", s.frames_rx_fcs_error},
      {"frames_heard", s.frames_heard},
      {"frames_rx_late", s.frames_rx_late},
      {"frames_rx_late_decisive", s.frames_rx_late_decisive},
      {"acks_rx", s.acks_rx},
      {"retries", s.retries},
      {"cca_failures", s.cca_failures},
      {"drops_queue_full", s.drops_queue_full},
      {"drops_retry_exhausted", s.drops_retry_exhausted},
      {"forwarded", s.forwarded},
      {"queue_depth", s.queue_depth},
      {"neighbours_heard", s.neighbours_heard},
      {"neighbours_expected", s.neighbours_expected},
      {"next_hop", s.next_hop == kNoNextHop ? nlohmann::json(nullptr) : nlohmann::json(s.next_hop)},
      {"route_changes", s.route_changes},
      {"rssi_dbm", s.rssi_dbm},
      {"lqi", s.lqi},
      {"per_measured", s.per_measured},
      {"charge_used_mah", s.charge_used_mah},
      {"last_report_age_s", v.age_s},
      {"silent", v.silent()}};
}

}  // namespace

AccountingCheck check_accounting(const std::vector<StreamStats>& streams) {
  AccountingCheck c;
  for (const auto& s : streams) {
    const uint64_t settled = s.delivered + s.missing + s.in_flight;
    if (settled != s.sent) {
      c.balanced = false;
      c.problems.push_back(fmt::format(
          "stream {}: sent {} != delivered {} + missing {} + in_flight {} (= {}); the surface "
          "ledger lost track of {} sequence(s)",
          s.stream_id, s.sent, s.delivered, s.missing, s.in_flight, settled,
          settled > s.sent ? settled - s.sent : s.sent - settled));
    }
    if (s.undetected_corrupted != 0) {
      c.no_undetected_corruption = false;
      c.problems.push_back(fmt::format(
          "stream {}: {} packet(s) passed the CRC-32 with bytes different from what was sent "
          "(undetected corruption)",
          s.stream_id, s.undetected_corrupted));
    }
  }
  return c;
}

Fidelity fidelity(const std::vector<StationView>& stations) {
  Fidelity f;
  for (const auto& v : stations) {
    f.frames_heard += v.stats.frames_heard;
    f.frames_late += v.stats.frames_rx_late;
    f.frames_late_decisive += v.stats.frames_rx_late_decisive;
    f.air_frames_sent += v.stats.air_frames_sent;
    f.promises_sent += v.stats.promises_sent;
    f.promise_violations += v.stats.promise_violations;
    f.promise_voids += v.stats.promise_voids;
    f.frames_in_void += v.stats.frames_in_void;
    f.frames_deaf += v.stats.frames_deaf;
    f.acks_assumed += v.stats.acks_assumed;
  }
  return f;
}

EndToEnd end_to_end(const std::vector<StreamStats>& streams,
                    const std::vector<StationView>& stations) {
  EndToEnd e;
  for (const auto& s : streams) {
    e.sent += s.sent;
    e.delivered += s.delivered;
    e.missing += s.missing;
    e.in_flight += s.in_flight;
    e.corrupted_detected += s.corrupted_detected;
    e.undetected_corrupted += s.undetected_corrupted;
    e.duplicates += s.duplicates;
    e.offered_bps += s.offered_bps;
    e.goodput_bps += s.goodput_bps;
    e.latency_p50_ms = std::max(e.latency_p50_ms, s.latency_p50_ms);
    e.latency_p99_ms = std::max(e.latency_p99_ms, s.latency_p99_ms);
    e.latency_max_ms = std::max(e.latency_max_ms, s.latency_max_ms);
    e.stream_route_changes += s.route_changes;
  }
  for (const auto& v : stations) {
    e.station_retries += v.stats.retries;
    e.station_route_changes += v.stats.route_changes;
  }
  const uint64_t settled = e.delivered + e.missing;
  e.loss_pct =
      settled == 0 ? 0.0 : 100.0 * static_cast<double>(e.missing) / static_cast<double>(settled);
  return e;
}

std::string render_view(const std::vector<StreamStats>& streams, std::vector<StationView> stations,
                        double elapsed_s) {
  sort_by_id(stations);
  std::string out = fmt::format("ridanet measure: {} station(s), {} stream(s), {:.1f} s\n",
                                stations.size(), streams.size(), elapsed_s);
  out += fmt::format(
      "{:>4} {:>9} {:>9} {:>7} {:>7} {:>6} {:>7} {:>7} {:>9} {:>5} {:>4} {:>5} "
      "{:>8} {:>8} {:>9} {:>5} {:>6}\n",
      "stn", "tx", "rx_ok", "fcs_err", "retries", "cca_f", "drop_q", "drop_rt", "forwarded",
      "queue", "next", "route", "rssi_dBm", "PER", "mAh", "heard", "age_s");
  for (const auto& v : stations) {
    const auto& s = v.stats;
    out += fmt::format(
        "{:>4} {:>9} {:>9} {:>7} {:>7} {:>6} {:>7} {:>7} {:>9} {:>5} {:>4} {:>5} "
        "{:>8.1f} {:>8.5f} {:>9.3f} {:>2}/{:<2} {:>6.1f}{}\n",
        s.station_id, s.frames_tx, s.frames_rx_ok, s.frames_rx_fcs_error, s.retries, s.cca_failures,
        s.drops_queue_full, s.drops_retry_exhausted, s.forwarded, s.queue_depth,
        s.next_hop == kNoNextHop ? std::string("-") : std::to_string(s.next_hop), s.route_changes,
        s.rssi_dbm, s.per_measured, s.charge_used_mah, s.neighbours_heard, s.neighbours_expected,
        v.age_s, v.silent() ? "  SILENT" : "");
  }
  if (streams.empty()) {
    out += "end to end: no surface/stream_stats heard yet (is the surface station running?)\n";
    return out;
  }
  for (const auto& s : streams) {
    const uint64_t settled = s.delivered + s.missing;
    const double loss =
        settled == 0 ? 0.0 : 100.0 * static_cast<double>(s.missing) / static_cast<double>(settled);
    out += fmt::format(
        "stream {}: offered {}, delivered {}, loss {:.2f} % ({} missing, {} delivered, {} in "
        "flight of {} sent), latency p50 {:.1f} / p99 {:.1f} / max {:.1f} ms, corrupted-and-caught "
        "{}, undetected {}, duplicates {}, route changes {}\n",
        s.stream_id, kbps(s.offered_bps), kbps(s.goodput_bps), loss, s.missing, s.delivered,
        s.in_flight, s.sent, s.latency_p50_ms, s.latency_p99_ms, s.latency_max_ms,
        s.corrupted_detected, s.undetected_corrupted, s.duplicates, s.route_changes);
  }
  const auto e = end_to_end(streams, stations);
  out += fmt::format("stations: retries {}, route changes {}\n", e.station_retries,
                     e.station_route_changes);
  if (const auto f = fidelity(stations); f.frames_late_decisive > 0) {
    out += fmt::format(
        "fidelity: {} of {} frames heard ({:.2f} %) arrived after decisions they could have "
        "changed; CCA and collision outcomes are approximate (run slower: --time-scale < 1)\n",
        f.frames_late_decisive, f.frames_heard, 100.0 * f.late_share());
  }
  const auto check = check_accounting(streams);
  if (check.ok()) {
    out += "accounting: OK (sent = delivered + missing + in_flight; undetected corruption 0)\n";
  } else {
    out += "!!! ACCOUNTING VIOLATED !!!\n";
    for (const auto& p : check.problems) out += "!!! " + p + "\n";
  }
  return out;
}

nlohmann::json summary_json(const std::vector<StreamStats>& streams,
                            std::vector<StationView> stations, double elapsed_s) {
  sort_by_id(stations);
  const auto e = end_to_end(streams, stations);
  const auto check = check_accounting(streams);
  nlohmann::json j;
  j["sent"] = e.sent;
  j["delivered"] = e.delivered;
  j["missing"] = e.missing;
  j["in_flight"] = e.in_flight;
  j["corrupted_detected"] = e.corrupted_detected;
  j["undetected_corrupted"] = e.undetected_corrupted;
  j["duplicates"] = e.duplicates;
  j["offered_bps"] = e.offered_bps;
  j["goodput_bps"] = e.goodput_bps;
  j["loss_pct"] = e.loss_pct;
  j["latency_ms"] = {
      {"p50", e.latency_p50_ms}, {"p99", e.latency_p99_ms}, {"max", e.latency_max_ms}};
  j["retries"] = e.station_retries;
  j["route_changes"] = e.stream_route_changes;
  j["elapsed_s"] = elapsed_s;
  j["streams"] = nlohmann::json::array();
  for (const auto& s : streams)
    j["streams"].push_back(
        {{"stream_id", s.stream_id},
         {"sent", s.sent},
         {"delivered", s.delivered},
         {"missing", s.missing},
         {"in_flight", s.in_flight},
         {"corrupted_detected", s.corrupted_detected},
         {"undetected_corrupted", s.undetected_corrupted},
         {"duplicates", s.duplicates},
         {"offered_bps", s.offered_bps},
         {"goodput_bps", s.goodput_bps},
         {"latency_ms",
          {{"p50", s.latency_p50_ms}, {"p99", s.latency_p99_ms}, {"max", s.latency_max_ms}}},
         {"route_changes", s.route_changes},
         {"last_delivery_s", static_cast<double>(s.last_delivery_ns) * 1e-9}});
  j["stations"] = nlohmann::json::array();
  for (const auto& v : stations) j["stations"].push_back(station_json(v));
  const auto f = fidelity(stations);
  j["fidelity"] = {
      {"frames_heard", f.frames_heard},
      {"frames_late", f.frames_late},
      {"frames_late_decisive", f.frames_late_decisive},
      {"late_share", f.late_share()},
      {"air_frames_sent", f.air_frames_sent},
      {"promises_sent", f.promises_sent},
      {"promises_per_frame", f.air_frames_sent ? static_cast<double>(f.promises_sent) /
                                                     static_cast<double>(f.air_frames_sent)
                                               : 0.0},
      {"promise_violations", f.promise_violations},
      {"promise_voids", f.promise_voids},
      {"frames_in_void", f.frames_in_void},
      {"frames_deaf", f.frames_deaf},
      {"acks_assumed", f.acks_assumed}};
  nlohmann::json voids = nlohmann::json::array();
  for (const auto& v : stations)
    if (v.stats.promise_voids > 0)
      voids.push_back({{"station", v.stats.station_id},
                       {"from_s", static_cast<double>(v.stats.void_from_ns) * 1e-9},
                       {"to_s", static_cast<double>(v.stats.void_to_ns) * 1e-9}});
  // Where a station went ahead without a lost neighbour's promise (the last such window each).
  j["fidelity"]["void_windows"] = voids;
  j["accounting"] = {{"balanced", check.balanced},
                     {"undetected_zero", check.no_undetected_corruption},
                     {"problems", check.problems}};
  return j;
}

}  // namespace ridanet::cli
