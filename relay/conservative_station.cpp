#include "relay/conservative_station.hpp"

#include <algorithm>
#include <utility>

#include "relay/mac_frame.hpp"

namespace ridanet::relay {
namespace {

TimeNs minus_one(TimeNs t) {
  return t == kNever ? kNever : t - 1;
}

Promise never_promise() {
  return {kNever, kNever, kNever};
}

// How far a promise may run ahead of the one published before it goes out unasked (measured:
// deploy/bench/exact_air.sh main; docs/station.md).
constexpr TimeNs kLeap_ns = 2'000'000;

// The liveliness horizon with every neighbour present: five join horizons (1 s, the DDS
// liveliness lease topics::kStationLease at time scale 1).
constexpr TimeNs kLivelinessHorizonSteps = 5;

Promise min_of(const Promise& a, const Promise& b) {
  return {std::min(a.any_ns, b.any_ns), std::min(a.uplink_ns, b.uplink_ns),
          std::min(a.downlink_ns, b.downlink_ns)};
}

TimeNs component(const Promise& p, int c) {
  return c == 0 ? p.any_ns : c == 1 ? p.uplink_ns : p.downlink_ns;
}

// The PSDU octets a reaction needs: a frame's length decides ACK or data, the destination
// address ends at octet 7.
constexpr std::size_t kRecentHeadOctets = 7;

Promise at_least(const Promise& p, const Promise& floor) {
  return {std::max(p.any_ns, floor.any_ns), std::max(p.uplink_ns, floor.uplink_ns),
          std::max(p.downlink_ns, floor.downlink_ns)};
}

constexpr TimeNs kAckAirtime_ns = phy::airtime_ns(mac::kAckMpduOctets);

TimeNs ack_end_of(const AckExpectation& a) {
  return a.start_ns + kAckAirtime_ns;
}

// The shape of a station whose awaited ACK is decoded: its bounds without the ACK wait.
PromiseShape acked_shape(const PromiseShape& s) {
  PromiseShape out = s;
  out.own = s.ack.own;
  out.in_flight = s.ack.in_flight;
  out.ack = AckExpectation{};
  return out;
}

// An ACK's sequence number from the PSDU's first octets (frame control 2, sequence 1).
int ack_sequence_of(std::span<const std::uint8_t> psdu) {
  if (psdu.size() != mac::kAckMpduOctets) return -1;
  const auto type = static_cast<unsigned>(psdu[0] & 0x7u);
  return type == static_cast<unsigned>(MacFrameType::ack) ? psdu[2] : -1;
}

}  // namespace

bool ConservativeStation::FrameMarks::silent_during(TimeNs from_ns, TimeNs to_ns,
                                                    const FrameMark* except) const {
  // Frames of one sender follow each other: the last one that starts before `to` is the only
  // one that can still be on the air at `from`.
  const std::size_t kept = std::min(count, kKept);
  const FrameMark* last = nullptr;
  for (std::size_t i = 0; i < kept; ++i) {
    const FrameMark& m = marks[(count - 1 - i) % kKept];
    if (&m == except) continue;
    if (m.start_ns < to_ns) {
      last = &m;
      break;
    }
  }
  if (!last) return count <= kKept;  // none before `to`, unless one is no longer kept
  return last->end_ns <= from_ns;
}

const ConservativeStation::FrameMark* ConservativeStation::FrameMarks::ack_at(
    TimeNs start_ns, std::uint8_t sequence) const {
  const std::size_t kept = std::min(count, kKept);
  for (std::size_t i = 0; i < kept; ++i) {
    const FrameMark& m = marks[i];
    if (m.start_ns == start_ns && m.ack_sequence == sequence) return &m;
  }
  return nullptr;
}

// Counts frames that start before what this station last promised (a broken promise: the
// neighbours may have decided without them).
class ConservativeStation::CheckingSink final : public StationSink {
 public:
  CheckingSink(ConservativeStation& self, StationSink& out) : self_(self), out_(out) {}
  void transmit(const AirFrame& sent) override {
    // A neighbour counted gone when this frame was decided does not hear it.
    AirFrame stamped;
    const AirFrame* out = &sent;
    for (const auto& [index, v] : self_.neighbours_) {
      if (sent.start_ns < v.deaf_from_ns || sent.start_ns > v.deaf_through_ns) continue;
      if (out == &sent) {
        stamped = sent;
        out = &stamped;
      }
      stamped.deaf_stations.push_back(index);
    }
    const AirFrame& frame = *out;
    ++self_.c_.frames_sent;
    if (self_.published_ && frame.start_ns < self_.published_->promise.any_ns) {
      if (self_.c_.promise_violations++ == 0) {
        self_.c_.first_violation_start_ns = frame.start_ns;
        self_.c_.first_violation_promise_ns = self_.published_->promise.any_ns;
      }
    }
    self_.record(frame);
    out_.transmit(frame);
  }
  void deliver(Direction d, std::span<const std::uint8_t> payload, TimeNs arrival_ns) override {
    out_.deliver(d, payload, arrival_ns);
  }
  void event(const StationEvent& e) override { out_.event(e); }

