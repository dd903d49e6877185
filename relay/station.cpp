#include "relay/station.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "relay/energy.hpp"
#include "relay/xbee_api.hpp"

namespace ridanet::relay {

namespace {
// Frames and own transmissions ending this long before the settled time can no longer overlap
// a pending decision: a reception decided at t began at most one PPDU earlier (133 octets =
// 4.256 ms), a CCA window 128 us earlier.
constexpr TimeNs kHistory_ns = phy::airtime_ns(phy::kMaxPsduOctets) + 1'000'000;
constexpr std::uint16_t kBroadcastAddress = 0xFFFF;

// A DigiMesh network control frame (route request, route reply, network ACK) from `origin` to
// `target`, queued in direction `d`; it carries no payload.
QueuedPayload nwk_control(Direction d, NwkKind kind, int origin, int target) {
  QueuedPayload q;
  q.direction = d;
  NwkHeader h;
  h.kind = kind;
  h.origin = origin;
  h.target = target;
  q.nwk = h;
  return q;
}

std::uint64_t fnv1a(Direction d, std::span<const std::uint8_t> bytes) {
  std::uint64_t h = 1469598103934665603ull ^ static_cast<std::uint64_t>(d);
  for (std::uint8_t b : bytes) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return h | 1u;  // 0 marks an empty slot
}

void sort_by_time(std::vector<HeardTransmission>& v) {
  std::sort(v.begin(), v.end(), [](const HeardTransmission& a, const HeardTransmission& b) {
    if (a.start_ns != b.start_ns) return a.start_ns < b.start_ns;
    if (a.end_ns != b.end_ns) return a.end_ns < b.end_ns;
    return a.rx_power_dbm < b.rx_power_dbm;
  });
}
}  // namespace

std::string_view drop_reason_name(DropReason r) {
  switch (r) {
    case DropReason::queue_full:
      return "queue_full";
    case DropReason::retries_exhausted:
      return "retries_exhausted";
    case DropReason::channel_access_failure:
      return "channel_access_failure";
    case DropReason::no_route:
      return "no_route";
    case DropReason::oversize:
      return "oversize";
    case DropReason::serial_buffer_full:
      return "serial_buffer_full";
  }
  return "?";
}

std::uint64_t StationCounters::drops_total() const {
  std::uint64_t n = 0;
  for (auto d : drops) n += d;
  return n;
}

Station::Station(StationConfig config, TimeNs start_ns)
    : config_(std::move(config)),
      start_ns_(start_ns),
      rng_(config_.seed),
      channel_(config_.noise_floor_dbm, -100, config_.radio.rssi_ceiling_dbm),
      mac_(config_.csma),
      routes_(config_),
      queue_(config_.queue_capacity),
      mac_idle_from_ns_(start_ns) {
  // A random first MAC sequence (as the standard asks of macDSN), so that a restarted station
  // does not repeat the sequence its neighbours last saw from it.
  next_sequence_ = static_cast<std::uint8_t>(rng_() & 0xFF);
  dm_ = config_.firmware == Firmware::digimesh;
  if (dm_) {
    // Routes as a discovery along the string left them before the run (Digi's throughput test:
    // "no route discoveries or failures"): the nearest reachable station towards either end.
    for (const Neighbour& nb : config_.neighbours) {
      if (!nb.reachable) continue;
      if (nb.index > config_.index && !route_.contains(config_.stations - 1)) {
        route_[config_.stations - 1] = nb.index;
      }
      if (nb.index < config_.index) route_[0] = nb.index;  // sorted: the last one is nearest
    }
    next_nwk_sequence_ = static_cast<std::uint8_t>(rng_() & 0xFF);
  }
  c_.next_hop_up = routes_.current(Direction::uplink);
  c_.next_hop_down = routes_.current(Direction::downlink);
  // The shortest data frame a neighbour can address to it: the same header as its own, no
  // payload (802.15.4-2006 7.2.2.2, short addresses with PAN ID compression, and the FCS).
  min_data_airtime_ns_ =
      phy::airtime_ns(encode_mac_frame(make_short_data_frame(config_.pan_id, config_.address,
                                                             config_.address, 0, config_.ack, {}))
                          .size());
  // Unescaped lengths: API mode 2's escapes only lengthen a frame on the wire. DigiMesh relays
  // forward inside the module (its promises take no forwarding delay, see promise()).
  // In Transparent mode an empty payload has no serial form at all (bound 0).
  if (config_.uart_octet_ns > 0 && !dm_) {
    min_request_serial_ns_ =
        serial_time_ns(config_.serial.frame_octets(to_api_frame(XbeeTx16Request{}), 0));
    min_forward_ns_ =
        serial_time_ns(config_.serial.frame_octets(to_api_frame(XbeeRx16Indicator{}), 0)) +
        min_request_serial_ns_;
  }
  min_forward_ns_ += kSubmitLookahead_ns;
}

bool Station::needs_settlement(Ev kind) {
  switch (kind) {
    case Ev::rx_end:
    case Ev::rx_start:
    case Ev::ack_timeout:
    case Ev::cca_end:
      return true;
    case Ev::nwk_timeout:  // a network ACK heard just before it must have been seen
      return true;
    case Ev::tx_end:
    case Ev::serial_in:
    case Ev::serial_out:
    case Ev::mac_kick:
    case Ev::nwk_release:
      return false;
  }
  return true;
}

bool Station::stale(const Event& e) const {
  switch (e.kind) {
    case Ev::cca_end:
    case Ev::tx_end:
      return e.ref != mac_token_ || !in_flight_;
    case Ev::ack_timeout:
      return e.ref != mac_token_ || !in_flight_ || !in_flight_->awaiting_ack;
    case Ev::serial_in:
      return e.ref != di_token_ || !di_;
    case Ev::nwk_timeout:
      return e.ref != nwk_token_ || !txn_;
    case Ev::nwk_release:
      return !delayed_.contains(e.ref);
    default:
      return false;
  }
}

void Station::schedule(TimeNs at_ns, Ev kind, std::uint64_t ref) {
  events_.push(Event{at_ns, kind, order_++, ref});
}

// Frames from two stations can start or end at the same instant (every time is on the 16 us
// symbol grid). Which one the receiver locks onto, and the order of the draws, must not depend
// on which was handed in first - stations that run apart hand them in in any interleaving - so
// heard-frame events at the same time are ordered by the sender's index, not by arrival.
void Station::schedule_heard(TimeNs at_ns, Ev kind, std::uint64_t ref, int sender) {
  events_.push(Event{at_ns, kind, static_cast<std::uint64_t>(sender), ref});
}

TimeNs Station::next_event_ns() const {
  return events_.empty() ? kNever : events_.top().at_ns;
}

bool Station::next_event_needs_settlement() const {
  return !events_.empty() && needs_settlement(events_.top().kind);
}

TimeNs Station::next_decision_ns() const {
  if (events_.empty()) return kNever;
  const Event& e = events_.top();
  return e.at_ns + (e.kind == Ev::ack_timeout ? config_.ack_decision_extra_ns : 0);
}

TimeNs Station::next_wake_ns(TimeNs guard_ns) const {
  if (events_.empty()) return kNever;
  const Event& e = events_.top();
  return e.at_ns + (needs_settlement(e.kind) ? guard_ns : 0) +
         (e.kind == Ev::ack_timeout ? config_.ack_decision_extra_ns : 0);
}

std::size_t Station::held(Direction d) const {
  std::size_t n = 0;
  for_each_held(d, [&](std::span<const std::uint8_t>) { ++n; });
  return n;
}

void Station::for_each_held(Direction d,
                            const std::function<void(std::span<const std::uint8_t>)>& visit) const {
  // Queue items are few (capacity tens): a copy is cheaper than more bookkeeping.
  ForwardingQueue copy = queue_;
  while (!copy.empty()) {
    const QueuedPayload item = copy.pop();
    if (item.direction == d) visit(item.payload);
  }
  if (in_flight_ && in_flight_->item.direction == d) visit(in_flight_->item.payload);
  for (const QueuedPayload& q : mcu_queue_) {
    if (q.direction == d) visit(q.payload);
  }
  if (di_ && di_->item.direction == d) visit(di_->item.payload);
  for (const DoItem& o : do_) {
    if ((!o.status || o.deliver) && o.item.direction == d) visit(o.item.payload);
  }
  for (const QueuedPayload& q : nwk_wait_) {
    if (q.direction == d) visit(q.payload);
  }
  if (txn_ && !txn_->queued && txn_->item.direction == d) visit(txn_->item.payload);
}

std::size_t Station::queue_depth() const {
  return queue_.size() + mcu_queue_.size() + (di_ ? 1 : 0) + nwk_wait_.size();
}

void Station::on_frame_heard(const AirFrame& frame) {
  const Neighbour* nb = config_.neighbour(frame.station);
  if (!nb || frame.station == config_.index) return;
  if (frame.channel != config_.channel) return;  // adjacent-channel rejection not modelled
  // A sample from another process may be anything: a PPDU that cannot exist is not on the air.
  if (frame.psdu.size() > phy::kMaxPsduOctets ||
      frame.airtime_ns != phy::airtime_ns(frame.psdu.size())) {
    ++c_.rx_malformed;
    return;
  }
  Heard h;
  h.rx_power_dbm = nb->rx_power_dbm + (frame.tx_power_dbm - config_.radio.tx_power_dbm);
  // A radio switched on after a frame's preamble cannot lock onto it (a station that rejoins a
  // running string): it is interference only.
  h.candidate = h.rx_power_dbm >= config_.sync_threshold_dbm && frame.start_ns >= start_ns_;
  if (h.candidate) {
    h.frame = frame;
  } else {
    // Interference only: its power and timing matter, not its bits.
    h.frame.station = frame.station;
    h.frame.start_ns = frame.start_ns;
    h.frame.airtime_ns = frame.airtime_ns;
    h.frame.tx_power_dbm = frame.tx_power_dbm;
    h.frame.channel = frame.channel;
  }
  const std::uint64_t id = heard_front_id_ + heard_.size();
  const bool late = frame.start_ns <= processed_ns_;
  heard_.push_back(std::move(h));
  if (!heard_.back().candidate) return;
  ++c_.heard;
  if (late) {
    // Its start was settled without it (it reached us later than the caller's guard): decisions
    // already taken (CCAs, preamble locks) did not see it. Whether the receiver could have
    // locked onto it is decided now from the lock and transmit history.
    ++c_.rx_late;
    if (frame.start_ns <= decided_ns_) ++c_.rx_late_decisive;
    on_rx_start(id, frame.start_ns);
  } else {
    schedule_heard(frame.start_ns, Ev::rx_start, id, frame.station);
  }
  schedule_heard(frame.end_ns(), Ev::rx_end, id, frame.station);
}

const Station::Heard* Station::heard(std::uint64_t id) const {
  if (id < heard_front_id_ || id - heard_front_id_ >= heard_.size()) return nullptr;
  return &heard_[static_cast<std::size_t>(id - heard_front_id_)];
}

Station::Heard* Station::heard(std::uint64_t id) {
  return const_cast<Heard*>(std::as_const(*this).heard(id));
}

void Station::set_uplink_feed(UplinkFeed feed, TimeNs now_ns) {
  feed_ = std::move(feed);
  if (feed_) top_up(now_ns);
}

void Station::top_up(TimeNs at_ns) {
  while (feed_ && queue_depth() < queue_.capacity()) {
    auto payload = feed_(at_ns);
    if (!payload) {
      feed_ = nullptr;  // exhausted: nothing more to ask
      return;
    }
    submit_uplink(at_ns, std::move(*payload));
  }
}

TimeNs Station::next_live_event_ns() {
  while (!events_.empty() && stale(events_.top())) events_.pop();
  return events_.empty() ? kNever : events_.top().at_ns;
}

bool Station::submit_uplink(TimeNs now_ns, std::vector<std::uint8_t> payload) {
  return submit(Direction::uplink, now_ns, std::move(payload));
}

bool Station::submit_downlink(TimeNs now_ns, std::vector<std::uint8_t> payload) {
  return submit(Direction::downlink, now_ns, std::move(payload));
}

bool Station::submit(Direction d, TimeNs now_ns, std::vector<std::uint8_t> payload) {
  ++c_.submitted;
  if (payload.size() > static_cast<std::size_t>(config_.radio.max_rf_payload_bytes)) {
    drop(d, DropReason::oversize, now_ns, std::move(payload));
    return false;
  }
  return admit(d, std::move(payload), now_ns);
}

bool Station::admit(Direction d, std::vector<std::uint8_t> payload, TimeNs at_ns) {
  if (queue_depth() >= queue_.capacity()) {
    drop(d, DropReason::queue_full, at_ns, std::move(payload));
    return false;
  }
  if (config_.uart_octet_ns == 0) {
    enqueue({d, std::move(payload), at_ns}, at_ns);
    return true;
  }
  // Into the MCU's queue; it goes to the module as a TX16 request when the line and CTS allow.
  mcu_queue_.push_back({d, std::move(payload), at_ns});
  note_queue_depth(at_ns);
  mcu_pump(at_ns);
  return true;
}

TimeNs Station::serial_time_ns(std::size_t wire_octets) const {
  return static_cast<TimeNs>(wire_octets) * config_.uart_octet_ns;
}

void Station::mcu_pump(TimeNs at_ns) {
  if (di_ || !cts_ || mcu_queue_.empty() || awaiting_tx_status_) return;
  DiWrite w;
  w.item = std::move(mcu_queue_.front());
  mcu_queue_.pop_front();
  // The TX16 request as the MCU writes it: its bytes decide the escapes (API mode 2).
  XbeeTx16Request req;
  if (config_.serial.sends_tx_status()) {
    frame_id_ = static_cast<std::uint8_t>(frame_id_ == 0xFF ? 1 : frame_id_ + 1);
    req.frame_id = frame_id_;
    w.item.api_frame_id = frame_id_;
    awaiting_tx_status_ = config_.serial.host_waits_tx_status;
  }
  XbeeApiFrame frame;
  if (dm_) {
    // Transmit Request 0x10 to the far end of the string; the module finds the way.
    const int target = w.item.direction == Direction::uplink ? config_.stations - 1 : 0;
    frame = digimesh_transmit_request(req.frame_id, station_address(target), w.item.payload);
  } else {
    const int hop = routes_.current(w.item.direction);
    req.destination = hop >= 0 ? station_address(hop) : kBroadcastAddress;
    req.options = config_.ack ? 0 : xbee::kOptionDisableAck;
    req.rf_data = w.item.payload;
    frame = to_api_frame(req);
  }
  w.frame_octets = config_.serial.frame_octets(frame, w.item.payload.size());
  w.wire_octets = config_.serial.wire_octets(frame, w.item.payload.size());
  di_ = std::move(w);
  ++c_.uart_in_frames;
  c_.uart_in_octets += di_->wire_octets;
  di_continue(at_ns);
}

void Station::di_continue(TimeNs at_ns) {
  DiWrite& w = *di_;
  const std::size_t high = config_.serial.cts_high_fill();
  const std::size_t room = high > di_fill_ ? high - di_fill_ : 0;
  const std::size_t remaining = w.frame_octets - w.written;
  if (room == 0) {
    // CTS is de-asserted before the next octet: the MCU waits for the module to take a frame.
    cts_ = false;
    w.paused = true;
    ++c_.cts_holds;
    return;
  }
  w.paused = false;
  w.step = std::min(room, remaining);
  // Octets cross the wire at one per octet time; escapes spread evenly over the frame (the
  // whole frame, written without a hold, takes exactly wire_octets octet times).
  const TimeNs total = serial_time_ns(w.wire_octets);
  const auto before =
      static_cast<TimeNs>(std::llround(static_cast<double>(total) * static_cast<double>(w.written) /
                                       static_cast<double>(w.frame_octets)));
  const auto after = static_cast<TimeNs>(
      std::llround(static_cast<double>(total) * static_cast<double>(w.written + w.step) /
                   static_cast<double>(w.frame_octets)));
  w.step_ns = after - before;
  schedule(at_ns + w.step_ns, Ev::serial_in, ++di_token_);
}

void Station::on_serial_in(TimeNs at_ns) {
  DiWrite& w = *di_;
  w.written += w.step;
  di_fill_ += w.step;
  c_.uart_in_busy_ns += w.step_ns;
  c_.di_high_water_octets = std::max(c_.di_high_water_octets, di_fill_);
  if (di_fill_ > config_.serial.di_buffer_octets) {
    throw std::logic_error("Station: the DI buffer overflowed under CTS flow control");
  }
  if (w.written < w.frame_octets) {
    di_continue(at_ns);  // reached the CTS threshold: holds
    return;
  }
  QueuedPayload item = std::move(w.item);
  item.serial_octets = w.frame_octets;
  di_.reset();
  if (di_fill_ >= config_.serial.cts_high_fill()) cts_ = false;
  enqueue(std::move(item), at_ns);
  mcu_pump(at_ns);
}

void Station::module_took(QueuedPayload& item, TimeNs at_ns) {
  if (item.serial_octets == 0) return;
  di_fill_ -= item.serial_octets;
  item.serial_octets = 0;
  if (!cts_ && di_fill_ <= config_.serial.cts_resume_fill()) {
    cts_ = true;
    if (di_ && di_->paused) {
      di_continue(at_ns);
    } else {
      mcu_pump(at_ns);
    }
  }
}

void Station::do_push(bool status, QueuedPayload item, bool deliver, std::size_t frame_octets,
                      std::size_t wire_octets, TimeNs at_ns) {
  do_fill_ += frame_octets;
  c_.do_high_water_octets = std::max(c_.do_high_water_octets, do_fill_);
  do_.push_back({status, std::move(item), deliver, frame_octets, wire_octets});
  do_pump(at_ns);
}

void Station::do_pump(TimeNs at_ns) {
  if (do_busy_ || do_.empty()) return;
  do_busy_ = true;
  // RTS is never held off: the MCU reads whenever the module sends.
  schedule(at_ns + serial_time_ns(do_.front().wire_octets), Ev::serial_out, 0);
}

void Station::on_serial_out(TimeNs at_ns, StationSink& sink) {
  DoItem o = std::move(do_.front());
  do_.pop_front();
  do_busy_ = false;
  do_fill_ -= o.frame_octets;
  ++c_.uart_out_frames;
  c_.uart_out_octets += o.wire_octets;
  c_.uart_out_busy_ns += serial_time_ns(o.wire_octets);
  if (o.status) {
    ++c_.tx_status_frames;
    awaiting_tx_status_ = false;
    // A CCA-failure status with the packet the MCU still holds: to the head of its queue.
    if (o.deliver) mcu_queue_.push_front(std::move(o.item));
    if (o.deliver || config_.serial.host_waits_tx_status) mcu_pump(at_ns);
  } else if (o.deliver) {
    ++c_.delivered;
    sink.deliver(o.item.direction, o.item.payload, at_ns);
  } else if (admit(o.item.direction, std::move(o.item.payload), at_ns)) {
    ++c_.forwarded;
  }
  do_pump(at_ns);
}

void Station::enqueue(QueuedPayload item, TimeNs at_ns) {
  if (dm_ && !item.nwk) {
    nwk_originate(std::move(item), at_ns);  // a payload from the MCU: this module is its source
    return;
  }
  if (queue_.size() >= queue_.capacity()) {
    // Only when frames put back after a reroute overfilled it.
    drop(item.direction, DropReason::queue_full, at_ns, std::move(item.payload));
    return;
  }
  queue_.push(std::move(item));
  note_queue_depth(at_ns);
  kick(at_ns);
}

void Station::kick(TimeNs at_ns) {
  if (in_flight_ || kick_pending_ || queue_.empty()) return;
  kick_pending_ = true;
  schedule(std::max(at_ns, mac_idle_from_ns_), Ev::mac_kick, 0);
}

void Station::set_neighbour_alive(int index, bool alive, TimeNs now_ns) {
  // A DigiMesh module knows nothing of its neighbours' processes: it learns of a dead relay
  // from missing MAC and network ACKs only.
  if (dm_) return;
  for (const RouteChange& c : routes_.set_alive(index, alive, now_ns)) note_route(c, now_ns);
  kick(now_ns);
}

void Station::drop(Direction d, DropReason r, TimeNs at_ns, std::vector<std::uint8_t> payload) {
  ++c_.drops[static_cast<std::size_t>(r)];
  StationEvent e;
  e.kind = StationEventKind::drop;
  e.at_ns = at_ns;
  e.direction = d;
  e.reason = r;
  e.queue_depth = queue_.size();
  e.payload = std::move(payload);
  pending_events_.push_back(std::move(e));
}

void Station::note_queue_depth(TimeNs at_ns) {
  path_high_water_ = std::max(path_high_water_, queue_depth());
  StationEvent e;
  e.kind = StationEventKind::queue_depth;
  e.at_ns = at_ns;
  e.queue_depth = queue_depth();
  pending_events_.push_back(e);
}

void Station::note_route(const std::optional<RouteChange>& c, TimeNs at_ns) {
  if (!c) return;
  ++c_.route_changes;
  StationEvent e;
  e.kind = StationEventKind::route_change;
  e.at_ns = at_ns;
  e.direction = c->direction;
  e.route = *c;
  e.queue_depth = queue_.size();
  pending_events_.push_back(e);
}

void Station::advance(TimeNs now_ns, TimeNs settled_until_ns, StationSink& sink) {
  for (const StationEvent& e : pending_events_) sink.event(e);
  pending_events_.clear();
  while (!events_.empty()) {
    const Event e = events_.top();
    if (stale(e)) {
      // A MAC step that was cancelled (an ACK came before its timeout): nothing to decide, so
      // it must not hold back the events behind it for a settlement it does not need.
      events_.pop();
      continue;
    }
    TimeNs limit = needs_settlement(e.kind) ? settled_until_ns : now_ns;
    if (e.kind == Ev::ack_timeout) limit -= config_.ack_decision_extra_ns;
    if (e.at_ns > limit) break;
    events_.pop();
    if (needs_settlement(e.kind)) {
      processed_ns_ = std::max(processed_ns_, e.at_ns);
      decided_ns_ = std::max(decided_ns_, e.at_ns);
    }
    handle(e, sink);
    // The saturating source refills once every event of this instant is done (as the
    // virtual air once topped its BHA up after advancing it to an event time).
    if (feed_ && next_live_event_ns() > e.at_ns) top_up(e.at_ns);
    for (const StationEvent& pe : pending_events_) sink.event(pe);
    pending_events_.clear();
  }
  // Idle settlement stops one ACK allowance short: an ACK may still arrive that late without
  // any decision having missed it (only decisions taken above mark time as processed).
  processed_ns_ = std::max(processed_ns_, std::min(settled_until_ns - config_.ack_decision_extra_ns,
                                                   next_event_ns() - 1));
  prune(settled_until_ns - kHistory_ns);
}

void Station::prune(TimeNs horizon_ns) {
  while (!heard_.empty()) {
    const Heard& h = heard_.front();
    if (h.frame.end_ns() >= horizon_ns || (h.candidate && !h.decided)) break;
    heard_.pop_front();
    ++heard_front_id_;
  }
  while (!own_tx_.empty() && own_tx_.front().end_ns < horizon_ns) own_tx_.pop_front();
}

void Station::handle(const Event& e, StationSink& sink) {
  switch (e.kind) {
    case Ev::mac_kick:
      kick_pending_ = false;
      try_start_frame(e.at_ns);
      break;
    case Ev::serial_in:
      if (e.ref == di_token_ && di_) on_serial_in(e.at_ns);
      break;
    case Ev::serial_out:
      on_serial_out(e.at_ns, sink);
      break;
    case Ev::rx_start:
      on_rx_start(e.ref, e.at_ns);
      break;
    case Ev::rx_end:
      on_rx_end(e.ref, e.at_ns, sink);
      break;
    case Ev::cca_end: {
      if (e.ref != mac_token_ || !in_flight_) break;
      const TimeNs window_start = in_flight_->cca_start_ns;
      // CCA mode 1: energy of any heard frame above the threshold inside the window. Our own
      // transmissions (an ACK being sent or due) also make the channel unusable: the radio is
      // half duplex and a frame sent now would overlap them.
      std::vector<HeardTransmission> loud;
      for (const Heard& h : heard_) {
        if (h.rx_power_dbm >= config_.cca_threshold_dbm) {
          loud.push_back({h.frame.start_ns, h.frame.end_ns(), h.rx_power_dbm});
        }
      }
      sort_by_time(loud);
      const TimeNs planned_end =
          e.at_ns + phy::kTurnaround_ns + phy::airtime_ns(in_flight_->psdu.size());
      const bool busy = ReceiverChannel::channel_busy(window_start, e.at_ns - window_start, loud) ||
                        own_tx_overlaps(window_start, planned_end);
      if (busy) ++c_.cca_busy;
      apply(mac_.on_cca(e.at_ns, busy, rng_), sink);
      break;
    }
    case Ev::tx_end:
      if (e.ref != mac_token_ || !in_flight_) break;
      apply(mac_.on_tx_end(e.at_ns, rng_), sink);
      break;
    case Ev::ack_timeout:
      if (e.ref != mac_token_ || !in_flight_ || !in_flight_->awaiting_ack) break;
      in_flight_->awaiting_ack = false;
      apply(mac_.on_ack_timeout(e.at_ns, rng_), sink);
      break;
    case Ev::nwk_timeout:
      if (e.ref != nwk_token_ || !txn_) break;
      if (txn_->state == TxnState::awaiting_ack) {
        nwk_attempt_failed(e.at_ns);
      } else if (txn_->state == TxnState::discovering) {
        // No route reply in time: the packet is given up (TX status "route not found").
        ++c_.nwk_failures;
        drop(txn_->item.direction, DropReason::no_route, e.at_ns, txn_->item.payload);
        nwk_finish(0x25, e.at_ns);
      }
      break;
    case Ev::nwk_release: {
      auto it = delayed_.find(e.ref);
      if (it == delayed_.end()) break;
      QueuedPayload q = std::move(it->second);
      delayed_.erase(it);
      if (nwk_send(std::move(q), e.at_ns)) ++c_.route_requests_tx;
      break;
    }
  }
}

void Station::try_start_frame(TimeNs now_ns) {
  if (in_flight_) return;
  // The transceiver is busy while it sends an ACK (the hardware's auto-ACK); CSMA starts after.
  TimeNs radio_free = mac_idle_from_ns_;
  for (const Interval& i : own_tx_) {
    if (i.end_ns > now_ns) radio_free = std::max(radio_free, i.end_ns);
  }
  if (now_ns < radio_free) {
    kick_pending_ = true;
    schedule(radio_free, Ev::mac_kick, 0);
    return;
  }
  while (dm_ && !queue_.empty()) {
    // DigiMesh: the next hop from the route table (a route request is a MAC broadcast).
    const NwkHeader h = *queue_.front().nwk;
    const bool broadcast = h.kind == NwkKind::route_request;
    int hop = -1;
    if (!broadcast) {
      const auto r = route_.find(h.target);
      if (r == route_.end()) {
        QueuedPayload gone = queue_.pop();
        module_took(gone, now_ns);
        if (txn_ && h.kind == NwkKind::data && h.origin == config_.index &&
            h.sequence == txn_->item.nwk->sequence) {
          txn_->queued = false;
          nwk_attempt_failed(now_ns);  // no route known: as a failed attempt
        } else {
          drop(gone.direction, DropReason::no_route, now_ns, std::move(gone.payload));
        }
        note_queue_depth(now_ns);
        continue;
      }
      hop = r->second;
    }
    InFlight f;
    f.item = queue_.pop();
    module_took(f.item, now_ns);
    f.hop = HopChoice{hop, false};
    f.sequence = next_sequence_++;
    const bool ack = config_.ack && !broadcast;
    const MacFrame frame = make_short_data_frame(
        config_.pan_id, config_.address, broadcast ? kBroadcastAddress : station_address(hop),
        f.sequence, ack, encode_nwk_frame(h, f.item.payload));
    f.psdu = encode_mac_frame(frame);
    const std::size_t octets = f.psdu.size();
    in_flight_ = std::move(f);
    note_queue_depth(now_ns);
    ++mac_token_;
    const TimeNs start =
        now_ns + (config_.uart_octet_ns > 0 ? config_.serial.module_processing_ns : 0);
    const MacAction a = mac_.start(start, octets, ack, rng_);
    in_flight_->cca_start_ns = a.at_ns;
    schedule(a.at_ns + a.duration_ns, Ev::cca_end, mac_token_);
    return;
  }
  while (!queue_.empty()) {
    const Direction d = queue_.front().direction;
    const std::optional<HopChoice> hop = routes_.choose(d, now_ns);
    if (!hop) {
      if (!routes_.has_candidates(d)) {
        QueuedPayload gone = queue_.pop();
        module_took(gone, now_ns);
        drop(d, DropReason::no_route, now_ns, std::move(gone.payload));
        note_queue_depth(now_ns);
        continue;
      }
      // Every hop is down: hold the queue (store and forward) until the next probe, or, when
      // every hop lost its liveliness, until one returns (set_neighbour_alive kicks the MAC).
      if (const auto probe = routes_.next_probe_ns(d)) {
        kick_pending_ = true;
        schedule(std::max(now_ns + 1, *probe), Ev::mac_kick, 0);
      }
      return;
    }
    InFlight f;
    f.item = queue_.pop();
    module_took(f.item, now_ns);
    f.hop = *hop;
    f.sequence = next_sequence_++;
    if (hop->probe) ++c_.probes;
    const MacFrame frame =
        make_short_data_frame(config_.pan_id, config_.address, station_address(hop->index),
                              f.sequence, config_.ack, f.item.payload);
    f.psdu = encode_mac_frame(frame);
    const std::size_t octets = f.psdu.size();
    in_flight_ = std::move(f);
    note_queue_depth(now_ns);
    ++mac_token_;
    // The firmware's time from the TX request to CSMA (with a UART: the module's processing).
    const TimeNs start =
        now_ns + (config_.uart_octet_ns > 0 ? config_.serial.module_processing_ns : 0);
    const MacAction a = mac_.start(start, octets, config_.ack, rng_);
    in_flight_->cca_start_ns = a.at_ns;
    schedule(a.at_ns + a.duration_ns, Ev::cca_end, mac_token_);
    return;
  }
}

void Station::apply(const MacAction& a, StationSink& sink) {
  switch (a.kind) {
    case MacActionKind::cca:
      ++mac_token_;
      in_flight_->cca_start_ns = a.at_ns;
      in_flight_->tx_end_ns = kNever;
      schedule(a.at_ns + a.duration_ns, Ev::cca_end, mac_token_);
      break;
    case MacActionKind::transmit: {
      ++mac_token_;
      AirFrame out;
      out.station = config_.index;
      out.start_ns = a.at_ns;
      out.airtime_ns = a.duration_ns;
      out.tx_power_dbm = config_.radio.tx_power_dbm;
      out.channel = config_.channel;
      out.psdu = in_flight_->psdu;
      own_tx_.push_back({out.start_ns, out.end_ns()});
      c_.tx_time_ns += out.airtime_ns;
      ++c_.frames_tx;
      ++c_.data_tx;
      if (mac_.transmissions() > 1) ++c_.retries;
      if (mac_.transmissions() == 1 && in_flight_->item.direction == Direction::uplink &&
          in_flight_->hop.index >= 0) {
        ++tx_to_[in_flight_->hop.index].first_transmissions;
      }
      in_flight_->tx_end_ns = out.end_ns();
      sink.transmit(out);
      schedule(out.end_ns(), Ev::tx_end, mac_token_);
      break;
    }
    case MacActionKind::await_ack:
      ++mac_token_;
      in_flight_->awaiting_ack = true;
      in_flight_->ack_deadline_ns = a.at_ns;
      schedule(a.at_ns, Ev::ack_timeout, mac_token_);
      break;
    case MacActionKind::done:
      finish_frame(a);
      break;
  }
}

void Station::finish_frame(const MacAction& a) {
  if (dm_) {
    finish_nwk_frame(a);
    return;
  }
  InFlight f = std::move(*in_flight_);
  in_flight_.reset();
  ++mac_token_;
  mac_idle_from_ns_ = a.at_ns;
  const Direction d = f.item.direction;
  const TimeNs t = a.at_ns;
  const bool resend = config_.uart_octet_ns > 0 && config_.serial.sends_tx_status() &&
                      a.outcome == MacOutcome::channel_access_failure && !f.hop.probe &&
                      mac_.transmissions() == 0 &&
                      f.item.mcu_resends < config_.serial.mcu_resends_on_cca_failure;
  if (config_.uart_octet_ns > 0 && config_.serial.sends_tx_status()) {
    // TX status (0x89) to the MCU once the module knows the outcome; it queues on the line out.
    // After a CCA failure the MCU, which still holds the packet, writes it again when it reads
    // the status.
    QueuedPayload again;
    if (resend) {
      again = std::move(f.item);
      ++again.mcu_resends;
    }
    do_push(true, std::move(again), resend, xbee::kTxStatusFrameOctets,
            api_frame_wire_octets(
                to_api_frame(XbeeTxStatus{
                    f.item.api_frame_id,
                    a.outcome == MacOutcome::success
                        ? XbeeTxStatusCode::success
                        : (a.outcome == MacOutcome::no_ack ? XbeeTxStatusCode::no_ack
                                                           : XbeeTxStatusCode::cca_failure)}),
                config_.serial.api_mode),
            t);
  }
  if (a.outcome == MacOutcome::success) {
    ++c_.sent_ok;
    note_route(routes_.report_success(d, f.hop.index, t), t);
  } else if (f.hop.probe) {
    // The probed hop is still silent; the frame goes on by the current route.
    ++c_.probes_failed;
    if (a.outcome == MacOutcome::no_ack) routes_.report_failure(d, f.hop.index, true, t);
    queue_.push_front(std::move(f.item));
  } else if (a.outcome == MacOutcome::no_ack) {
    const std::optional<RouteChange> change = routes_.report_failure(d, f.hop.index, false, t);
    note_route(change, t);
    if (change && change->to_index >= 0) {
      ++c_.rerouted;
      queue_.push_front(std::move(f.item));
    } else if (change) {
      // No hop is up any more: keep the frame and wait for a probe to find one.
      queue_.push_front(std::move(f.item));
    } else {
      drop(d, DropReason::retries_exhausted, t, std::move(f.item.payload));
    }
  } else if (resend) {
    ++c_.mcu_resends;  // the MCU has it back (with the TX status) and writes it again
  } else {
    drop(d, DropReason::channel_access_failure, t, std::move(f.item.payload));
  }
  note_queue_depth(t);
  kick(t);
}

bool Station::own_tx_overlaps(TimeNs start_ns, TimeNs end_ns) const {
  return std::any_of(own_tx_.begin(), own_tx_.end(),
                     [&](const Interval& i) { return i.start_ns < end_ns && i.end_ns > start_ns; });
}

void Station::on_rx_start(std::uint64_t id, TimeNs at_ns) {
  Heard* h = heard(id);
  if (!h) return;
  if (own_tx_overlaps(at_ns, at_ns + 1)) {
    ++c_.rx_half_duplex;
    return;
  }
  if (rx_locked_until_ns_ > at_ns) {
    ++c_.rx_receiver_busy;  // locked on an earlier preamble: this one is interference only
    return;
  }
  h->synced = true;
  rx_locked_until_ns_ = h->frame.end_ns();
  c_.rx_time_ns += h->frame.airtime_ns;
}

void Station::on_rx_end(std::uint64_t id, TimeNs at_ns, StationSink& sink) {
  Heard* h = heard(id);
  if (!h) return;
  h->decided = true;
  if (!h->synced) return;
  const TimeNs start = h->frame.start_ns;
  if (own_tx_overlaps(start, at_ns)) {
    ++c_.rx_half_duplex;  // this radio started sending in the middle of it
    return;
  }
  if (!addressed_here(h->frame.psdu)) {
    // Address filtering: a frame for another station changes nothing here but a counter, so
    // its bits are not drawn (the receiver was still locked on it for its whole airtime).
    ++c_.overheard;
    return;
  }
  std::vector<HeardTransmission> overlapping;
  for (std::size_t i = 0; i < heard_.size(); ++i) {
    if (heard_front_id_ + i == id) continue;
    const Heard& o = heard_[i];
    if (o.frame.start_ns < at_ns && o.frame.end_ns() > start) {
      overlapping.push_back({o.frame.start_ns, o.frame.end_ns(), o.rx_power_dbm});
    }
  }
  // In time order, whatever order the frames were handed in (stations running apart hand
  // them in in any interleaving; the SINR sums must not depend on it).
  sort_by_time(overlapping);
  std::vector<std::uint8_t> psdu = h->frame.psdu;
  const int from = h->frame.station;
  const double rx_dbm = h->rx_power_dbm;
  const ChannelReception r = channel_.receive(start, rx_dbm, psdu, overlapping, rng_);
  if (!r.synchronised) {
    ++c_.rx_sync_lost;
    return;
  }
  // The PHR told the receiver the length: frames longer than an ACK are data frames.
  LinkReceiveStats& link = rx_from_[from];
  const bool data_sized = psdu.size() > mac::kAckMpduOctets;
  if (data_sized) ++link.data_frames;
  if (!r.mac.ok()) {
    ++c_.rx_fcs_error;
    return;
  }
  ++c_.rx_ok;
  if (data_sized) ++link.data_ok;
  link.last_rssi_dbm = r.rssi_dbm;
  link.last_lqi = r.lqi;
  c_.last_rssi_dbm = r.rssi_dbm;
  c_.last_lqi = r.lqi;
  on_good_frame(r.mac.frame, from, at_ns, sink);
}

void Station::on_good_frame(const MacFrame& f, int from, TimeNs end_ns, StationSink& sink) {
  if (f.type == MacFrameType::ack) {
    // 802.15.4 ACKs carry no addresses: the sequence number is all that matches them.
    if (in_flight_ && in_flight_->awaiting_ack && f.sequence == in_flight_->sequence &&
        end_ns <= in_flight_->ack_deadline_ns) {
      in_flight_->awaiting_ack = false;
      ++c_.acks_rx;
      if (from != in_flight_->hop.index) ++c_.acks_misattributed;
      if (mac_.transmissions() == 1 && in_flight_->item.direction == Direction::uplink) {
        ++tx_to_[in_flight_->hop.index].first_acked;
      }
      ++mac_token_;  // cancels the pending timeout
      apply(mac_.on_ack(end_ns), sink);
    }
    return;
  }
  if (f.type != MacFrameType::data) return;
  if (f.dst_address != config_.address && f.dst_address != kBroadcastAddress) {
    ++c_.overheard;  // its corrupted header pointed here, yet the FCS passed: not for us
    return;
  }
  if (f.ack_request && f.dst_address == config_.address) send_ack(f.sequence, end_ns, sink);

  auto [it, fresh] = last_from_.try_emplace(from, LastSeen{f.sequence, end_ns});
  if (!fresh) {
    const bool repeat = it->second.sequence == f.sequence &&
                        end_ns - it->second.at_ns <= config_.duplicate_window_ns;
    it->second = {f.sequence, end_ns};
    if (repeat) {
      ++c_.duplicates_mac;
      return;
    }
  }
  if (dm_) {
    on_nwk_frame(f, from, end_ns, sink);
    return;
  }
  const Direction d = from < config_.index ? Direction::uplink : Direction::downlink;
  const bool end_of_string = (d == Direction::uplink && config_.index == config_.stations - 1) ||
                             (d == Direction::downlink && config_.index == 0);
  if (end_of_string && config_.uart_octet_ns == 0) {
    ++c_.delivered;
    sink.deliver(d, f.payload, end_ns);
    return;
  }
  if (!end_of_string && seen_payload(d, f.payload)) {
    ++c_.duplicates_payload;
    return;
  }
  if (config_.uart_octet_ns == 0) {
    if (admit(d, f.payload, end_ns)) ++c_.forwarded;
    return;
  }
  // RX16 API frame out of the radio to the MCU, through the DO buffer; a packet that does not
  // fit is dropped whole (its MAC ACK has gone out: the sender counts it as delivered).
  XbeeRx16Indicator ind;
  ind.source = station_address(from);
  ind.rssi_minus_dbm = static_cast<std::uint8_t>(std::clamp(-c_.last_rssi_dbm, 0.0, 255.0));
  ind.rf_data = f.payload;
  const XbeeApiFrame frame = to_api_frame(ind);
  const std::size_t octets = config_.serial.frame_octets(frame, f.payload.size());
  if (do_fill_ + octets > config_.serial.do_buffer_octets) {
    drop(d, DropReason::serial_buffer_full, end_ns, f.payload);
    return;
  }
  do_push(false, {d, f.payload, end_ns}, end_of_string, octets,
          config_.serial.wire_octets(frame, f.payload.size()), end_ns);
}

// ---- DigiMesh network layer --------------------------------------------------------------

void Station::nwk_originate(QueuedPayload item, TimeNs at_ns) {
  const int target = item.direction == Direction::uplink ? config_.stations - 1 : 0;
  NwkHeader h;
  h.kind = NwkKind::data;
  h.origin = config_.index;
  h.target = target;
  h.sequence = next_nwk_sequence_++;
  item.nwk = h;
  ++c_.nwk_originated;
  if (txn_) {
    // One network-level transaction at a time (model choice, docs/throughput.md): the next
    // payload waits in the module, holding its DI buffer octets.
    nwk_wait_.push_back(std::move(item));
    note_queue_depth(at_ns);
    return;
  }
  nwk_start(std::move(item), at_ns);
}

void Station::nwk_start(QueuedPayload item, TimeNs at_ns) {
  Transaction t;
  t.item = item;
  t.item.serial_octets = 0;  // the copy kept for resends holds no DI buffer space
  t.target = item.nwk->target;
  txn_ = std::move(t);
  ++nwk_token_;
  enqueue(std::move(item), at_ns);
}

void Station::nwk_resend(TimeNs at_ns) {
  txn_->state = TxnState::sending;
  txn_->queued = true;
  ++nwk_token_;  // cancels a pending timeout
  queue_.push_front(txn_->item);
  note_queue_depth(at_ns);
  kick(at_ns);
}

void Station::nwk_attempt_failed(TimeNs at_ns) {
  const DigiMeshParams& p = config_.digimesh;
  if (txn_->attempts < p.mesh_retries + 1) {
    ++txn_->attempts;
    ++c_.nwk_retries;
    nwk_resend(at_ns);
    return;
  }
  if (p.mesh_retries == 0 || txn_->discovered) {
    // MR = 0: no network ACKs and no route repair (90000991, MR); or the route a discovery
    // just found failed as well: the packet is given up.
    ++c_.nwk_failures;
    drop(txn_->item.direction, DropReason::retries_exhausted, at_ns, txn_->item.payload);
    nwk_finish(0x21, at_ns);
    return;
  }
  // Every attempt failed: the route is broken. Route discovery (90000991, "Route discovery"):
  // a route request broadcast; the target answers with a route reply along the reverse path.
  ++c_.route_discoveries;
  txn_->state = TxnState::discovering;
  txn_->discovered = true;
  ++nwk_token_;
  schedule(at_ns + route_discovery_timeout_ns(p), Ev::nwk_timeout, nwk_token_);
  QueuedPayload q =
      nwk_control(towards(txn_->target), NwkKind::route_request, config_.index, txn_->target);
  q.enqueued_ns = at_ns;
  q.nwk->request_id = ++next_request_id_;
  last_request_[config_.index] = q.nwk->request_id;
  if (nwk_send(std::move(q), at_ns)) ++c_.route_requests_tx;
}

void Station::nwk_finish(std::uint8_t delivery_status, TimeNs at_ns) {
  if (config_.uart_octet_ns > 0 && config_.serial.sends_tx_status() &&
      txn_->item.api_frame_id != 0) {
    const XbeeApiFrame status = digimesh_transmit_status(
        txn_->item.api_frame_id, static_cast<std::uint8_t>(txn_->attempts - 1), delivery_status,
        txn_->discovered ? 0x02 : 0x00);
    do_push(true, {}, false, api_frame_octets(status),
            api_frame_wire_octets(status, config_.serial.api_mode), at_ns);
  }
  txn_.reset();
  ++nwk_token_;
  if (!nwk_wait_.empty()) {
    QueuedPayload next = std::move(nwk_wait_.front());
    nwk_wait_.pop_front();
    nwk_start(std::move(next), at_ns);
  } else {
    note_queue_depth(at_ns);
  }
}

bool Station::nwk_send(QueuedPayload item, TimeNs at_ns) {
  if (queue_depth() >= queue_.capacity()) {
    drop(item.direction, DropReason::queue_full, at_ns, std::move(item.payload));
    return false;
  }
  item.enqueued_ns = at_ns;
  queue_.push(std::move(item));
  note_queue_depth(at_ns);
  kick(at_ns);
  return true;
}

void Station::set_route(int target, int hop, TimeNs at_ns) {
  auto [it, fresh] = route_.try_emplace(target, hop);
  const int old = fresh ? -1 : it->second;
  if (old == hop) return;
  it->second = hop;
  if (target == 0 || target == config_.stations - 1) {
    note_route(RouteChange{towards(target), old, hop}, at_ns);
  }
}

void Station::finish_nwk_frame(const MacAction& a) {
  InFlight f = std::move(*in_flight_);
  in_flight_.reset();
  ++mac_token_;
  mac_idle_from_ns_ = a.at_ns;
  const TimeNs t = a.at_ns;
  const NwkHeader& h = *f.item.nwk;
  const bool own = txn_ && txn_->queued && h.kind == NwkKind::data && h.origin == config_.index &&
                   h.sequence == txn_->item.nwk->sequence;
  if (a.outcome == MacOutcome::success) {
    ++c_.sent_ok;
    if (own) {
      // On its way: wait for the network ACK "the time it takes to traverse the network twice".
      txn_->queued = false;
      txn_->state = TxnState::awaiting_ack;
      ++nwk_token_;
      schedule(t + network_ack_timeout_ns(config_.digimesh), Ev::nwk_timeout, nwk_token_);
    }
  } else if (own) {
    txn_->queued = false;
    nwk_attempt_failed(t);  // the first hop did not take it: as a failed attempt
  } else {
    // A router gives up a frame its next hop did not take; the source's network retries and
    // route discovery repair the route.
    drop(f.item.direction,
         a.outcome == MacOutcome::no_ack ? DropReason::retries_exhausted
                                         : DropReason::channel_access_failure,
         t, std::move(f.item.payload));
  }
  note_queue_depth(t);
  kick(t);
}

void Station::on_nwk_frame(const MacFrame& f, int from, TimeNs end_ns, StationSink& sink) {
  const std::optional<NwkHeader> h = decode_nwk_header(f.payload);
  if (!h) {
    ++c_.rx_malformed;
    return;
  }
  const std::span<const std::uint8_t> rf =
      std::span<const std::uint8_t>(f.payload).subspan(digimesh::kNetworkBlockOctets);
  const int self = config_.index;
  const DigiMeshParams& p = config_.digimesh;
  switch (h->kind) {
    case NwkKind::route_request: {
      auto [it, fresh] = last_request_.try_emplace(h->origin, h->request_id);
      if (!fresh) {
        if (it->second == h->request_id) return;  // a copy of one already handled
        it->second = h->request_id;
      }
      if (h->origin == self) return;
      set_route(h->origin, from, end_ns);  // the reverse path
      if (h->target == self) {
        QueuedPayload q = nwk_control(towards(h->origin), NwkKind::route_reply, self, h->origin);
        q.nwk->request_id = h->request_id;
        if (nwk_send(std::move(q), end_ns)) ++c_.route_replies_tx;
        return;
      }
      if (h->hops + 1 >= p.network_hops) return;
      // Rebroadcast after a random 0..NN delay slots (90000991, NN).
      QueuedPayload q;
      q.direction = towards(h->target);
      q.nwk = *h;
      ++q.nwk->hops;
      std::uniform_int_distribution<int> slots(0, p.network_delay_slots);
      const std::uint64_t id = next_delayed_++;
      delayed_.emplace(id, std::move(q));
      schedule(end_ns + slots(rng_) * digimesh::kDelaySlot_ns, Ev::nwk_release, id);
      return;
    }
    case NwkKind::route_reply:
      set_route(h->origin, from, end_ns);
      if (h->target == self) {
        if (txn_ && txn_->state == TxnState::discovering && h->origin == txn_->target) {
          txn_->attempts = 1;
          nwk_resend(end_ns);  // the data again, by the new route
        }
        return;
      }
      break;
    case NwkKind::ack:
      if (h->target == self) {
        if (txn_ && h->origin == txn_->target && h->sequence == txn_->item.nwk->sequence) {
          ++c_.nwk_acks_rx;
          if (txn_->queued) {
            // A resend still waits in the queue: it need not go.
            ForwardingQueue rest(queue_.capacity());
            while (!queue_.empty()) {
              QueuedPayload q = queue_.pop();
              if (q.nwk && q.nwk->kind == NwkKind::data && q.nwk->origin == self &&
                  q.nwk->sequence == h->sequence) {
                continue;
              }
              rest.push_front(std::move(q));
            }
            while (!rest.empty()) queue_.push_front(rest.pop());
          }
          nwk_finish(0x00, end_ns);
        }
        return;
      }
      break;
    case NwkKind::data:
      if (h->target == self) {
        QueuedPayload a = nwk_control(towards(h->origin), NwkKind::ack, self, h->origin);
        a.nwk->sequence = h->sequence;
        if (nwk_send(std::move(a), end_ns)) ++c_.nwk_acks_tx;
        auto [it, fresh] = last_nwk_from_.try_emplace(h->origin, LastSeen{h->sequence, end_ns});
        if (!fresh) {
          const bool repeat = it->second.sequence == h->sequence &&
                              end_ns - it->second.at_ns <= config_.duplicate_window_ns;
          it->second = {h->sequence, end_ns};
          if (repeat) {
            ++c_.nwk_duplicates;  // its network ACK was lost: ACKed again, delivered once
            return;
          }
        }
        const Direction d = h->origin < self ? Direction::uplink : Direction::downlink;
        std::vector<std::uint8_t> payload(rf.begin(), rf.end());
        if (config_.uart_octet_ns == 0) {
          ++c_.delivered;
          sink.deliver(d, payload, end_ns);
          return;
        }
        // Receive Packet 0x90 to the MCU through the DO buffer (dropped whole when full).
        const XbeeApiFrame frame = digimesh_receive_packet(station_address(h->origin), payload);
        const std::size_t octets = config_.serial.frame_octets(frame, payload.size());
        if (do_fill_ + octets > config_.serial.do_buffer_octets) {
          drop(d, DropReason::serial_buffer_full, end_ns, payload);
          return;
        }
        do_push(false, {d, payload, end_ns}, true, octets,
                config_.serial.wire_octets(frame, payload.size()), end_ns);
        return;
      }
      break;
  }
  // Not for this station: route it on (no MCU involved).
  if (h->hops + 1 > p.network_hops) {
    drop(towards(h->target), DropReason::no_route, end_ns, {rf.begin(), rf.end()});
    return;
  }
  QueuedPayload q;
  q.direction = towards(h->target);
  q.payload.assign(rf.begin(), rf.end());
  q.nwk = *h;
  ++q.nwk->hops;
  if (nwk_send(std::move(q), end_ns)) ++c_.forwarded;
}

bool Station::addressed_here(std::span<const std::uint8_t> psdu) const {
  // Judged on the frame as sent: a station only cares about ACKs while it awaits one, and about
  // data frames whose 16-bit destination (after FC 2, sequence 1, destination PAN 2) is its
  // own address or broadcast. Anything else (other address modes, runts) is decoded in full.
  if (psdu.size() == mac::kAckMpduOctets) return in_flight_ && in_flight_->awaiting_ack;
  if (psdu.size() < 7) return true;
  const unsigned dst_mode = (psdu[1] >> 2) & 0x3u;
  if (dst_mode != static_cast<unsigned>(MacAddressMode::short16)) return true;
  const auto dst = static_cast<std::uint16_t>(psdu[5] | (psdu[6] << 8));
  return dst == config_.address || dst == kBroadcastAddress;
}

bool Station::seen_payload(Direction d, std::span<const std::uint8_t> payload) {
  const std::uint64_t h = fnv1a(d, payload);
  if (std::find(recent_payloads_.begin(), recent_payloads_.end(), h) != recent_payloads_.end()) {
    return true;
  }
  recent_payloads_[recent_cursor_] = h;
  recent_cursor_ = (recent_cursor_ + 1) % recent_payloads_.size();
  return false;
}

void Station::send_ack(std::uint8_t sequence, TimeNs at_ns, StationSink& sink) {
  AirFrame ack;
  ack.station = config_.index;
  ack.start_ns = at_ns + phy::kTurnaround_ns;
  ack.psdu = encode_mac_frame(make_ack_frame(sequence));
  ack.airtime_ns = phy::airtime_ns(ack.psdu.size());
  ack.tx_power_dbm = config_.radio.tx_power_dbm;
  ack.channel = config_.channel;
  if (own_tx_overlaps(ack.start_ns, ack.end_ns())) {
    ++c_.acks_not_sent;  // its own data frame already holds the radio then
    return;
  }
  own_tx_.push_back({ack.start_ns, ack.end_ns()});
  c_.tx_time_ns += ack.airtime_ns;
  ++c_.frames_tx;
  ++c_.acks_tx;
  sink.transmit(ack);
}

// Every frame is released by an event of this station: a CCA's end (the data frame starts a
// turnaround later), a reception's end (the ACK, a turnaround later), or an event that leads to
// one of those (MAC kick, serial line, ACK timeout, end of its own frame: each at least a CCA
// and a turnaround before a frame). So pending events bound the next frame from below. Events
// not pending yet come from inputs:
// - a payload handed in: one CCA and a turnaround at the soonest;
// - a data frame addressed to it, which a neighbour below sends up or a neighbour above sends
//   down: its ACK starts a turnaround after that frame's end, and the payload goes on in the
//   frame's direction (up from below, down from above) a forwarding delay after it
//   (min_forward_ns: through the MCU's UART both ways when that is modelled);
// - an ACK, only while a frame of its own is in the MAC: the next frame may follow it (any
//   neighbour's promise plus an ACK's airtime and a turnaround).
// Other heard frames only delay it (a busy CCA). Queued work starts only on its own events
// (MAC kick, serial line). ACKs and data frames are bounded apart: a neighbour settles on
// either (any_ns), but only data is forwarded, so the data promises form two chains, up from
// the BHA and down from the surface, whose every hop adds a frame and a forwarding delay, and an
// idle station's ACK bound is one frame and a turnaround past its inputs' data promises
// (docs/station.md, "Conservative synchronisation").
// Per event: a CCA's end releases its data frame a turnaround later; a reception's end of a
// data frame addressed here its ACK a turnaround later and what it forwards a forwarding delay
// later; a heard ACK while a frame is in the MAC may release the next one after a CCA and the
// turnaround; a frame out of the module to the MCU (received data or a TX status) leads to a
// TX16 request back first; every other event of its own (MAC kick, DI line, ACK timeout, end
// of its own frame) only starts a CCA first (CCA + turnaround). The start of a reception and
// the end of a frame overheard lead to nothing of their own.
// The end of the frame at the head of the module's serial output (the one event of the line):
// what the MCU writes back because of it is a TX16 request for one of the payloads it will
// then hold (the one just read, if it forwards it or writes it again after a CCA failure, or
// one already queued), at least that request's unescaped length on the line before a CCA and
// the turnaround; a delivery at the end of the string or a plain status leads to nothing. The
// frames still behind it on the line end later and release what they do a request later.
Station::FrameBounds Station::after_serial_out(TimeNs at_ns) const {
  const DoItem& o = do_.front();
  const bool pumps = o.status ? (o.deliver || config_.serial.host_waits_tx_status) : !o.deliver;
  TimeNs data = kNever;
  if (pumps) {
    std::size_t shortest = SIZE_MAX;
    if (!o.status || o.deliver) shortest = o.item.payload.size();
    for (const QueuedPayload& q : mcu_queue_) shortest = std::min(shortest, q.payload.size());
    if (shortest != SIZE_MAX) {
      XbeeTx16Request req;
      req.rf_data.assign(shortest, 0);
      data = at_ns + serial_time_ns(api_frame_octets(to_api_frame(req))) + kSubmitLookahead_ns;
    }
  }
  if (do_.size() > 1)
    data = std::min(data, at_ns + serial_time_ns(do_[1].wire_octets) + min_request_serial_ns_ +
                              kSubmitLookahead_ns);
  return {kNever, data};
}

Station::FrameBounds Station::earliest_frames_after(const Event& e) const {
  if (stale(e)) return {};
  switch (e.kind) {
    case Ev::cca_end:
      return {kNever, e.at_ns + kReactionLookahead_ns};
    case Ev::rx_start:
      return {};  // its rx_end is pending too and says more
    case Ev::rx_end: {
      const Heard* h = heard(e.ref);
      if (!h || !h->candidate) return {};
      if (h->frame.psdu.size() <= mac::kAckMpduOctets)
        return {kNever, in_flight_ ? e.at_ns + kSubmitLookahead_ns : kNever};
      if (!addressed_here(h->frame.psdu)) return {};
      return {e.at_ns + kReactionLookahead_ns, e.at_ns + min_forward_ns_};
    }
    case Ev::serial_out:
      if (!dm_ && min_request_serial_ns_ > 0 && !do_.empty()) return after_serial_out(e.at_ns);
      return {kNever, e.at_ns + (dm_ ? 0 : min_request_serial_ns_) + kSubmitLookahead_ns};
    case Ev::tx_end:
      // The end of a frame that asks for an ACK: the MAC waits for it (its reception is a
      // heard frame's event, with its own bound) or for macAckWaitDuration, then starts a CCA.
      if (!in_flight_->psdu.empty() && ((in_flight_->psdu[0] >> 5) & 1u))
        return {kNever, e.at_ns + mac::kAckWait_ns + kSubmitLookahead_ns};
      return {kNever, e.at_ns + kSubmitLookahead_ns};
    case Ev::ack_timeout:
    case Ev::serial_in:
    case Ev::mac_kick:
    case Ev::nwk_timeout:
    case Ev::nwk_release:
      return {kNever, e.at_ns + kSubmitLookahead_ns};
  }
  return {e.at_ns + kReactionLookahead_ns, e.at_ns + kReactionLookahead_ns};
}

TimeNs Station::submit_lookahead_ns(std::size_t octets) const {
  // Transparent mode may packetize before the payload has crossed (RO); DigiMesh's requests
  // are another frame type: the CCA and turnaround alone there.
  if (config_.uart_octet_ns == 0 || dm_ || config_.serial.transparent) return kSubmitLookahead_ns;
  if (submit_lookahead_cache_.first != octets) {
    XbeeTx16Request req;
    req.rf_data.assign(octets, 0);  // zeros are never escaped: the shortest wire form
    submit_lookahead_cache_ = {
        octets, serial_time_ns(config_.serial.frame_octets(to_api_frame(req), octets)) +
                    kSubmitLookahead_ns};
  }
  return submit_lookahead_cache_.second;
}

AckExpectation Station::awaited_ack() const {
  AckExpectation a;
  // Not DigiMesh (its network layer reacts to a MAC outcome in ways not derived here), not a
  // probe (a success may move the route), and only once the frame is on the air.
  if (dm_ || !in_flight_ || in_flight_->hop.probe || in_flight_->hop.index < 0 ||
      in_flight_->tx_end_ns == kNever || in_flight_->psdu.empty() ||
      !((in_flight_->psdu[0] >> 5) & 1u))
    return a;
  const Neighbour* nb = config_.neighbour(in_flight_->hop.index);
  if (!nb) return a;
  const TimeNs start = in_flight_->tx_end_ns + phy::kTurnaround_ns;  // send_ack's timing
  // Decoded only within macAckWaitDuration of the frame's end (on_good_frame).
  if (start + phy::airtime_ns(mac::kAckMpduOctets) > in_flight_->tx_end_ns + mac::kAckWait_ns)
    return a;
  // Strong enough to lock on (on_frame_heard) and to leave no bit to draw (kCertainAckSinr);
  // 0.01 dB above both, so that no rounding of a power on the wire (a float) decides.
  constexpr double kMargin_db = 0.01;
  const double certain_rx_dbm =
      std::max(channel_.noise_floor_dbm() + 10.0 * std::log10(kCertainAckSinr),
               config_.sync_threshold_dbm) +
      kMargin_db;
  a.from = in_flight_->hop.index;
  a.start_ns = start;
  a.sequence = in_flight_->sequence;
  a.channel = config_.channel;
  a.min_tx_power_dbm = certain_rx_dbm - nb->rx_power_dbm + config_.radio.tx_power_dbm;
  return a;
}

bool Station::part_of_ack_wait(const Event& e, const AckExpectation& a) const {
  if (stale(e)) return false;
  if (e.kind == Ev::tx_end || e.kind == Ev::ack_timeout) return true;  // the frame's MAC token
  if (e.kind != Ev::rx_end) return false;
  const Heard* h = heard(e.ref);
  return h && h->frame.station == a.from && h->frame.start_ns == a.start_ns &&
         h->frame.psdu.size() == mac::kAckMpduOctets;
}

PromiseShape Station::promise_shape(TimeNs submit_uplink_ns, TimeNs submit_downlink_ns,
                                    std::size_t submit_octets) const {
  FrameBounds own;
  AckExpectation ack = awaited_ack();
  FrameBounds acked;  // the same without the ACK wait
  for (const Event& e : events_.items()) {
    const FrameBounds b = earliest_frames_after(e);
    own.ack_ns = std::min(own.ack_ns, b.ack_ns);
    own.data_ns = std::min(own.data_ns, b.data_ns);
    if (ack.from >= 0 && !part_of_ack_wait(e, ack)) {
      acked.ack_ns = std::min(acked.ack_ns, b.ack_ns);
      acked.data_ns = std::min(acked.data_ns, b.data_ns);
    }
  }
  if (ack.from >= 0) {
    // What the decoded ACK itself starts (finish_frame, an IFS later at the soonest): the
    // next queued frame's CSMA, and a TX status to the MCU, which writes a request back for a
    // payload it holds (after_serial_out; payloads it gets later have bounds of their own).
    const TimeNs ack_end = ack.start_ns + phy::airtime_ns(mac::kAckMpduOctets);
    if (!queue_.empty()) acked.data_ns = std::min(acked.data_ns, ack_end + kSubmitLookahead_ns);
    if (config_.uart_octet_ns > 0 && config_.serial.sends_tx_status()) {
      const bool pumps = min_request_serial_ns_ == 0 ||
                         (config_.serial.host_waits_tx_status && !mcu_queue_.empty());
      if (pumps)
        acked.data_ns =
            std::min(acked.data_ns, ack_end + min_request_serial_ns_ + kSubmitLookahead_ns);
    }
    ack.in_flight = !queue_.empty();
  }
  PromiseShape s;
  s.in_flight = in_flight_.has_value();
  s.digimesh = dm_;
  s.min_data_ns = min_data_airtime_ns_;
  s.forward_ns = min_forward_ns_;
  s.address = config_.address;
  if (!dm_) {
    // With every hop up, data frames go to the current one (no probes); to another only after
    // a MAC failure: every transmission of a frame unanswered (the shortest frame, its ACK
    // wait, then a CCA and the turnaround before the next), relay/route_table.hpp.
    auto hop_of = [&](Direction d) {
      const int current = routes_.current(d);
      return current >= 0 && routes_.all_up(d) ? current : -1;
    };
    s.uplink_hop = hop_of(Direction::uplink);
    s.downlink_hop = hop_of(Direction::downlink);
    s.reroute_ns = static_cast<TimeNs>(config_.csma.mac_max_frame_retries + 1) *
                   (min_data_airtime_ns_ + mac::kAckWait_ns + kSubmitLookahead_ns);
  }
  const TimeNs after_submit = submit_lookahead_ns(submit_octets);
  const TimeNs up = std::min(own.data_ns, saturating_add(submit_uplink_ns, after_submit));
  const TimeNs down = std::min(own.data_ns, saturating_add(submit_downlink_ns, after_submit));
  if (dm_) {
    // DigiMesh: a frame addressed here may release a frame in either direction (a network ACK
    // goes back the way its data came, a route request is a broadcast from any side), so both
    // data promises follow every neighbour's promise (promise_of). Still no zero-lookahead
    // cycle: each step adds the shortest data frame and the turnaround.
    const TimeNs bound = std::min({own.ack_ns, up, down});
    s.own = {bound, bound, bound};
  } else {
    s.own = {own.ack_ns, up, down};
    if (ack.from >= 0) {
      // The submissions' terms hold with or without the ACK.
      ack.own = {acked.ack_ns,
                 std::min(acked.data_ns, saturating_add(submit_uplink_ns, after_submit)),
                 std::min(acked.data_ns, saturating_add(submit_downlink_ns, after_submit))};
      s.ack = ack;
    }
  }
  return s;
}

Promise Station::promise(const PromiseInputs& in) const {
  return promise_of(promise_shape(in.submit_uplink_ns, in.submit_downlink_ns), in);
}

StationCounters Station::counters(TimeNs now_ns) const {
  StationCounters c = c_;
  c.queue_depth = queue_depth();
  c.queue_high_water = std::max(queue_.high_water(), path_high_water_);
  c.next_hop_up = routes_.current(Direction::uplink);
  c.next_hop_down = routes_.current(Direction::downlink);
  if (dm_) {
    const auto up = route_.find(config_.stations - 1);
    const auto down = route_.find(0);
    c.next_hop_up = config_.index == config_.stations - 1 || up == route_.end() ? -1 : up->second;
    c.next_hop_down = config_.index == 0 || down == route_.end() ? -1 : down->second;
  }
  c.elapsed_ns = std::max<TimeNs>(0, now_ns - start_ns_);
  std::uint64_t first = 0;
  std::uint64_t acked = 0;
  if (auto it = tx_to_.find(c.next_hop_up); it != tx_to_.end()) {
    first = it->second.first_transmissions;
    acked = it->second.first_acked;
  }
  c.measured_uplink_per =
      first ? 1.0 - static_cast<double>(acked) / static_cast<double>(first) : 0.0;
  if (c.elapsed_ns > 0) {
    const double elapsed = static_cast<double>(c.elapsed_ns);
    RadioDutyCycle duty;
    duty.tx_fraction = std::min(1.0, static_cast<double>(c.tx_time_ns) / elapsed);
    duty.rx_fraction =
        std::min(1.0 - duty.tx_fraction, static_cast<double>(c.rx_time_ns) / elapsed);
    const EnergyEstimate e = estimate_energy(config_.radio, Battery{}, duty);
    c.charge_used_c = e.mean_current_a * elapsed * 1e-9;
  }
  return c;
}

}  // namespace ridanet::relay
