// One station's share of the DDS air: it writes its transmissions in partition air.K and hears
// its neighbours with one reader over their partitions air.J. Every sample carries the
// sender's promise (relay/conservative_station.hpp); a sample with airtime 0 is a promise alone
// (also the keep-alive). Which neighbour a match or
// liveliness event is about comes from the writer's partition (resolved on the loop thread:
// the vendor's partition lookup must not run on its own listener thread). Air liveliness is
// manual by topic (services/topics.hpp): a station that has written nothing for a third of the
// lease asserts its liveliness (no sample), and after two thirds writes its promise; before
// the run it writes an empty keep-alive frame, which receivers drop before the engine.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "relay/conservative_station.hpp"
#include "relay/station.hpp"
#include "relay/station_config.hpp"
#include "ridanet/types.hpp"
#include "services/bus/participant.hpp"
#include "services/relay_station/doorbell.hpp"
#include "services/relay_station/neighbour_liveliness.hpp"

namespace ridanet::station {

class StationAir {
 public:
  StationAir(bus::Participant& p, const relay::StationConfig& cfg, Doorbell& bell);

  // A frame the engine transmits, with the promise that holds after it.
  void transmit(const relay::AirFrame& f, const relay::PromiseMessage& promise);
  // A promise alone.
  void promise(const relay::PromiseMessage& promise);
  // True when the station has neither written nor asserted its liveliness for a third of its
  // lease: assert_liveliness is due (or a sample, when sample_due).
  [[nodiscard]] bool keepalive_due(int64_t mono_ns) const;
  // True when it has written no sample for two thirds of its lease. A Cyclone 0.10 reader that
  // declared a writer not alive (a late assertion, a frozen process) takes it back only with a
  // sample (tests/bus/test_qos_events.cpp), so a silent station writes one that often.
  [[nodiscard]] bool sample_due(int64_t mono_ns) const;
  // Keeps the air writer alive without a sample its neighbours would have to read; false when
  // the vendor refused (the caller then writes its promise).
  [[nodiscard]] bool assert_liveliness(int64_t mono_ns);
  // Before the run: a keep-alive carrying the earliest model time the station may start at (0
  // for a station of a run not started yet; a joining one's lower bound: set_prestart_ns), when
  // due or now.
  void keepalive_if_due(int64_t mono_ns);
  void keepalive_now(int64_t mono_ns);
  void set_prestart_ns(relay::TimeNs t) { prestart_ns_ = t; }
  [[nodiscard]] int64_t next_keepalive_mono_ns() const;

  // Loop thread. Frames and promises heard since the last call, in arrival order per sender.
  struct Heard {
    std::optional<relay::AirFrame> frame;
    relay::PromiseMessage promise;
  };
  std::vector<Heard> take_heard();
  // Loop thread. Folds the match / liveliness events queued by DDS threads into neighbour
  // state; returns the neighbours whose liveliness changed (nothing until a neighbour was
  // first alive, then every change), for the engine. A loss DDS reports while the neighbour's
  // samples still come is believed only once they stop (neighbour_liveliness.hpp).
  std::vector<std::pair<int, bool>> take_liveliness_changes();
  // When take_liveliness_changes next has a loss to decide without any DDS event (INT64_MAX:
  // none pending).
  [[nodiscard]] int64_t next_liveliness_check_mono_ns() const { return judge_.next_check_ns(); }
  [[nodiscard]] uint64_t vendor_losses_overruled() const { return judge_.overruled(); }
  [[nodiscard]] uint32_t neighbours_heard() const { return neighbours_heard_; }
  // Loop thread: whether neighbour `index` has a matched writer (as of the last
  // take_liveliness_changes).
  [[nodiscard]] bool matched(int index) const { return matched_.count(index) != 0; }
  // A neighbour whose samples say it runs another firmware than this station (every sample
  // carries its sender's; a string runs one firmware): who, and which firmware. Any thread.
  struct FirmwareMismatch {
    int neighbour = 0;
    relay::Firmware firmware = relay::Firmware::xbee_802154;
  };
  [[nodiscard]] std::optional<FirmwareMismatch> firmware_mismatch() const;

 private:
  struct WriterEvent {
    bus::EndpointHandle writer;
    int32_t match_change = 0;  // +1 matched, -1 unmatched
    int32_t alive_change = 0;  // +1 became alive, -1 no longer alive
  };
  // station < 0: not resolved yet (the vendor may learn the writer's partition after the first
  // event about it).
  struct WriterSeen {
    int station = -1;
    bool matched = false;
    bool alive = false;
  };
  int station_of(const bus::EndpointHandle& w);

  relay::StationConfig cfg_;
  bus::Writer<RadioFrame> writer_;
  std::unique_ptr<bus::Reader<RadioFrame>> ear_;  // none for a station with no neighbours
  uint32_t frame_counter_ = 0;
  int64_t last_write_mono_ns_ = 0;   // a sample
  int64_t last_assert_mono_ns_ = 0;  // a sample or an assertion
  relay::TimeNs prestart_ns_ = 0;

  mutable std::mutex mu_;  // guards the inboxes and the mismatch, filled by DDS threads
  std::vector<Heard> heard_;
  std::vector<WriterEvent> events_;
  std::optional<FirmwareMismatch> mismatch_;

  std::map<bus::EndpointHandle, WriterSeen> writers_;  // loop thread only
  std::map<int, bool> alive_reported_;
  std::map<int, int64_t> last_heard_mono_ns_;  // under mu_: when a sample of each last came
  NeighbourLiveliness judge_;                  // loop thread only
  uint32_t neighbours_heard_ = 0;
  std::set<int> matched_;
  std::size_t unresolved_ = 0;
};

}  // namespace ridanet::station