 private:
  ConservativeStation& self_;
  StationSink& out_;
};

ConservativeStation::ConservativeStation(StationConfig config, TimeNs start_ns, TimeNs end_ns,
                                         Submitter* submitter, TimeNs lease_ns)
    : config_(std::move(config)),
      engine_(config_, start_ns),
      end_ns_(end_ns),
      submitter_(submitter),
      decided_ns_(start_ns - 1),
      lease_ns_(lease_ns) {
  for (const Neighbour& n : config_.neighbours) {
    NeighbourView v;
    v.last.station = n.index;
    v.last.promise = {start_ns, start_ns, start_ns};
    neighbours_.emplace_back(n.index, v);
  }
  // In string order, each once: the sweeps of refresh() and every walk over the neighbours
  // read them in that order, and a vector is walked several times faster than a map.
  std::sort(neighbours_.begin(), neighbours_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  neighbours_.erase(std::unique(neighbours_.begin(), neighbours_.end(),
                                [](const auto& a, const auto& b) { return a.first == b.first; }),
                    neighbours_.end());
  for (auto& [index, v] : neighbours_) {
    if (static_cast<std::size_t>(index) >= by_index_.size())
      by_index_.resize(static_cast<std::size_t>(index) + 1, nullptr);
    by_index_[static_cast<std::size_t>(index)] = &v;
  }
}

// While a neighbour is gone this station decides, and promises, as if it were silent: what it
// decided, and what it promised not to answer before (an ACK, a forward), rest on that. So do
// the promises its neighbours derived for it, up to every liveliness horizon it published: a
// frame of the returned neighbour heard before that would be answered where they derived it
// would not (FlappingLivelinessBreaksNoPromise, tests/relay/test_conservative_station.cpp).
TimeNs ConservativeStation::void_horizon() const {
  return published_ ? std::max(decided_ns_, liveliness_floor_ns() - 1) : decided_ns_;
}

// Back after a void: what was decided and promised meanwhile assumed it silent, and stays so.
void ConservativeStation::end_void(NeighbourView& v) const {
  if (!v.voided) return;
  v.voided = false;
  v.silent_through_ns = std::max(v.silent_through_ns, void_horizon());
  // And what it decided meanwhile is not heard by it, up to the same horizon (the void cut
  // the link both ways).
  if (v.deaf_from_ns != kNever) v.deaf_through_ns = v.silent_through_ns;
}

void ConservativeStation::on_promise(PromiseMessage m) {
  NeighbourView* v = find(m.station);
  if (!v) return;
  end_void(*v);
  v->present = true;
  v->promised = true;
  const int k = m.station;
  v->last = std::move(m);
  index_inputs(*v, k);
  touch();
}

void ConservativeStation::on_frame(const AirFrame& frame) {
  if (frame.station == assumed_ack_.station && frame.start_ns == assumed_ack_.start_ns &&
      ack_sequence_of(frame.psdu) >= 0)
    return;  // its engine has it already (assume_ack)
  if (std::find(frame.deaf_stations.begin(), frame.deaf_stations.end(), config_.index) !=
      frame.deaf_stations.end()) {
    // Its sender counted this station gone when it decided the frame: in the run's history
    // this station was not there to hear it (nor to answer: its ACK would be in the void
    // there). What its neighbours may do because of it still follows from the frame.
    ++c_.frames_deaf;
    record(frame);
    touch();
    return;
  }
  if (const NeighbourView* n = find(frame.station)) {
    const NeighbourView& v = *n;
    const TimeNs silent = v.voided ? void_horizon() : v.silent_through_ns;
    if (frame.start_ns <= silent) {
      ++c_.frames_in_void;
      // Not heard here, but a neighbour that did not count the sender gone hears it and may
      // answer it (an ACK, a forward): what it may do still follows from the frame.
      record(frame);
      touch();
      return;
    }
  }
  engine_.on_frame_heard(frame);
  record(frame);
  touch();
}

void ConservativeStation::record(const AirFrame& frame) {
  const FrameMark mark{frame.start_ns, frame.end_ns(), frame.tx_power_dbm, frame.channel,
                       ack_sequence_of(frame.psdu)};
  if (frame.station == config_.index) {
    self_frames_.add(mark);
  } else if (NeighbourView* v = find(frame.station)) {
    v->frames.add(mark);
  }
  RecentFrame r;
  r.station = frame.station;
  r.end_ns = frame.end_ns();
  r.head.assign(frame.psdu.begin(),
                frame.psdu.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(
                                         frame.psdu.size(), kRecentHeadOctets)));
  // Kept in order of their ends (frames of different senders may come out of it), so that a
  // walk over the frames ending after some decision starts at the first of them.
  if (recent_.empty() || recent_.back().end_ns <= r.end_ns) {
    recent_.push_back(std::move(r));
    return;
  }
  const auto at = std::upper_bound(recent_.begin(), recent_.end(), r.end_ns,
                                   [](TimeNs t, const RecentFrame& f) { return t < f.end_ns; });
  recent_.insert(at, std::move(r));
}

std::deque<ConservativeStation::RecentFrame>::const_iterator ConservativeStation::ending_after(
    TimeNs t) const {
  return std::upper_bound(recent_.begin(), recent_.end(), t,
                          [](TimeNs x, const RecentFrame& f) { return x < f.end_ns; });
}

// The engine hears of it too (routes around a lost neighbour, back to a returned one). The
// MAC restart that may follow is placed where it keeps the promise already published: at the
// earliest a CCA and a turnaround before it.
void ConservativeStation::set_present(int neighbour, bool present, TimeNs now_ns) {
  NeighbourView* found = find(neighbour);
  if (!found) return;
  NeighbourView& v = *found;
  const bool was = v.present;
  touch();
  if (present) end_void(v);
  v.present = present;
  // The engine's view is kept apart: a restarted neighbour's first promise may come before
  // its liveliness does (Fast DDS), and only the latter brings its routes back.
  // Before the first step only a neighbour marked absent at the start can come alive here.
  if (v.engine_alive != present && (started_ || present)) {
    if (!present) {
      // Dead from its last promise on; the route table hears of it a lease later.
      const TimeNs last = v.last.promise.any_ns == kNever ? decided_ns_ + 1 : v.last.promise.any_ns;
      deaths_.push_back({std::max(std::max(last, decided_ns_ + 1) + lease_ns_,
                                  liveliness_floor_ns() - kSubmitLookahead_ns),
                         neighbour});
    } else {
      std::erase_if(deaths_, [&](const PendingLiveliness& d) { return d.neighbour == neighbour; });
      TimeNs at = std::max(now_ns, decided_ns_ + 1);
      at = std::max(at, liveliness_floor_ns() - kSubmitLookahead_ns);
      engine_.set_neighbour_alive(neighbour, true, at);
    }
    v.engine_alive = present;
  }
  if (present || !was) return;
  assume_ack(neighbour);
  // Its promise is void: decisions beyond it go ahead from the next step on, and the frames
  // they lead to are not heard by it (end_void closes the window).
  v.deaf_from_ns = v.last.promise.any_ns;
  v.deaf_through_ns = kNever;
  if (v.last.promise.any_ns != kNever && v.last.promise.any_ns <= end_ns_) {
    c_.voids.push_back({neighbour, v.last.promise.any_ns - 1, v.last.promise.any_ns - 1});
    open_voids_.push_back(c_.voids.size() - 1);
  }
  v.promised = false;
  v.voided = true;
  // Should it come back (a restarted station), it counts from its first promise on.
  v.last.promise = {decided_ns_ + 1, decided_ns_ + 1, decided_ns_ + 1};
  v.last.need_ns = kNever;
  v.last.need_from = -1;
  v.last.derived = false;
  v.last.inputs.clear();
  index_inputs(v, neighbour);
}

// Its neighbours may have vouched for the ACK (ack_vouched) only if the ACK was sent; if it was,
// it is on its way here, and deciding without it would make this station retry where they
// derived it would not. Heard as sent instead, it leads to no frame sooner than either
// derivation allows: with the void, what its sender did is not known here anyway (the run's
// void window says so), and the earlier retry is what must not happen.
void ConservativeStation::assume_ack(int neighbour) {
  if (!published_ || !published_->derived) return;
  const AckExpectation& a = published_->shape.ack;
  if (a.from != neighbour || a.start_ns <= decided_ns_) return;  // decided: it was heard or not
  const FrameMarks* marks = marks_of(neighbour);
  if (marks && marks->ack_at(a.start_ns, a.sequence)) return;  // heard already
  AirFrame ack;
  ack.station = neighbour;
  ack.start_ns = a.start_ns;
  ack.psdu = encode_mac_frame(make_ack_frame(a.sequence));
  ack.airtime_ns = phy::airtime_ns(ack.psdu.size());
  ack.tx_power_dbm = a.min_tx_power_dbm;
  ack.channel = a.channel;
  engine_.on_frame_heard(ack);
  record(ack);
  assumed_ack_ = {neighbour, a.start_ns};
  ++c_.acks_assumed;
  touch();
}

void ConservativeStation::set_absent_at_start(int neighbour, TimeNs now_ns) {
  NeighbourView* v = find(neighbour);
  if (started_ || !v || v->present || !v->engine_alive) return;
  v->engine_alive = false;
  engine_.set_neighbour_alive(neighbour, false, now_ns);
  touch();
}

// Its own shape: the engine's, with a death to come and the join cap in its own bounds (no
// input can move them).
PromiseShape ConservativeStation::own_shape() const {
  TimeNs sub_up = kNever;
  TimeNs sub_down = kNever;
  if (submitter_) {
    const TimeNs t = submitter_->earliest_submit_ns();
    (submitter_->direction() == Direction::uplink ? sub_up : sub_down) = t;
  }
  PromiseShape shape =
      engine_.promise_shape(sub_up, sub_down, submitter_ ? submitter_->min_payload_octets() : 0);
  for (const PendingLiveliness& d : deaths_) {
    const TimeNs t = saturating_add(d.at_ns, kSubmitLookahead_ns);
    shape.own = min_of(shape.own, {t, t, t});
    shape.ack.own = min_of(shape.ack.own, {t, t, t});
  }
  // A neighbour absent: no further than the join horizon allows (relay/promise.hpp). Nor can
  // a neighbour vouch for its ACK then: its message would not list every station it hears.
  if (!all_present()) {
    const TimeNs from = std::max<TimeNs>(0, decided_ns_ + 1);
    const TimeNs cap = (from / kJoinHorizon_ns + 2) * kJoinHorizon_ns;
    shape.own = min_of(shape.own, {cap, cap, cap});
    shape.ack = AckExpectation{};
  }
  // Nor when its engine does not hear that ACK: the sender's frames then are in a void.
  if (shape.ack.from >= 0) {
    const NeighbourView* hop = find(shape.ack.from);
    if (!hop || hop->voided || hop->silent_through_ns >= shape.ack.start_ns)
      shape.ack = AckExpectation{};
  }
  return shape;
}

ConservativeStation::NeighbourView* ConservativeStation::find(int station) {
  return const_cast<NeighbourView*>(std::as_const(*this).find(station));
}

const ConservativeStation::NeighbourView* ConservativeStation::find(int station) const {
  if (station < 0 || static_cast<std::size_t>(station) >= by_index_.size()) return nullptr;
  return by_index_[static_cast<std::size_t>(station)];
}

const ConservativeStation::NeighbourView* ConservativeStation::known(int station) const {
  const NeighbourView* v = find(station);
  return v && v->present ? v : nullptr;
}

bool ConservativeStation::all_present() const {
  return std::all_of(neighbours_.begin(), neighbours_.end(),
                     [](const auto& kv) { return kv.second.present; });
}

// Neighbour k's promise as its message and our fresher knowledge allow. Every term is a lower
// bound on the start of a frame k has not published yet: its own bounds as it published them
// (pending events then; what they lead to comes later still), each input's frames to come
// (the later of its view and ours: both are promises that input made), and the frames it may
// not have handled when it wrote (those ending after what it had decided, which we hold
// because per-sender order hands us every frame before the promise that follows it). The
// published promise is a bound too, so the larger of the two holds.
std::pair<Promise, Promise> ConservativeStation::derive(const NeighbourView& v, int k) const {
  const PromiseMessage& m = v.last;
  if (!m.derived) return {m.promise, m.promise};
  const int me = config_.index;
  static const PromiseShape kAnyHop;
  PromiseInputs in = v.fixed;
  for (const InputTerm& t : v.terms) {
    TimeNs a = t.any_ns;
    TimeNs d = t.data_ns;
    if (!t.view) {
      a = std::max(a, self_view_.any_ns);
      d = std::max(d, data_to(self_shape_, self_view_, self_others_, me, k));
    } else if (const NeighbourView& n = *t.view; n.present) {
      a = std::max(a, n.view.any_ns);
      d = std::max(
          d, data_to(n.last.derived ? n.last.shape : kAnyHop, n.view, n.others, t.station, k));
    }
    in.any_in_ns = std::min(in.any_in_ns, a);
    TimeNs& dir = t.station < k ? in.uplink_in_ns : in.downlink_in_ns;
    dir = std::min(dir, d);
  }
  auto [p, o] = bounds_of(m, m.shape, in, k);
  v.ack_vouched = false;
  if (m.shape.ack.from >= 0) {
    // With the ACK decoded (and only then) its bounds are those of the shape after it; both
    // are valid then, so the later holds. The test reads the derived views of k's neighbours,
    // which the fixpoint lowers step by step: it is monotone in them, and every cycle through
    // it still adds a lookahead (docs/station.md), so the fixpoint stays unique.
    const auto [pa, oa] = bounds_of(m, acked_shape(m.shape), in, k);
    if (ack_vouched(m, k, pa.any_ns)) {
      p = at_least(p, pa);
      o = at_least(o, oa);
      v.ack_vouched = true;
    }
  }
  return {at_least(p, m.promise), at_least(o, m.promise)};
}

std::pair<Promise, Promise> ConservativeStation::bounds_of(const PromiseMessage& m,
                                                           const PromiseShape& shape,
                                                           const PromiseInputs& in, int k) const {
  const Promise cap{m.horizon_ns, m.horizon_ns, m.horizon_ns};
  const Promise bare = promise_of(shape, in);
  Promise p = min_of(bare, cap);
  Promise o = min_of(others_of(shape, in, bare), cap);
  for (auto f = ending_after(m.decided_ns); f != recent_.end(); ++f)
    if (f->station != k) {
      const Promise r = reaction_to(shape, f->end_ns, f->head);
      if (r.any_ns == kNever) continue;  // no reaction (others_of_reaction keeps "never")
      p = min_of(p, r);
      o = min_of(o, others_of_reaction(shape, r));
    }
  return {p, o};
}

const ConservativeStation::FrameMarks* ConservativeStation::marks_of(int station) const {
  if (station == config_.index) return &self_frames_;
  const NeighbourView* v = find(station);
  return v ? &v->frames : nullptr;
}

bool ConservativeStation::ack_vouched(const PromiseMessage& m, int k, TimeNs acked_any_ns) const {
  const AckExpectation& a = m.shape.ack;
  const TimeNs end = ack_end_of(a);
  // k itself: nothing of its own on the air then (its half duplex), before or after.
  if (acked_any_ns < end) return false;
  const FrameMarks* own = marks_of(k);
  if (!own || !own->silent_during(a.start_ns, end, nullptr)) return false;
  // The ACK, as sent: strong enough, on its channel, at the time the data frame fixed.
  const FrameMarks* hop = marks_of(a.from);
  if (!hop) return false;
  const FrameMark* ack = hop->ack_at(a.start_ns, a.sequence);
  if (!ack || ack->channel != a.channel || ack->tx_power_dbm < a.min_tx_power_dbm) return false;
  // Every neighbour of k (the ACK's sender among them) off the air through it: its frames held
  // here end before it, and its derived promise lies beyond it.
  for (const InputPromise& e : m.inputs) {
    if (e.station == k) continue;
    const FrameMarks* marks = marks_of(e.station);
    if (!marks || !marks->silent_during(a.start_ns, end, e.station == a.from ? ack : nullptr))
      return false;
    if (e.station == config_.index) {
      if (self_view_.any_ns < end) return false;
    } else {
      const NeighbourView* n = known(e.station);
      if (!n || n->view.any_ns < end) return false;
    }
  }
  return true;
}

bool ConservativeStation::all_can_vouch(const PromiseMessage& m) const {
  for (const auto& [index, v] : neighbours_) {
    if (!v.present) continue;
    if (!v.last.derived) return false;
    for (const InputPromise& e : m.inputs) {
      if (e.station == index) continue;
      if (std::none_of(v.last.inputs.begin(), v.last.inputs.end(),
                       [&](const InputPromise& h) { return h.station == e.station; }))
        return false;
    }
  }
  return true;
}

PromiseShape ConservativeStation::reacting_shape(const PromiseMessage& m) const {
  const AckExpectation& a = m.shape.ack;
  if (!m.derived || a.from < 0) return m.shape;
  bool vouched = false;
  if (m.station == config_.index) {
    // Asked on every step (unhandled_reaction_end) and for every message judged: computed once
    // for what it rests on (the message, the views, the frames held: all move generation_ or
    // refresh the views).
    const SelfVouchKey key{&m, generation_, refreshes_};
    if (!(self_vouch_key_ == key)) {
      self_vouched_ =
          all_can_vouch(m) &&
          ack_vouched(m, m.station,
                      bounds_of(m, acked_shape(m.shape), self_inputs(), m.station).first.any_ns);
      self_vouch_key_ = key;
    }
    vouched = self_vouched_;
  } else if (const NeighbourView* v = known(m.station)) {
    vouched = v->ack_vouched;
  }
  return vouched ? acked_shape(m.shape) : m.shape;
}

// A message's inputs as derive() reads them, worked out once when it arrives: the inputs this
// station never has a view of (not its neighbours, and k itself) fold into one constant; the
// others point at the view to compare with (nullptr: its own).
void ConservativeStation::index_inputs(NeighbourView& v, int k) {
  v.fixed = PromiseInputs{kNever, kNever, kNever, kNever, kNever};
  v.terms.clear();
  if (!v.last.derived) return;
  for (const InputPromise& e : v.last.inputs) {
    const NeighbourView* n = e.station == k ? nullptr : find(e.station);
    if (e.station == config_.index || n) {
      v.terms.push_back({e.station, n, e.any_ns, e.data_ns});
      continue;
    }
    v.fixed.any_in_ns = std::min(v.fixed.any_in_ns, e.any_ns);
    TimeNs& dir = e.station < k ? v.fixed.uplink_in_ns : v.fixed.downlink_in_ns;
    dir = std::min(dir, e.data_ns);
  }
}

// Data frames station `from` (itself or a present neighbour) may still send to station `to`,
// as its derived views say: to its next hop its promise, to another station its `others`.
TimeNs ConservativeStation::data_from(int from, int to) const {
  if (from == config_.index) return data_to(self_shape_, self_view_, self_others_, from, to);
  const NeighbourView* n = known(from);
  if (!n) return 0;
  static const PromiseShape kAnyHop;
  return data_to(n->last.derived ? n->last.shape : kAnyHop, n->view, n->others, from, to);
}

// What a neighbour that knows its inputs as it does would derive from message m of its own.
// With the ACK it awaits vouched for, as each neighbour can (all_can_vouch) and as it can
// itself with its own views.
Promise ConservativeStation::conveyed(const PromiseMessage& m) const {
  if (!m.derived) return m.promise;
  const PromiseInputs in = self_inputs();
  Promise p = bounds_of(m, m.shape, in, config_.index).first;
  if (m.shape.ack.from >= 0 && all_can_vouch(m)) {
    const Promise pa = bounds_of(m, acked_shape(m.shape), in, config_.index).first;
    if (ack_vouched(m, config_.index, pa.any_ns)) p = at_least(p, pa);
  }
  return at_least(p, m.promise);
}

// Where it derives nothing beyond: a liveliness change reaches its engine no sooner (the
// MAC restart it may cause then starts a CCA and a turnaround later), so what a neighbour
// derived from its messages stays true whenever one comes. On the join horizon's grid, two
// ahead of what it has decided: an idle station says it again once a horizon at most.
TimeNs ConservativeStation::horizon_ns() const {
  if (end_ns_ != kNever && decided_ns_ >= end_ns_) return kNever;
  const TimeNs from = std::max<TimeNs>(0, decided_ns_ + 1);
  // With every neighbour present only a death can come, and it reaches the engine a lease
  // after the last promise anyway: a liveliness lease ahead costs it nothing. With one absent a
  // return can come too, and it should not wait that long.
  const bool all_alive = std::all_of(neighbours_.begin(), neighbours_.end(), [](const auto& kv) {
    return kv.second.present && kv.second.engine_alive;
  });
  const TimeNs steps = all_alive ? kLivelinessHorizonSteps : 2;
  return (from / kJoinHorizon_ns + steps) * kJoinHorizon_ns;
}

// The latest start of a frame of its own a neighbour may have derived from what it published:
// its promise or its horizon.
TimeNs ConservativeStation::liveliness_floor_ns() const {
  if (!published_) return decided_ns_ + 1;
  const TimeNs t = std::max(published_->promise.any_ns, max_horizon_published_);
  return t == kNever ? decided_ns_ + 1 : t;
}

PromiseInputs ConservativeStation::self_inputs() const {
  PromiseInputs in{kNever, kNever, kNever, kNever, kNever};
  const int me = config_.index;
  for (const auto& [index, v] : neighbours_) {
    if (!v.present) continue;
    in.any_in_ns = std::min(in.any_in_ns, v.view.any_ns);
    if (index < me) in.uplink_in_ns = std::min(in.uplink_in_ns, data_from(index, me));
    if (index > me) in.downlink_in_ns = std::min(in.downlink_in_ns, data_from(index, me));
  }
  return in;
}

// The derived promises of every present neighbour and its own: the greatest fixpoint of
// "each promise is what its message allows given the others", reached from "never" downwards
// (Bellman-Ford: every cycle adds a positive lookahead, so it settles within one pass per
// station). Every term is a valid bound whatever the others' values are, and the true earliest
// frames satisfy the same inequalities, so the fixpoint lies below them (docs/station.md).
void ConservativeStation::refresh() {
  if (!dirty_) return;
  dirty_ = false;
  ++refreshes_;
  settled_valid_ = false;  // the views change below
  const Promise never = never_promise();
  const PromiseShape shape = own_shape();
  self_shape_ = shape;
  for (auto& [index, v] : neighbours_)
    v.view = v.others = v.present && v.last.derived ? never : v.last.promise;
  self_view_ = self_others_ = never;
  std::size_t rounds = 0;
  const std::size_t limit = neighbours_.size() + 3;
  // Sweeps in string order, up and down in turn: uplink bounds flow from lower indices,
  // downlink ones from higher, so a pair of sweeps carries both along the whole string.
  // neighbours_ is in string order already: itself goes in at its place.
  std::vector<std::pair<int, NeighbourView*>>& order = order_;
  order.clear();
  const int me = config_.index;
  for (auto& [index, v] : neighbours_) {
    if (index > me && (order.empty() || order.back().first < me)) order.emplace_back(me, nullptr);
    if (v.present && v.last.derived) order.emplace_back(index, &v);
  }
  if (order.empty() || order.back().first < me) order.emplace_back(me, nullptr);
  auto update = [&](const std::pair<int, NeighbourView*>& node) {
    if (!node.second) {
      const PromiseInputs in = self_inputs();
      Promise self = finished_ ? never : promise_of(shape, in);
      Promise others = finished_ ? never : others_of(shape, in, self);
      if (published_) {
        self = at_least(self, published_->promise);
        others = at_least(others, published_->promise);
      }
      if (self == self_view_ && others == self_others_) return false;
      self_view_ = self;
      self_others_ = others;
      return true;
    }
    const auto [p, o] = derive(*node.second, node.first);
    if (p == node.second->view && o == node.second->others) return false;
    node.second->view = p;
    node.second->others = o;
    return true;
  };
  for (bool changed = true; changed; ++rounds) {
    changed = false;
    if (rounds > limit) {
      // Cannot happen with positive lookaheads; should it, the published promises are bounds.
      for (auto& [index, v] : neighbours_) v.view = v.others = v.last.promise;
      self_view_ = self_others_ = published_ ? published_->promise : engine_.promise(self_inputs());
      break;
    }
    if (rounds % 2 == 0) {
      for (const auto& node : order) changed = update(node) || changed;
    } else {
      for (auto it = order.rbegin(); it != order.rend(); ++it) changed = update(*it) || changed;
    }
  }
}

TimeNs ConservativeStation::settled_ns() const {
  if (settled_valid_) return settled_cache_;
  TimeNs p = kNever;
  for (const auto& [index, v] : neighbours_)
    if (v.present) p = std::min(p, v.view.any_ns);
  settled_cache_ = minus_one(p);
  settled_valid_ = true;
  return settled_cache_;
}

// Which term binds each component of each derived promise (after refresh). The promise is
// min-plus in its inputs, so each input alone gives its contribution; a component no fresh
// view binds (its own bounds, a reaction, an input only it knows, its published promise, or a
// tie with one of those) is its own message's.
void ConservativeStation::find_causes(int node) {
  const int me = config_.index;
  auto attribute = [&](PromiseShape bare, const std::vector<InputPromise>& inputs, int k,
                       const Promise& value, std::array<Cause, 3>& cause) {
    cause.fill(Cause{k, -1});
    bare.own = never_promise();
    for (const InputPromise& e : inputs) {
      const bool mine = e.station == me;
      const NeighbourView* n = find(e.station);
      const bool known = mine || (n && n->present && e.station != k);
      if (!known) continue;
      const Promise& fresh = mine ? self_view_ : n->view;
      const int data_comp = e.station < k ? 1 : 2;
      for (int part = 0; part < 2; ++part) {
        const TimeNs listed = part == 0 ? e.any_ns : e.data_ns;
        const TimeNs f = part == 0 ? fresh.any_ns : data_from(e.station, k);
        if (f <= listed) continue;  // its own message's term
        PromiseInputs in{kNever, kNever, kNever, kNever, kNever};
        if (part == 0)
          in.any_in_ns = f;
        else
          (e.station < k ? in.uplink_in_ns : in.downlink_in_ns) = f;
        const Promise p = promise_of(bare, in);
        for (int comp = 0; comp < 3; ++comp)
          if (cause[static_cast<std::size_t>(comp)].component < 0 &&
              component(p, comp) == component(value, comp))
            cause[static_cast<std::size_t>(comp)] = Cause{e.station, part == 0 ? 0 : data_comp};
      }
    }
  };
  // The terms its own message holds (its bounds, reactions, inputs we know no better, its
  // published promise): where they reach the value, that station is the one to ask.
  auto message_terms = [&](const PromiseMessage& m, int k) {
    PromiseInputs in{kNever, kNever, kNever, kNever, kNever};
    for (const InputPromise& e : m.inputs) {
      const bool mine = e.station == me;
      const NeighbourView* n = find(e.station);
      const bool known = mine || (n && n->present && e.station != k);
      const Promise fresh = known ? (mine ? self_view_ : n->view) : Promise{-1, -1, -1};
      if (fresh.any_ns <= e.any_ns) in.any_in_ns = std::min(in.any_in_ns, e.any_ns);
      TimeNs& d = e.station < k ? in.uplink_in_ns : in.downlink_in_ns;
      if ((known ? data_from(e.station, k) : TimeNs{-1}) <= e.data_ns) d = std::min(d, e.data_ns);
    }
    Promise p = min_of(promise_of(m.shape, in), {m.horizon_ns, m.horizon_ns, m.horizon_ns});
    for (auto f = ending_after(m.decided_ns); f != recent_.end(); ++f)
      if (f->station != k) p = min_of(p, reaction_to(m.shape, f->end_ns, f->head));
    return at_least(p, m.promise);
  };
  auto assign = [&](const Promise& held, const std::array<Cause, 3>& fresh_cause,
                    const Promise& value, std::array<Cause, 3>& cause) {
    for (std::size_t comp = 0; comp < 3; ++comp)
      if (component(held, static_cast<int>(comp)) > component(value, static_cast<int>(comp)))
        cause[comp] = fresh_cause[comp];
  };
  if (node != me) {
    NeighbourView* found = find(node);
    if (!found) return;
    NeighbourView& v = *found;
    v.cause.fill(Cause{node, -1});
    if (!v.present || !v.last.derived) return;
    std::array<Cause, 3> c;
    attribute(v.last.shape, v.last.inputs, node, v.view, c);
    assign(message_terms(v.last, node), c, v.view, v.cause);
    return;
  }
  // Its own promise: its inputs are its views (its message lists none of its own).
  self_cause_.fill(Cause{me, -1});
  std::vector<InputPromise> views;
  for (const auto& [index, v] : neighbours_)
    if (v.present) views.push_back({index, TimeNs{-1}, TimeNs{-1}});
  const PromiseShape shape = own_shape();
  const Promise held = at_least(shape.own, published_ ? published_->promise : Promise{-1, -1, -1});
  std::array<Cause, 3> c;
  attribute(shape, views, me, self_view_, c);
  assign(held, c, self_view_, self_cause_);
}

// Follows the binding terms to the station whose own message holds them: that one can raise
// them by saying more (or, held back itself, asks further).
int ConservativeStation::root_of(Cause c) {
  const int me = config_.index;
  for (std::size_t hops = 0; hops <= neighbours_.size() + 1; ++hops) {
    if (c.component < 0) return c.station;
    find_causes(c.station);  // only the stations the trace passes
    const std::array<Cause, 3>* next = nullptr;
    if (c.station == me) {
      next = &self_cause_;
    } else if (NeighbourView* n = find(c.station)) {
      next = &n->cause;
    }
    if (!next) return c.station;
    const Cause n = (*next)[static_cast<std::size_t>(c.component)];
    if (n.component < 0) return n.station;
    c = n;
  }
  return -1;  // a cycle of fresh views: ask everyone
}

// Every event waits for settlement, not only the air decisions: an event that depends on
// nothing heard (end of its own frame, a serial line, a MAC kick) still draws from the
// station's RNG or changes state that a reception then sees, so running it ahead of a frame
// not handed in yet would change the order of things against the instant air.
void ConservativeStation::step(TimeNs pace_ns, TimeNs ask_ns, StationSink& out) {
  started_ = true;
  if (finished_) {
    overdue_ns_ = kNever;
    return;
  }
  CheckingSink sink(*this, out);
  const TimeNs limit_now = std::min(pace_ns, end_ns_);
  TimeNs limit = 0;
  TimeNs due = kNever;
  TimeNs death_at = kNever;
  auto decided_now = [&] {
    death_at = kNever;
    for (const PendingLiveliness& d : deaths_) death_at = std::min(death_at, d.at_ns);
    const TimeNs was = decided_ns_;
    decided_ns_ = std::max(decided_ns_, std::min({limit, minus_one(due), minus_one(death_at),
                                                  minus_one(engine_.next_event_ns())}));
    if (decided_ns_ != was) {
      ++generation_;  // its horizon, and with a neighbour absent its cap, follow it
      if (!all_present()) touch();
    }
  };
  for (;;) {
    refresh();
    limit = std::min(settled_ns(), limit_now);
    // A death due: the route table hears of it once everything before it is decided (its
    // MAC restart starts a CCA later at the soonest; own_shape counts it).
    death_at = kNever;
    auto first = deaths_.end();
    for (auto it = deaths_.begin(); it != deaths_.end(); ++it)
      if (it->at_ns < death_at) {
        death_at = it->at_ns;
        first = it;
      }
    due = submitter_ ? submitter_->earliest_submit_ns() : kNever;
    // A submission at t comes before the engine's own events at t (as in the virtual air).
    const TimeNs upto = std::min({limit, minus_one(due), minus_one(death_at)});
    if (upto >= engine_.next_event_ns()) touch();  // its state moves: so may its promise
    engine_.advance(upto, upto, sink);
    if (death_at <= limit && death_at <= due && engine_.next_event_ns() >= death_at) {
      engine_.set_neighbour_alive(first->neighbour, false, death_at);
      touch();
      deaths_.erase(first);
      continue;
    }
    if (due <= limit && engine_.next_event_ns() >= due) {
      submitter_->submit_due(due, engine_);
      touch();
      continue;
    }
    decided_now();
    // What it decided may raise its own promise, and with it its neighbours' derived ones
    // (theirs rest on it): go on while that lets it decide more.
    refresh();
    if (std::min(settled_ns(), limit_now) > limit) continue;
    break;
  }
  decided_now();
  for (std::size_t k : open_voids_) c_.voids[k].to_ns = std::max(c_.voids[k].to_ns, decided_ns_);
  open_voids_.clear();
  // Prune the frames every present neighbour has handled, and that it has said it handled.
  TimeNs handled = published_ && published_->derived ? published_->decided_ns : TimeNs{-1};
  for (const auto& [index, v] : neighbours_)
    if (v.present) handled = std::min(handled, v.last.derived ? v.last.decided_ns : TimeNs{-1});
  while (!recent_.empty() && recent_.front().end_ns <= handled) recent_.pop_front();
  // Its own wait: the earliest event the promises do not allow yet, or the run's end.
  const TimeNs need_was = own_need_ns_;
  const bool finishing_was = finishing_;
  own_need_ns_ = kNever;
  // Only once the pace has reached it: a station waiting for the wall clock asks nobody for
  // anything, so a paced string that keeps up exchanges promises only where a decision is due.
  // A frame it holds that its published message leaves it a reaction to counts as a decision
  // to come even where its engine has no event for it (a frame it does not receive): it will
  // say once it has decided past it, so a neighbour waiting on that reaction need not ask
  // (awaits_handling), and it asks for what it needs to get there.
  const TimeNs next =
      std::min({engine_.next_decision_ns(), due, death_at, unhandled_reaction_end()});
  const TimeNs settled = settled_ns();
  const TimeNs ask = std::min(pace_ns, ask_ns);
  const bool waits = next != kNever && next <= end_ns_ && next > settled;
  // The run's end counts as a decision too once nothing else is left before it.
  const bool ends = end_ns_ != kNever && settled < end_ns_ && next > end_ns_;
  overdue_ns_ = waits && next <= pace_ns ? next : ends && end_ns_ <= pace_ns ? end_ns_ : kNever;
  if (waits && next <= ask) own_need_ns_ = next;
  finishing_ = false;
  if (own_need_ns_ == kNever && ends && end_ns_ <= ask) {
    own_need_ns_ = end_ns_;
    finishing_ = true;
  }
  if (own_need_ns_ != need_was || finishing_ != finishing_was) ++generation_;
  if (end_ns_ != kNever && limit >= end_ns_ && engine_.next_event_ns() > end_ns_ && due > end_ns_ &&
      death_at > end_ns_) {
    finished_ = true;
    touch();
    refresh();
  }
}

PromiseMessage ConservativeStation::current_message() const {
  PromiseMessage m;
  m.station = config_.index;
  m.promise = self_view_;
  m.derived = !finished_;
  m.shape = own_shape();
  m.decided_ns = decided_ns_;
  m.horizon_ns = horizon_ns();
  for (const auto& [index, v] : neighbours_)
    if (v.present) m.inputs.push_back({index, v.view.any_ns, data_from(index, config_.index)});
  return m;
}

// Its own wait, named after the station whose message binds it, and the waits of neighbours
// that name it and that it cannot answer with what it could publish now (a promise it can
// raise only when its inputs promise more): the demand travels on unchanged, to the station
// whose own message binds it. Unchanged, not less a lookahead a hop: needs that shrink on every
// round trip between two stations would run down to nothing.
void ConservativeStation::need_of(PromiseMessage& m) {
  m.need_ns = kNever;
  m.need_from = -1;
  if (finished_) return;
  const int me = config_.index;
  // The neighbour whose derived promise is lowest holds its settlement back.
  int who = -1;
  TimeNs lowest = kNever;
  for (const auto& [index, v] : neighbours_)
    if (v.present && v.view.any_ns < lowest) {
      lowest = v.view.any_ns;
      who = index;
    }
  // Which station a need names is worked out only when there is one, and only along the
  // trace (find_causes is costly).
  auto root = [&](Cause c) { return root_of(c); };
  auto settlement_root = [&] { return who >= 0 ? root(Cause{who, 0}) : -1; };
  // Waiting only to finish it asks nobody: whatever binds it rises by leaps, which go out
  // unasked (take_message), the last of them to "never" when each neighbour finishes.
  if (own_need_ns_ != kNever && !finishing_ && who >= 0 && lowest <= own_need_ns_) {
    m.need_ns = own_need_ns_;
    m.need_from = settlement_root();
  }
  // What its neighbours can derive from the message it would send now (its horizon and the
  // frames it has not handled included).
  const Promise conv = conveyed(m);
  for (const auto& [index, v] : neighbours_) {
    if (!v.present || v.last.need_ns == kNever) continue;
    if (v.last.need_from != me && v.last.need_from != -1) continue;
    const TimeNs need = v.last.need_ns;
    if (need >= m.need_ns) continue;
    // Only a wait it cannot answer with what it could publish now: that one it just sends.
    const int data_comp = me < index ? 1 : 2;
    const int comp = conv.any_ns <= need ? 0 : data_comp;
    if (component(conv, comp) > need) continue;
    m.need_ns = need;
    // Bound by its own promise: the station that binds that; by its horizon or a frame it has
    // not handled: what holds its own decisions back.
    m.need_from = component(self_view_, comp) <= need ? root(Cause{me, comp}) : settlement_root();
  }
}

// A change of its message that may let a waiting neighbour decide `need`: a part of its
// promise or own bounds it used that was not beyond the need and rose, an awaited ACK no
// longer awaited, a frame that ended after what it had decided and is handled now, an input's
// promise that was not beyond the need and rose.
bool ConservativeStation::relevant_change(const PromiseMessage& cur, int waiter,
                                          TimeNs need) const {
  const PromiseMessage& pub = *published_;
  const int me = config_.index;
  const int data_comp = me < waiter ? 1 : 2;
  for (int comp : {0, data_comp}) {
    if (component(pub.promise, comp) <= need &&
        component(cur.promise, comp) > component(pub.promise, comp))
      return true;
  }
  if (!pub.derived) return cur.promise != pub.promise;
  for (int comp = 0; comp < 3; ++comp)
    if (component(pub.shape.own, comp) <= need &&
        component(cur.shape.own, comp) > component(pub.shape.own, comp))
      return true;
  if (pub.shape.in_flight && !cur.shape.in_flight) return true;
  if (pub.horizon_ns <= need && cur.horizon_ns > pub.horizon_ns) return true;
  if (cur.decided_ns > pub.decided_ns) {
    for (auto f = ending_after(pub.decided_ns); f != recent_.end() && f->end_ns <= cur.decided_ns;
         ++f) {
      if (f->station == me) continue;
      if (reaction_to(pub.shape, f->end_ns, f->head).any_ns <= need) return true;
    }
  }
  for (const InputPromise& e : pub.inputs) {
    if (std::min(e.any_ns, e.data_ns) > need) continue;
    auto it = std::find_if(cur.inputs.begin(), cur.inputs.end(),
                           [&](const InputPromise& c) { return c.station == e.station; });
    if (it == cur.inputs.end() || it->any_ns > e.any_ns || it->data_ns > e.data_ns) return true;
  }
  return false;
}

TimeNs ConservativeStation::unhandled_reaction_end() const {
  if (!published_ || !published_->derived) return kNever;
  // The first in order of ends is the earliest.
  auto f = ending_after(decided_ns_);
  if (f == recent_.end()) return kNever;
  const PromiseShape shape = reacting_shape(*published_);
  for (; f != recent_.end(); ++f)
    if (f->station != config_.index && reaction_to(shape, f->end_ns, f->head).any_ns != kNever)
      return f->end_ns;
  return kNever;
}

bool ConservativeStation::handled_reaction() const {
  // Nothing decided since the last message: no frame can have been handled in between.
  if (!published_ || !published_->derived || finished_ || decided_ns_ <= published_->decided_ns)
    return false;
  auto f = ending_after(published_->decided_ns);
  if (f == recent_.end() || f->end_ns > decided_ns_) return false;
  const PromiseShape shape = reacting_shape(*published_);
  for (; f != recent_.end() && f->end_ns <= decided_ns_; ++f)
    if (f->station != config_.index && reaction_to(shape, f->end_ns, f->head).any_ns != kNever)
      return true;
  return false;
}

// r's derived promise is not beyond the need while a frame it holds (its sender is among r's
// inputs, so r is handed it) may bring a reaction: r says so once it has decided past that
// frame (handled_reaction), by a message or by the frame it reacts with, and until then it
// counts the frame's end as a decision of its own and asks for what that needs. (Not asking
// for frames r never receives is what deadlocked the first attempt at this, 2026-12-23.)
bool ConservativeStation::awaits_handling(TimeNs need, int r) const {
  const NeighbourView* v = known(r);
  if (!v || !v->last.derived) return false;
  const PromiseMessage& m = v->last;
  const PromiseShape shape = v->ack_vouched ? acked_shape(m.shape) : m.shape;
  return std::any_of(ending_after(m.decided_ns), recent_.end(), [&](const RecentFrame& f) {
    return f.station != r &&
           std::any_of(m.inputs.begin(), m.inputs.end(),
                       [&](const InputPromise& e) { return e.station == f.station; }) &&
           reaction_to(shape, f.end_ns, f.head).any_ns <= need;
  });
}

std::optional<PromiseMessage> ConservativeStation::take_message(bool force) {
  // Nothing new since the last call: the same message would be judged the same way.
  if (!force && published_ && generation_ == taken_generation_) return std::nullopt;
  taken_generation_ = generation_;
  refresh();
  PromiseMessage m = current_message();
  need_of(m);
  if (!published_) {
    max_horizon_published_ = m.horizon_ns;
    published_ = m;
    ++c_.promise_messages;
    last_reason_ = &c_.messages_forced;
    ++*last_reason_;
    touch();
    taken_generation_ = generation_;
    return m;
  }
  // A changed need matters only to the station it names; a changed message only to a
  // neighbour that waits on this station.
  // A changed need that goes without saying is not news (awaits_handling); it rides on the next
  // message that goes out for another reason.
  const bool need_news =
      m.need_ns != kNever && m.need_from != config_.index &&
      (m.need_ns != published_->need_ns || m.need_from != published_->need_from) &&
      !awaits_handling(m.need_ns, m.need_from);
  // What a neighbour can derive of it rising far goes out unasked (its own state moved: a
  // frame handled, a submission made, an event past): a neighbour about to decide within that
  // gap would otherwise wait for a round trip of need and answer. Both read with its own views
  // of the inputs, so that what its neighbours derive for themselves does not count.
  const Promise before = conveyed(*published_);
  const Promise after = conveyed(m);
  const bool leap =
      after.any_ns != kNever && before.any_ns != kNever && after.any_ns - before.any_ns >= kLeap_ns;
  const bool leap_to_never = after.any_ns == kNever && before.any_ns != kNever;
  bool for_waiter = false;
  for (const auto& [index, v] : neighbours_) {
    if (!v.present || v.last.need_ns == kNever) continue;
    if (v.last.need_from != config_.index && v.last.need_from != -1) continue;
    if (relevant_change(m, index, v.last.need_ns)) {
      for_waiter = true;
      break;
    }
  }
  // A frame its last message left it a reaction to is handled: its neighbours, who do not ask
  // for that (awaits_handling), hear it now.
  // handled_reaction() last: it walks the recent frames, and any other reason suffices.
  const bool due = force || need_news || leap || leap_to_never || for_waiter ||
                   (finished_ && m.promise != published_->promise) || handled_reaction();
  if (!due) return std::nullopt;
  last_reason_ = force        ? &c_.messages_forced
                 : need_news  ? &c_.messages_for_need
                 : for_waiter ? &c_.messages_for_waiter
                              : &c_.messages_for_leap;
  ++*last_reason_;
  published_ = m;
  max_horizon_published_ = std::max(max_horizon_published_, m.horizon_ns);
  ++c_.promise_messages;
  touch();
  taken_generation_ = generation_;
  return m;
}

std::optional<int> ConservativeStation::holding_back() const {
  std::optional<int> who;
  TimeNs lowest = kNever;
  for (const auto& [index, v] : neighbours_) {
    if (v.present && v.view.any_ns <= lowest) {
      lowest = v.view.any_ns;
      who = index;
    }
  }
  return who;
}

}  // namespace ridanet::relay
