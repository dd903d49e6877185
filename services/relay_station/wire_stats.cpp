#include "services/relay_station/wire_stats.hpp"

namespace ridanet::station {
namespace {

uint64_t drops(const relay::StationCounters& c, relay::DropReason r) {
  return c.drops[static_cast<std::size_t>(r)];
}

}  // namespace

StationStats to_station_stats(const relay::StationConfig& cfg, const relay::StationCounters& c,
                              uint32_t neighbours_heard, uint64_t report_time_ns) {
  StationStats s;
  s.station_id = static_cast<uint32_t>(cfg.index);
  s.report_time_ns = report_time_ns;
  s.neighbours_expected = static_cast<uint32_t>(cfg.neighbours.size());
  s.neighbours_heard = neighbours_heard;
  s.frames_tx = c.frames_tx;
  s.frames_rx_ok = c.rx_ok;
  s.frames_rx_fcs_error = c.rx_fcs_error;
  s.frames_heard = c.heard;
  s.frames_rx_late = c.rx_late;
  s.frames_rx_late_decisive = c.rx_late_decisive;
  s.acks_rx = c.acks_rx;
  s.retries = c.retries;
  s.cca_failures = drops(c, relay::DropReason::channel_access_failure);
  s.drops_queue_full = drops(c, relay::DropReason::queue_full);
  s.drops_retry_exhausted = drops(c, relay::DropReason::retries_exhausted);
  s.forwarded = c.forwarded;
  s.queue_depth = static_cast<uint32_t>(c.queue_depth);
  s.next_hop = c.next_hop_up < 0 ? kNoNextHop : static_cast<uint32_t>(c.next_hop_up);
  s.route_changes = static_cast<uint32_t>(c.route_changes);
  s.rssi_dbm = static_cast<float>(c.last_rssi_dbm);
  s.lqi = static_cast<float>(c.last_lqi);
  s.per_measured = c.measured_uplink_per;
  s.charge_used_mah = c.charge_used_mah();
  return s;
}

ridanet::StreamStats to_stream_stats(const relay::StreamStats& st, const StreamReportContext& ctx) {
  ridanet::StreamStats out;
  out.stream_id = ctx.stream_id;
  out.report_time_ns = ctx.report_time_ns;
  out.sent = st.sent;
  out.delivered = st.delivered;
  out.missing = st.missing;
  out.in_flight = st.in_flight;
  out.corrupted_detected = st.corrupted_detected;
  out.undetected_corrupted = st.undetected_corrupted;
  out.duplicates = st.duplicates;
  out.offered_bps = ctx.offered_bps;
  out.goodput_bps = st.goodput_bps;
  out.latency_p50_ms = st.latency.p50_ms;
  out.latency_p99_ms = st.latency.p99_ms;
  out.latency_max_ms = st.latency.max_ms;
  out.route_changes = ctx.route_changes;
  out.last_delivery_ns = ctx.last_delivery_ns;
  return out;
}

}  // namespace ridanet::station
