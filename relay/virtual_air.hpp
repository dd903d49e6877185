// An in-process discrete-event medium: N Station engines on one virtual clock, each frame a
// station transmits handed at once to every station whose config lists it as heard (its
// received power comes from the link budget), the BHA fed by the synthetic source and the
// surface's deliveries counted by StreamAccounting. With the guard at 0 (everything the air
// carries is known the moment it is sent) it is the test bed of the engine and the predictor
// of what the DDS-connected string should measure. Stations can be killed and restarted (a
// fresh engine, as a restarted process), with or without liveliness reports to neighbours.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "relay/load_source.hpp"
#include "relay/station.hpp"
#include "relay/stream_accounting.hpp"
#include "relay/synthetic_source.hpp"

namespace ridanet::relay {

struct VirtualAirOptions {
  SyntheticStreamParams stream;
  // Saturating source: keep the BHA's queue full (the capsule MCU hands the radio a packet
  // whenever it has room, as with UART flow control) instead of the stream's sample rate.
  bool saturate = false;
  // When the BHA's MCU hands each packet over (not with saturate): periodic with clock drift,
  // jittered or Poisson (relay/load_source.hpp). Unset: each packet at the time of its last
  // sample (SyntheticSource::ready_ns), an ideal clock.
  std::optional<LoadTiming> load;
  // The source stops after this many packets (a fixed amount of data, as a throughput test
  // sends); unset: it runs for source_duration_ns.
  std::optional<std::uint64_t> packet_limit;
  TimeNs source_duration_ns = 10'000'000'000;  // source active for [0, this)
  TimeNs drain_ns = 5'000'000'000;             // then the string runs on to empty its queues
  TimeNs loss_timeout_ns = 5'000'000'000;      // surface: unseen for this long = missing
  // When set, the neighbours of a station that dies are told so this long after (DDS
  // liveliness lease) and told again when it restarts. Unset: only missing ACKs reveal it.
  std::optional<TimeNs> liveliness_lease_ns;
  // Downlink (motor commands from the surface) sharing the air: one payload per period.
  TimeNs downlink_period_ns = 0;
  std::size_t downlink_octets = 16;
};

struct StationOutage {
  int index = 0;
  TimeNs down_ns = 0;
  TimeNs up_ns = kNever;  // kNever: stays dead
};

struct TimedStationEvent {
  int station = 0;
  StationEvent event;
};

struct VirtualAirReport {
  TimeNs model_time_ns = 0;
  StreamStats stream;
  std::vector<StationCounters> stations;
  std::array<std::uint64_t, kDropReasonCount> uplink_drops{};  // all stations, by reason
  std::uint64_t uplink_lost_in_dead_stations = 0;              // held by a station when it died
  std::uint64_t uplink_held_at_end = 0;                        // still queued somewhere at the end
  // Dropped by a sender that got no ACK although the next hop had the frame (every ACK of
  // the retry series lost): counted as a drop by the station, yet delivered.
  std::uint64_t uplink_drops_of_delivered = 0;
  // Distinct sequences some station dropped and the surface never got (a sequence dropped
  // twice - once by a sender whose ACKs were lost, once further up - counts once).
  std::uint64_t uplink_sequences_dropped = 0;
  // Sequences neither delivered, dropped, held, nor lost with a dead station: a sender took
  // another exchange's ACK for its own (same 8-bit sequence) while its frame was lost. Each
  // needs one misattributed ACK (StationCounters::acks_misattributed).
  std::uint64_t uplink_silently_lost = 0;
  // Undelivered sequences that some station dropped, still holds, or held when it died.
  std::uint64_t uplink_undelivered_accounted = 0;
  std::uint64_t acks_misattributed = 0;
  std::uint64_t downlink_sent = 0;
  std::uint64_t downlink_delivered = 0;
  std::uint64_t downlink_drops = 0;  // all stations, all reasons
  std::uint64_t frames_on_air = 0;
  TimeNs last_uplink_delivery_ns = 0;  // when the surface's MCU last got a packet
  std::vector<TimedStationEvent> route_changes;
  [[nodiscard]] std::uint64_t uplink_drops_total() const;
};

class VirtualAir {
 public:
  VirtualAir(std::vector<StationConfig> configs, VirtualAirOptions options);

  void schedule_outage(const StationOutage& outage);
  // Runs from the current time to source_duration + drain and reports.
  VirtualAirReport run();
  // Runs up to `until_ns` (inclusive) and stops; run() continues from there.
  void run_until(TimeNs until_ns);
  [[nodiscard]] VirtualAirReport report() const;

  [[nodiscard]] TimeNs now_ns() const { return now_ns_; }
  [[nodiscard]] bool alive(int index) const;
  [[nodiscard]] const Station& station(int index) const;
  [[nodiscard]] const StreamAccounting& accounting() const { return accounting_; }

 private:
  class Sink;
  struct Control {
    TimeNs at_ns;
    int index;
    enum Kind { die, revive, tell_dead } kind;
  };
  void advance_station(int index, TimeNs t);
  void refresh(int index);
  void on_transmit(int from, const AirFrame& frame);
  void top_up_bha(TimeNs t);
  [[nodiscard]] bool source_exhausted() const;
  void apply(const Control& c);

  std::vector<StationConfig> configs_;
  VirtualAirOptions options_;
  std::vector<std::optional<Station>> stations_;
  std::vector<int> restarts_;
  std::vector<TimeNs> scheduled_;  // next event per station as last pushed into heap_
  struct Entry {
    TimeNs at_ns;
    int index;
    bool operator>(const Entry& o) const {
      return at_ns != o.at_ns ? at_ns > o.at_ns : index > o.index;
    }
  };
  std::vector<Entry> heap_;
  std::vector<int> dirty_;
  std::vector<Control> controls_;  // kept sorted by time
  SyntheticSource source_;
  std::optional<LoadSchedule> load_;
  StreamAccounting accounting_;
  TimeNs now_ns_ = 0;
  TimeNs next_downlink_ns_ = kNever;
  std::uint32_t downlink_seq_ = 0;
  VirtualAirReport totals_;
  std::vector<std::uint32_t> dropped_sequences_;
  std::vector<std::uint32_t> dead_sequences_;
};

}  // namespace ridanet::relay
