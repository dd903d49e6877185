#include "relay/serial_throughput.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "relay/median.hpp"
#include "relay/synthetic_source.hpp"

namespace ridanet::relay {

ThroughputRun measure_serial_throughput_once(const Scenario& s, const ThroughputOptions& o,
                                             std::uint64_t seed) {
  StationConfigOptions copt = o.stations;
  copt.seed = seed;
  const auto configs = derive_station_configs(s, copt);
  VirtualAirOptions vo;
  vo.stream = synthetic_stream_for(s);
  const SyntheticSource probe(vo.stream);
  ThroughputRun run;
  run.seed = seed;
  run.packet_octets = probe.packet_octets();
  run.packets = (o.bytes + run.packet_octets - 1) / run.packet_octets;
  vo.saturate = true;  // the MCU writes whenever its queue has room: as fast as CTS allows
  vo.packet_limit = run.packets;
  vo.source_duration_ns = static_cast<TimeNs>(o.give_up_s * 1e9);
  vo.drain_ns = 0;
  vo.loss_timeout_ns = vo.source_duration_ns;
  VirtualAir air(configs, vo);
  // Run in slices until everything arrived, or nothing moved for 10 s of model time.
  constexpr TimeNs kSlice_ns = 1'000'000'000;
  TimeNs last_progress = 0;
  std::uint64_t last_delivered = 0;
  for (TimeNs t = kSlice_ns; t <= vo.source_duration_ns; t += kSlice_ns) {
    air.run_until(t);
    const std::uint64_t d = air.accounting().stats(t).delivered;
    if (d >= run.packets) break;
    if (d != last_delivered) {
      last_delivered = d;
      last_progress = t;
    } else if (t - last_progress > 10 * kSlice_ns) {
      break;
    }
  }
  const VirtualAirReport r = air.report();
  run.delivered_packets = r.stream.delivered;
  run.complete = r.stream.delivered >= run.packets;
  run.elapsed_s = static_cast<double>(r.last_uplink_delivery_ns) * 1e-9;
  run.goodput_bps = run.elapsed_s > 0.0 ? static_cast<double>(r.stream.delivered_payload_octets) *
                                              8.0 / run.elapsed_s
                                        : 0.0;
  return run;
}

ThroughputSummary measure_serial_throughput(const Scenario& s, const ThroughputOptions& o) {
  if (o.seeds < 1) throw std::invalid_argument("measure_serial_throughput: seeds must be >= 1");
  ThroughputSummary out;
  std::vector<double> g;
  std::vector<double> e;
  for (int k = 0; k < o.seeds; ++k) {
    out.runs.push_back(measure_serial_throughput_once(s, o, static_cast<std::uint64_t>(k + 1)));
    g.push_back(out.runs.back().goodput_bps);
    e.push_back(out.runs.back().elapsed_s);
  }
  out.goodput_median_bps = median(g);
  out.goodput_min_bps = *std::min_element(g.begin(), g.end());
  out.goodput_max_bps = *std::max_element(g.begin(), g.end());
  out.elapsed_median_s = median(e);
  return out;
}

SustainedRate find_sustained_rate(const Scenario& s, const SustainedRateOptions& o) {
  const auto configs = derive_station_configs(s, o.stations);
  SyntheticStreamParams stream = synthetic_stream_for(s);
  const SyntheticSource probe(stream);
  const double per_packet = static_cast<double>(probe.samples_per_packet());
  // Upper end: the UART's TX16 frame rate (unescaped), or the one-hop air cycle without a UART.
  const double frame_octets = static_cast<double>(probe.packet_octets() + kUartApiFramingOctets);
  double hi = s.uart_baud > 0
                  ? static_cast<double>(s.uart_baud) / xbee::kUartBitsPerOctet / frame_octets
                  : 300.0;
  if (!o.stations.uart) hi = 300.0;
  double lo = 0.0;
  for (int i = 0; i < o.steps; ++i) {
    const double mid = 0.5 * (lo + hi);
    VirtualAirOptions vo;
    vo.stream = stream;
    vo.stream.sample_rate_hz = mid * per_packet;
    vo.source_duration_ns = static_cast<TimeNs>(o.source_s * 1e9);
    vo.drain_ns = static_cast<TimeNs>(o.drain_s * 1e9);
    vo.load = o.load;
    VirtualAir air(configs, vo);
    const VirtualAirReport r = air.run();
    (r.stream.sent > 0 && r.stream.delivered == r.stream.sent ? lo : hi) = mid;
  }
  SustainedRate out;
  out.packets_per_s = lo;
  out.payload_bps = lo * static_cast<double>(probe.packet_octets()) * 8.0;
  out.sample_rate_hz = lo * per_packet;
  return out;
}

}  // namespace ridanet::relay
