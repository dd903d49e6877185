#include "services/relay_station/synthetic_load.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "services/kit/endpoints.hpp"
#include "services/relay_station/wire_stats.hpp"

namespace ridanet::station {

void SyntheticLoadBha::start(relay::TimeNs now_ns) {
  auto p = params_;
  p.epoch_ns = 0;
  source_ = std::make_unique<relay::SyntheticSource>(p);
  // A restarted BHA resumes the schedule where model time is now.
  while (source_->next_ready_ns() < now_ns) source_->take();
}

void SyntheticLoadBha::attach(relay::Station& engine, relay::TimeNs now_ns, relay::TimeNs end_ns) {
  if (!saturate_packets_ || !source_) return;
  engine.set_uplink_feed(
      [this, end_ns](relay::TimeNs at_ns) -> std::optional<std::vector<uint8_t>> {
        if (at_ns >= end_ns || source_->next_sequence() >= *saturate_packets_) return std::nullopt;
        return source_->take().bytes;
      },
      now_ns);
}

void SyntheticLoadBha::poll(relay::TimeNs now_ns, relay::Station& engine) {
  if (!source_ || saturate_packets_) return;
  // A packet enters the radio at its ready time, as in the virtual air, not when the loop
  // woke: the loop's lag must not add to the latency the surface measures.
  while (auto pkt = source_->poll(now_ns))
    engine.submit_uplink(pkt->ready_ns, std::move(pkt->bytes));
}

relay::TimeNs SyntheticLoadBha::next_due_ns() const {
  return source_ && !saturate_packets_ ? source_->next_ready_ns() : relay::kNever;
}

SyntheticLoadSurface::SyntheticLoadSurface(bus::Participant& p, relay::SyntheticStreamParams params,
                                           double loss_timeout_s,
                                           std::optional<uint64_t> saturate_packets)
    : params_(params), loss_timeout_s_(loss_timeout_s), saturate_packets_(saturate_packets) {
  stats_ = kit::open_writer(p, topics::stream_stats);
}

void SyntheticLoadSurface::start(relay::TimeNs now_ns) {
  auto p = params_;
  p.epoch_ns = 0;
  replica_ = std::make_unique<relay::SyntheticSource>(p);
  auto* rep = replica_.get();
  // The throughput test has no schedule to time out against: a packet is missing only once a
  // later one arrived.
  const relay::TimeNs timeout_ns = saturate_packets_
                                       ? std::numeric_limits<relay::TimeNs>::max() / 2
                                       : static_cast<relay::TimeNs>(loss_timeout_s_ * 1e9);
  accounting_ = std::make_unique<relay::StreamAccounting>(
      p.stream_id, timeout_ns, [rep](uint32_t seq) { return rep->packet_bytes(seq); });
  if (saturate_packets_) {
    for (uint64_t k = 0; k < *saturate_packets_; ++k)
      accounting_->on_sent(static_cast<uint32_t>(k), now_ns, replica_->packet_octets());
    fmt::print(stderr, "surface: throughput test of {} packets\n", *saturate_packets_);
  } else {
    fmt::print(stderr, "surface: synthetic stream loss timeout {:.1f} s (model)\n",
               loss_timeout_s_);
  }
}

void SyntheticLoadSurface::poll(relay::TimeNs now_ns, relay::Station& /*engine*/) {
  if (!replica_ || saturate_packets_) return;
  while (replica_->next_ready_ns() <= now_ns) {
    const auto seq = replica_->next_sequence();
    accounting_->on_sent(seq, replica_->ready_ns(seq));
    replica_->take();
  }
}

relay::TimeNs SyntheticLoadSurface::next_due_ns() const {
  return replica_ ? replica_->next_ready_ns() : relay::kNever;
}

void SyntheticLoadSurface::deliver(relay::Direction d, std::span<const uint8_t> payload,
                                   relay::TimeNs arrival_ns) {
  if (d != relay::Direction::uplink || !accounting_) return;
  accounting_->on_received(payload, arrival_ns);
  last_delivery_ns_ = std::max(last_delivery_ns_, arrival_ns);
}

void SyntheticLoadSurface::publish(relay::TimeNs now_ns) {
  if (!accounting_) return;
  const double interval_s =
      static_cast<double>(replica_->samples_per_packet()) / params_.sample_rate_hz;
  StreamReportContext ctx;
  ctx.stream_id = params_.stream_id;
  ctx.report_time_ns = static_cast<uint64_t>(now_ns);
  ctx.offered_bps = static_cast<double>(replica_->packet_octets() * 8) / interval_s;
  ctx.route_changes = static_cast<uint32_t>(route_changes_);
  ctx.last_delivery_ns = static_cast<uint64_t>(last_delivery_ns_);
  stats_.write(to_stream_stats(accounting_->stats(now_ns), ctx));
}

void SyntheticLoadSurface::log_final(relay::TimeNs now_ns) {
  if (!accounting_) return;
  const auto a = accounting_->stats(now_ns);
  fmt::print(stderr,
             "stream {}: sent {} delivered {} missing {} in_flight {} corrupted_detected {} "
             "undetected {} duplicates {} goodput {:.1f} b/s latency p50 {:.2f} p99 {:.2f} "
             "max {:.2f} ms last delivery {:.6f} s\n",
             params_.stream_id, a.sent, a.delivered, a.missing, a.in_flight, a.corrupted_detected,
             a.undetected_corrupted, a.duplicates, a.goodput_bps, a.latency.p50_ms,
             a.latency.p99_ms, a.latency.max_ms, static_cast<double>(last_delivery_ns_) * 1e-9);
}

}  // namespace ridanet::station
