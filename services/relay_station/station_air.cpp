#include "services/relay_station/station_air.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <string>

#include "services/kit/model_clock.hpp"
#include "services/topics.hpp"

namespace ridanet::station {
namespace {

constexpr int64_t kKeepaliveAfterNs = std::chrono::nanoseconds(topics::kStationLease).count() / 3;

// Model times on the wire: UINT64_MAX is "never".
relay::TimeNs to_model(uint64_t t) {
  return t >= static_cast<uint64_t>(relay::kNever) ? relay::kNever : static_cast<relay::TimeNs>(t);
}
uint64_t to_wire(relay::TimeNs t) {
  return t == relay::kNever ? UINT64_MAX : static_cast<uint64_t>(std::max<relay::TimeNs>(0, t));
}

void put_promise(RadioFrame& r, const relay::PromiseMessage& m) {
  r.promise_any_ns = to_wire(m.promise.any_ns);
  r.promise_uplink_ns = to_wire(m.promise.uplink_ns);
  r.promise_downlink_ns = to_wire(m.promise.downlink_ns);
  r.need_ns = to_wire(m.need_ns);
  r.need_from = m.need_from;
  r.promise_derived = m.derived;
  if (!m.derived) return;
  r.decided_ns = to_wire(m.decided_ns);
  r.horizon_ns = to_wire(m.horizon_ns);
  r.own_any_ns = to_wire(m.shape.own.any_ns);
  r.own_uplink_ns = to_wire(m.shape.own.uplink_ns);
  r.own_downlink_ns = to_wire(m.shape.own.downlink_ns);
  r.in_flight = m.shape.in_flight;
  r.digimesh = m.shape.digimesh;
  r.min_data_ns = to_wire(m.shape.min_data_ns);
  r.forward_ns = to_wire(m.shape.forward_ns);
  r.address = m.shape.address;
  r.uplink_hop = m.shape.uplink_hop;
  r.downlink_hop = m.shape.downlink_hop;
  r.reroute_ns = to_wire(m.shape.reroute_ns);
  r.input_station.reserve(m.inputs.size());
  for (const relay::InputPromise& e : m.inputs) {
    r.input_station.push_back(static_cast<uint32_t>(e.station));
    r.input_any_ns.push_back(to_wire(e.any_ns));
    r.input_data_ns.push_back(to_wire(e.data_ns));
  }
  const relay::AckExpectation& a = m.shape.ack;
  r.ack_from = a.from;
  if (a.from < 0) return;
  r.ack_sequence = a.sequence;
  r.ack_channel = static_cast<uint8_t>(a.channel);
  r.ack_in_flight = a.in_flight;
  r.ack_min_tx_power_dbm = a.min_tx_power_dbm;
  r.ack_start_ns = to_wire(a.start_ns);
  r.ack_own_any_ns = to_wire(a.own.any_ns);
  r.ack_own_uplink_ns = to_wire(a.own.uplink_ns);
  r.ack_own_downlink_ns = to_wire(a.own.downlink_ns);
}

relay::PromiseMessage get_promise(const RadioFrame& f) {
  relay::PromiseMessage m;
  m.station = static_cast<int>(f.station_id);
  m.promise = {to_model(f.promise_any_ns), to_model(f.promise_uplink_ns),
               to_model(f.promise_downlink_ns)};
  m.need_ns = to_model(f.need_ns);
  m.need_from = f.need_from;
  m.derived = f.promise_derived && f.input_station.size() == f.input_any_ns.size() &&
              f.input_station.size() == f.input_data_ns.size();
  if (!m.derived) return m;
  // Decided may be -1 before the first step; 0 on the wire says the same (no frame ends at 0).
  m.decided_ns = to_model(f.decided_ns);
  m.horizon_ns = to_model(f.horizon_ns);
  m.shape.own = {to_model(f.own_any_ns), to_model(f.own_uplink_ns), to_model(f.own_downlink_ns)};
  m.shape.in_flight = f.in_flight;
  m.shape.digimesh = f.digimesh;
  m.shape.min_data_ns = to_model(f.min_data_ns);
  m.shape.forward_ns = to_model(f.forward_ns);
  m.shape.address = f.address;
  m.shape.uplink_hop = f.uplink_hop;
  m.shape.downlink_hop = f.downlink_hop;
  m.shape.reroute_ns = to_model(f.reroute_ns);
  m.inputs.reserve(f.input_station.size());
  for (std::size_t k = 0; k < f.input_station.size(); ++k)
    m.inputs.push_back({static_cast<int>(f.input_station[k]), to_model(f.input_any_ns[k]),
                        to_model(f.input_data_ns[k])});
  if (f.ack_from >= 0) {
    relay::AckExpectation& a = m.shape.ack;
    a.from = f.ack_from;
    a.sequence = f.ack_sequence;
    a.channel = f.ack_channel;
    a.in_flight = f.ack_in_flight;
    a.min_tx_power_dbm = f.ack_min_tx_power_dbm;
    a.start_ns = to_model(f.ack_start_ns);
    a.own = {to_model(f.ack_own_any_ns), to_model(f.ack_own_uplink_ns),
             to_model(f.ack_own_downlink_ns)};
  }
  return m;
}

// RadioFrame::firmware (idl/ridanet.idl).
uint8_t firmware_code(relay::Firmware f) {
  return f == relay::Firmware::digimesh ? 1 : 0;
}

}  // namespace

StationAir::StationAir(bus::Participant& p, const relay::StationConfig& cfg, Doorbell& bell)
    : cfg_(cfg), judge_(std::chrono::nanoseconds(topics::kStationLease).count()) {
  writer_ = p.writer<RadioFrame>(
      topics::kAir, topics::air_qos().in_partitions({topics::air_partition(cfg_.index)}));
  std::vector<std::string> heard;
  for (const auto& n : cfg_.neighbours) heard.push_back(topics::air_partition(n.index));
  if (heard.empty()) return;
  bus::Reader<RadioFrame>::Handlers hs;
  hs.on_data = [this, &bell](const RadioFrame& f, const bus::SampleInfo&) {
    if (f.firmware != firmware_code(cfg_.firmware)) {
      {
        std::lock_guard lk(mu_);
        if (!mismatch_)
          mismatch_ = FirmwareMismatch{static_cast<int>(f.station_id),
                                       f.firmware == firmware_code(relay::Firmware::digimesh)
                                           ? relay::Firmware::digimesh
                                           : relay::Firmware::xbee_802154};
      }
      bell.ring();
      return;  // its frames mean something else under this firmware: never into the engine
    }
    {
      std::lock_guard lk(mu_);
      last_heard_mono_ns_[static_cast<int>(f.station_id)] = kit::monotonic_ns();
    }
    Heard h;
    h.promise = get_promise(f);
    if (f.airtime_ns != 0) {  // else a promise (or a keep-alive) alone
      relay::AirFrame a;
      a.station = static_cast<int>(f.station_id);
      a.start_ns = static_cast<relay::TimeNs>(f.tx_start_ns);
      a.airtime_ns = static_cast<relay::TimeNs>(f.airtime_ns);
      a.tx_power_dbm = f.tx_power_dbm;
      a.channel = f.channel;
      a.psdu = f.psdu;
      a.deaf_stations.assign(f.deaf_station.begin(), f.deaf_station.end());
      h.frame = std::move(a);
    }
    {
      std::lock_guard lk(mu_);
      heard_.push_back(std::move(h));
    }
    bell.ring();
  };
  auto note = [this, &bell](const bus::EndpointHandle& w, int32_t match, int32_t alive) {
    {
      std::lock_guard lk(mu_);
      events_.push_back({w, match, alive});
    }
    bell.ring();
  };
  hs.on_match = [note](const bus::MatchStatus& s) {
    note(s.last_handle, s.current_count_change, 0);
  };
  hs.on_liveliness = [note](const bus::LivelinessStatus& s) {
    note(s.last_publication_handle, 0, s.alive_count_change);
  };
  // Handlers in place before the reader exists: local writers match while it is created.
  ear_ = std::make_unique<bus::Reader<RadioFrame>>(
      p.reader<RadioFrame>(topics::kAir, topics::air_qos().in_partitions(heard), std::move(hs)));
}

void StationAir::transmit(const relay::AirFrame& f, const relay::PromiseMessage& promise) {
  last_write_mono_ns_ = last_assert_mono_ns_ = kit::monotonic_ns();
  RadioFrame r;
  r.station_id = static_cast<uint32_t>(cfg_.index);
  r.firmware = firmware_code(cfg_.firmware);
  r.frame_counter = frame_counter_++;
  r.tx_start_ns = static_cast<uint64_t>(f.start_ns);
  r.airtime_ns = static_cast<uint64_t>(f.airtime_ns);
  r.tx_power_dbm = static_cast<float>(f.tx_power_dbm);
  r.channel = static_cast<uint8_t>(f.channel);
  r.psdu = f.psdu;
  r.deaf_station.assign(f.deaf_stations.begin(), f.deaf_stations.end());
  put_promise(r, promise);
  writer_.write(r);
}

void StationAir::promise(const relay::PromiseMessage& promise) {
  last_write_mono_ns_ = last_assert_mono_ns_ = kit::monotonic_ns();
  RadioFrame r;
  r.station_id = static_cast<uint32_t>(cfg_.index);
  r.firmware = firmware_code(cfg_.firmware);
  r.frame_counter = frame_counter_;
  put_promise(r, promise);
  writer_.write(r);
}

bool StationAir::keepalive_due(int64_t mono_ns) const {
  return mono_ns - last_assert_mono_ns_ >= kKeepaliveAfterNs;
}

bool StationAir::sample_due(int64_t mono_ns) const {
  return mono_ns - last_write_mono_ns_ >= 2 * kKeepaliveAfterNs;
}

bool StationAir::assert_liveliness(int64_t mono_ns) {
  if (!writer_.assert_liveliness()) return false;
  last_assert_mono_ns_ = mono_ns;
  return true;
}

// An empty frame (airtime 0: never a radio frame) asserts the writer's liveliness. Writing is
// also what brings a writer declared not alive back with both vendors (with automatic
// liveliness a Cyclone 0.10 reader did not: measured, not within 12 s after SIGCONT of a
// stopped idle writer, while a Fast reader recovered in 1 ms).
void StationAir::keepalive_if_due(int64_t mono_ns) {
  if (mono_ns - last_write_mono_ns_ < kKeepaliveAfterNs) return;
  keepalive_now(mono_ns);
}

void StationAir::keepalive_now(int64_t mono_ns) {
  RadioFrame r;
  r.station_id = static_cast<uint32_t>(cfg_.index);
  r.firmware = firmware_code(cfg_.firmware);
  r.frame_counter = frame_counter_;
  // A neighbour already running takes this as a promise: a joining station's must not hold it
  // at 0 (it would stall) nor lie beyond where the station will start.
  const uint64_t at = to_wire(prestart_ns_);
  r.promise_any_ns = r.promise_uplink_ns = r.promise_downlink_ns = at;
  r.need_ns = UINT64_MAX;
  r.need_from = -1;
  r.promise_derived = false;
  writer_.write(r);
  last_write_mono_ns_ = last_assert_mono_ns_ = mono_ns;
}

int64_t StationAir::next_keepalive_mono_ns() const {
  return std::min(last_assert_mono_ns_ + kKeepaliveAfterNs,
                  last_write_mono_ns_ + 2 * kKeepaliveAfterNs);
}

std::optional<StationAir::FirmwareMismatch> StationAir::firmware_mismatch() const {
  std::lock_guard lk(mu_);
  return mismatch_;
}

std::vector<StationAir::Heard> StationAir::take_heard() {
  std::vector<Heard> out;
  std::lock_guard lk(mu_);
  out.swap(heard_);
  return out;
}

// The station whose air.K partition writer `w` writes in (-1: not known yet, -2: not a
// neighbour of ours, which the reader's partitions rule out).
int StationAir::station_of(const bus::EndpointHandle& w) {
  const auto parts = ear_->publication_partitions(w);
  if (!parts) return -1;
  const std::string prefix = topics::air_partition(0).substr(0, 4);  // "air."
  for (const auto& name : *parts) {
    if (name.rfind(prefix, 0) != 0) continue;
    int k = -1;
    try {
      k = std::stoi(name.substr(prefix.size()));
    } catch (const std::exception&) {
      continue;
    }
    for (const auto& n : cfg_.neighbours)
      if (n.index == k) return k;
  }
  return -2;
}

// A neighbour is heard while one of its writers matches, alive while one is alive (a restarted
// station has a new writer; the old one is not alive until its participant's lease ends).
std::vector<std::pair<int, bool>> StationAir::take_liveliness_changes() {
  std::vector<std::pair<int, bool>> changes;
  if (!ear_) return changes;
  std::vector<WriterEvent> events;
  {
    std::lock_guard lk(mu_);
    events.swap(events_);
  }
  bool changed = !events.empty();
  for (const auto& e : events) {
    auto& w = writers_[e.writer];
    if (e.match_change > 0) w.matched = true;
    if (e.match_change < 0) w.matched = false;
    if (e.alive_change > 0) w.alive = true;
    if (e.alive_change < 0) w.alive = false;
  }
  const int64_t now = kit::monotonic_ns();
  const bool recheck = now >= judge_.next_check_ns();
  if (!changed && !recheck && unresolved_ == 0) return changes;
  for (auto& [handle, w] : writers_) {
    if (w.station != -1) continue;
    w.station = station_of(handle);
    changed = changed || w.station != -1;
  }
  if (!changed && !recheck) return changes;
  std::map<int, std::pair<bool, bool>> state;  // neighbour -> (matched, alive)
  for (auto it = writers_.begin(); it != writers_.end();) {
    const auto& w = it->second;
    if (w.station >= 0) {
      auto& st = state[w.station];
      st.first = st.first || w.matched;
      st.second = st.second || w.alive;
    }
    // Gone for good: unmatched and not alive.
    it = (!w.matched && !w.alive) ? writers_.erase(it) : std::next(it);
  }
  unresolved_ = 0;
  for (const auto& [handle, w] : writers_) unresolved_ += w.station == -1 ? 1 : 0;
  std::map<int, int64_t> heard;
  {
    std::lock_guard lk(mu_);
    heard = last_heard_mono_ns_;
  }
  judge_.begin();
  neighbours_heard_ = 0;
  matched_.clear();
  for (const auto& n : cfg_.neighbours) {
    const auto it = state.find(n.index);
    const bool matched = it != state.end() && it->second.first;
    const bool dds_alive = it != state.end() && it->second.second;
    const auto h = heard.find(n.index);
    const int64_t heard_ns = h == heard.end() ? -1 : h->second;
    const auto rep = alive_reported_.find(n.index);
    const auto v = judge_.judge(n.index, matched, dds_alive, heard_ns, now);
    const bool alive = v.alive;
    if (v.newly_overruled)
      fmt::print(stderr,
                 "station {}: DDS reports neighbour {} not alive, but its last sample came "
                 "{:.3f} s ago: alive while its samples come\n",
                 cfg_.index, n.index, static_cast<double>(now - heard_ns) * 1e-9);
    neighbours_heard_ += matched ? 1 : 0;
    if (matched) matched_.insert(n.index);
    if ((rep == alive_reported_.end() && alive) ||
        (rep != alive_reported_.end() && rep->second != alive)) {
      if (rep != alive_reported_.end())
        // With how long ago its last sample was delivered here.
        fmt::print(stderr,
                   "station {}: neighbour {} {} (DDS liveliness; its last sample {} ago, "
                   "monotonic {:.3f} s)\n",
                   cfg_.index, n.index, alive ? "alive again" : "not alive",
                   heard_ns < 0
                       ? std::string("never")
                       : fmt::format("{:.3f} s", static_cast<double>(now - heard_ns) * 1e-9),
                   static_cast<double>(now) * 1e-9);
      alive_reported_[n.index] = alive;
      changes.emplace_back(n.index, alive);
    }
  }
  return changes;
}

}  // namespace ridanet::station
