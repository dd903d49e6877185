#include "services/relay_station/surface_bridge.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bha/imu_flags.hpp"
#include "relay/imu_packet.hpp"
#include "services/kit/endpoints.hpp"
#include "services/relay_station/control_packets.hpp"

namespace ridanet::station {
namespace {

constexpr double kMicroteslaPerGauss = 100.0;  // 1 G = 1e-4 T
// 1250-CPR quadrature encoder: 5000 counts per revolution (thesis App. A).
constexpr double kRadPerCount = 2.0 * 3.14159265358979323846 / 5000.0;

}  // namespace

SurfaceBridge::SurfaceBridge(bus::Participant& p, SurfaceParams params, Doorbell& bell,
                             std::function<void(const DeliveredImu&)> on_delivered)
    : params_(params), on_delivered_(std::move(on_delivered)), asker_([&] {
        relay::BackfillAskerParams a;
        a.after_ns = static_cast<relay::TimeNs>(params.backfill_after_s * 1e9);
        a.max_ranges = params.backfill_max_ranges;
        a.initial_rto_ns = relay::initial_backfill_rto_ns(
            params.hops, static_cast<relay::TimeNs>(params.per_hop_s * 1e9));
        return a;
      }()) {
  imu_out_ = kit::open_writer(p, topics::surface_imu);
  encoder_out_ = kit::open_writer(p, topics::surface_encoder);
  status_out_ = kit::open_writer(p, topics::surface_motor_status);
  stats_out_ = kit::open_writer(p, topics::stream_stats);
  bus::Reader<MotorCommand>::Handlers hc;
  hc.on_data = [this, &bell](const MotorCommand& c, const bus::SampleInfo&) {
    {
      std::lock_guard lk(mu_);
      downlink_.push_back(encode_motor_command(c));
    }
    bell.ring();
  };
  cmd_in_ = kit::open_reader(p, topics::surface_motor_cmd, std::move(hc));
  bus::Reader<BackfillRequest>::Handlers hb;
  hb.on_data = [this, &bell](const BackfillRequest& r, const bus::SampleInfo&) {
    {
      std::lock_guard lk(mu_);
      downlink_.push_back(encode_backfill_request(r));
    }
    bell.ring();
  };
  backfill_in_ = kit::open_reader(p, topics::surface_backfill, std::move(hb));
}

void SurfaceBridge::start(relay::TimeNs now_ns) {
  started_ = true;
  next_backfill_check_ns_ = now_ns + static_cast<relay::TimeNs>(params_.backfill_period_s * 1e9);
}

void SurfaceBridge::poll(relay::TimeNs now_ns, relay::Station& engine) {
  std::deque<std::vector<uint8_t>> down;
  {
    std::lock_guard lk(mu_);
    down.swap(downlink_);
  }
  for (auto& d : down) engine.submit_downlink(now_ns, std::move(d));
  if (!started_) return;
  if (now_ns >= next_backfill_check_ns_) {
    ask_backfill(now_ns, engine);
    next_backfill_check_ns_ = now_ns + static_cast<relay::TimeNs>(params_.backfill_period_s * 1e9);
  } else if (now_ns >= asker_.next_reask_ns()) {
    ask_backfill(now_ns, engine);
  }
}

void SurfaceBridge::ask_backfill(relay::TimeNs now_ns, relay::Station& engine) {
  for (const auto& k : asker_.due(now_ns, ledger_)) {
    BackfillRequest req;
    req.capsule_id = params_.capsule_id;
    req.request_id = next_request_id_++;
    req.first_sequence = k.range.first;
    req.last_sequence = k.range.last;
    engine.submit_downlink(now_ns, encode_backfill_request(req));
    ++backfill_requests_;
    if (k.attempt > 1)
      fmt::print(stderr,
                 "surface at {:.3f} s: asked for samples {}-{} again (request {}, attempt {}, "
                 "timeout {:.2f} s)\n",
                 static_cast<double>(now_ns) * 1e-9, k.range.first, k.range.last, req.request_id,
                 k.attempt, static_cast<double>(asker_.rto_ns()) * 1e-9);
    else
      fmt::print(stderr, "surface at {:.3f} s: asked for samples {}-{} (request {})\n",
                 static_cast<double>(now_ns) * 1e-9, k.range.first, k.range.last, req.request_id);
  }
}

relay::TimeNs SurfaceBridge::next_due_ns() const {
  return started_ ? std::min(next_backfill_check_ns_, asker_.next_reask_ns()) : relay::kNever;
}

void SurfaceBridge::deliver(relay::Direction d, std::span<const uint8_t> payload,
                            relay::TimeNs arrival_ns) {
  if (d != relay::Direction::uplink) return;
  if (control_stream_of(payload) == kMotorStatusStreamId) {
    if (auto s = decode_motor_status(payload)) {
      ++statuses_;
      status_out_.write(*s);
    } else {
      ++packets_bad_crc_;
    }
    return;
  }
  const auto r = relay::decode_imu_packet(payload);
  if (!r.ok() || r.packet.stream_id != params_.capsule_id) {
    ++packets_bad_crc_;
    return;
  }
  ++packets_ok_;
  if (first_arrival_ns_ < 0) first_arrival_ns_ = arrival_ns;
  delivered_octets_ += payload.size();
  const auto& pkt = r.packet;
  for (std::size_t i = 0; i < pkt.samples.size(); ++i) {
    const auto& s = pkt.samples[i];
    DeliveredImu out;
    out.capsule_id = pkt.stream_id;
    out.sample.capsule_id = pkt.stream_id;
    out.sample.sequence_number = pkt.first_sample_index + static_cast<uint32_t>(i);
    out.sample.sample_time_ns = pkt.sample_time_ns(i);
    out.sample.interval_ns = pkt.interval_ns;
    out.sample.gyro_radps = s.gyro_radps;
    out.sample.accel_mps2 = s.accel_mps2;
    for (int k = 0; k < 3; ++k) out.sample.mag_ut[k] = s.mag_gauss[k] * kMicroteslaPerGauss;
    out.sample.temperature_degc = std::nanf("");  // not carried by the radio
    out.sample.flags = (pkt.increment_form ? bha::kImuFlagIncrement : 0u) |
                       (pkt.backfill ? bha::kImuFlagBackfill : 0u) |
                       (pkt.format.encoder ? bha::kImuFlagEncoderLatched : 0u);
    out.arrival_time_ns = static_cast<uint64_t>(arrival_ns);
    out.backfilled = pkt.backfill;
    if (pkt.backfill) asker_.on_backfilled(out.sample.sequence_number, arrival_ns);
    const auto outcome = ledger_.on_sample(out.sample.sequence_number,
                                           static_cast<relay::TimeNs>(out.sample.sample_time_ns),
                                           arrival_ns, pkt.backfill);
    // A second answer to a range asked again, and a live copy its backfill overtook, are not
    // delivered again (nor logged: the log is what was delivered); the ledger counts them apart
    // from duplicates (relay/sample_ledger.hpp).
    if (outcome == relay::SampleLedger::Outcome::redundant_backfill ||
        outcome == relay::SampleLedger::Outcome::overtaken_live)
      continue;
    out.status = outcome == relay::SampleLedger::Outcome::duplicate
                     ? IntegrityStatus::INTEGRITY_DUPLICATE
                     : IntegrityStatus::INTEGRITY_OK;
    if (on_delivered_) on_delivered_(out);
    if (outcome == relay::SampleLedger::Outcome::duplicate) continue;
    imu_out_.write(out);
    if (pkt.format.encoder) {
      DeliveredEncoder e;
      e.motor_id = params_.motor_id;
      e.sample.motor_id = params_.motor_id;
      e.sample.sequence_number = out.sample.sequence_number;
      e.sample.sample_time_ns = out.sample.sample_time_ns;
      e.sample.counts = s.encoder_counts;
      e.sample.angle_rad = static_cast<double>(s.encoder_counts) * kRadPerCount;
      e.arrival_time_ns = out.arrival_time_ns;
      e.status = IntegrityStatus::INTEGRITY_OK;
      encoder_out_.write(e);
    }
  }
}

void SurfaceBridge::publish(relay::TimeNs now_ns) {
  const auto st = ledger_.stats();
  ridanet::StreamStats s;
  s.stream_id = params_.capsule_id;
  s.report_time_ns = static_cast<uint64_t>(std::max<relay::TimeNs>(0, now_ns));
  s.sent = st.known_sent;
  s.delivered = st.delivered;
  s.missing = st.missing;
  s.in_flight = 0;
  s.corrupted_detected = packets_bad_crc_;
  s.undetected_corrupted = 0;  // not knowable here: `ridanet verify` checks against the log
  s.duplicates = st.duplicates;
  s.offered_bps = params_.offered_bps;
  const double elapsed_s =
      first_arrival_ns_ >= 0 && now_ns > 0 ? static_cast<double>(now_ns) * 1e-9 : 0.0;
  s.goodput_bps = elapsed_s > 0 ? static_cast<double>(delivered_octets_ * 8) / elapsed_s : 0.0;
  s.latency_p50_ms = st.latency.p50_ms;
  s.latency_p99_ms = st.latency.p99_ms;
  s.latency_max_ms = st.latency.max_ms;
  s.route_changes = static_cast<uint32_t>(route_changes_);
  stats_out_.write(s);
}

void SurfaceBridge::log_final(relay::TimeNs now_ns) {
  const auto st = ledger_.stats();
  fmt::print(stderr,
             "surface bridge at {:.3f} s: samples known sent {} delivered {} (backfill {}) "
             "missing {} duplicates {}; packets ok {} bad {}; motor status {}; backfill "
             "requests {} (asked again {}, redundant answers {}, live copies overtaken {}, round "
             "trip {}, timeout "
             "{:.2f} s); latency (model time, sample to surface; the lag behind the wall clock is "
             "apart) p50 {:.2f} p99 {:.2f} max {:.2f} ms\n",
             static_cast<double>(now_ns) * 1e-9, st.known_sent, st.delivered, st.delivered_backfill,
             st.missing, st.duplicates, packets_ok_, packets_bad_crc_, statuses_,
             backfill_requests_, asker_.reasks(), st.redundant_backfill, st.overtaken_live,
             asker_.srtt_ns()
                 ? fmt::format("{:.2f} s", static_cast<double>(*asker_.srtt_ns()) * 1e-9)
                 : std::string("not measured"),
             static_cast<double>(asker_.rto_ns()) * 1e-9, st.latency.p50_ms, st.latency.p99_ms,
             st.latency.max_ms);
}

}  // namespace ridanet::station
