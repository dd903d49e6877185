// One station under conservative synchronisation: the engine (relay/station.hpp), what its
// neighbours promised (relay/promise.hpp), and the rules that turn those promises into its
// settlement, its own promise and the messages it owes its neighbours. Clock-free and
// transport-free, like the engine: the DDS host (services/relay_station/station_host.cpp) and
// the test air (tests/relay/test_conservative_station.cpp) move frames and promise messages
// between stations; this object decides when a message is due.
//
// Contract with the transport: messages from one sender arrive in the order it sent them
// (frames before the promise that follows them); a frame is handed in before any promise of
// its sender that lies beyond its start. Nothing else: any delay, any interleaving.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "relay/promise.hpp"
#include "relay/station.hpp"

namespace ridanet::relay {

// One input's promise as the sender of a PromiseMessage knew it: any frame, and data frames
// towards the sender (uplink from below it, downlink from above).
struct InputPromise {
  int station = 0;
  TimeNs any_ns = 0;
  TimeNs data_ns = 0;
  friend bool operator==(const InputPromise&, const InputPromise&) = default;
};

// What a station tells its neighbours (on every frame, or alone).
struct PromiseMessage {
  int station = 0;
  Promise promise;
  TimeNs need_ns = kNever;  // earliest decision it waits on its neighbours for
  int need_from = -1;       // the station whose news it waits for (-1: any neighbour)
  // How the promise was made (docs/station.md, "Derived promises"), so that a neighbour with
  // fresher promises of the same inputs can derive a later one without asking: its shape,
  // what it has decided (frames ending after it may not be handled yet) and the promises of
  // its inputs it used. `derived` false: the promise alone counts (a keep-alive).
  bool derived = false;
  PromiseShape shape;
  TimeNs decided_ns = 0;
  TimeNs horizon_ns = 0;  // no liveliness change reaches its engine before this
  std::vector<InputPromise> inputs;
};

// The application above the radio at an end of the string, as far as submissions go.
class Submitter {
 public:
  virtual ~Submitter() = default;
  // The earliest model time it may hand the engine a payload (kNever: none, ever).
  [[nodiscard]] virtual TimeNs earliest_submit_ns() const = 0;
  // Called with at_ns = earliest_submit_ns() once the engine has decided everything before
  // it: hands the engine what is due then (earliest_submit_ns() must move past at_ns).
  virtual void submit_due(TimeNs at_ns, Station& engine) = 0;
  // Direction of what it submits (uplink at the BHA, downlink at the surface).
  [[nodiscard]] virtual Direction direction() const = 0;
  // The fewest payload octets its next submission will have (0: unknown). A neighbour then
  // derives the frame it leads to past the payload's serial time without being told.
  [[nodiscard]] virtual std::size_t min_payload_octets() const { return 0; }
};

// A neighbour whose liveliness was lost while this station waited on its promise: decisions
// in (from_ns, to_ns] went ahead without knowing whether it would have sent anything.
struct VoidWindow {
  int neighbour = 0;
  TimeNs from_ns = 0;
  TimeNs to_ns = 0;
};

struct ConservativeCounters {
  std::uint64_t promise_messages = 0;  // messages sent without a frame
  // Why messages were due (besides first and forced ones): a changed need someone holds back,
  // a changed promise a neighbour waits on.
  std::uint64_t messages_for_need = 0;
  std::uint64_t messages_for_waiter = 0;
  std::uint64_t messages_for_leap = 0;  // a promise far beyond the one published, unasked
  std::uint64_t messages_forced = 0;    // the first, and the host's keep-alives (liveliness)
  std::uint64_t frames_sent = 0;
  std::uint64_t promise_violations = 0;  // frames started before a promise we published
  // The first of them: the frame's start and the promise it broke (diagnosis).
  TimeNs first_violation_start_ns = kNever;
  TimeNs first_violation_promise_ns = kNever;
  std::vector<VoidWindow> voids;
  // Frames of a neighbour, heard after its promise was void, that start at a model time this
  // station had already decided without it: not heard (see on_frame).
  std::uint64_t frames_in_void = 0;
  // ACKs its engine was handed as decoded because their sender's promise went void while its
  // own published message still awaited them (assume_ack): what a neighbour may have vouched.
  std::uint64_t acks_assumed = 0;
  // Frames of a neighbour that it decided while it counted this station gone (their
  // deaf_stations name it): not heard (see on_frame).
  std::uint64_t frames_deaf = 0;
};

class ConservativeStation {
 public:
  // The station runs from start_ns and decides everything up to end_ns inclusive (kNever:
  // no end). `submitter` (optional, not owned) feeds its engine.
  // `lease_ns`: model time from a neighbour's last promise to when its death reaches the
  // engine's route table (the DDS liveliness lease): in between the engine believes it alive
  // and its frames to it go unanswered, as in the virtual air with a liveliness lease.
  ConservativeStation(StationConfig config, TimeNs start_ns, TimeNs end_ns,
                      Submitter* submitter = nullptr, TimeNs lease_ns = 0);
  ConservativeStation(const ConservativeStation&) = delete;
  ConservativeStation& operator=(const ConservativeStation&) = delete;

  // Inputs from the transport.
  // A frame from a neighbour whose promise was void (liveliness lost: a frozen or starved
  // process, not only a dead one) is not heard when it starts at or before what this station
  // decided, or before the promise it published, as if that neighbour sent nothing: those
  // decisions and that promise stand, so the frame never reached this station in the model.
  // Handing it in would be a reception, and an ACK or a forward, in the station's decided past
  // or under its promise: a broken promise of its own.
  void on_frame(const AirFrame& frame);
  void on_promise(PromiseMessage m);  // by value: the transport's copy is moved in
  // A neighbour the transport knows to exist (discovered), or no longer (liveliness lost:
  // its promise is void from then on; `now_ns` is the model time this happens at).
  void set_present(int neighbour, bool present, TimeNs now_ns);
  // Before the first step: a neighbour the transport has not discovered by the start (a relay
  // that enters a growing string later) is no route either, until set_present says it is. A
  // string whose stations all matched before the start (what `ridanet up` waits for) never
  // calls it.
  void set_absent_at_start(int neighbour, TimeNs now_ns);

  // Decides everything the neighbours' promises allow, up to `pace_ns` (pace real: the wall
  // clock in model time; pace max: kNever). Frames go to `sink` (through a promise check).
  // It announces a need only for a decision at or before `ask_ns` (default: the pace): the
  // host may hold back asking until its neighbours' news of the same step had time to come.
  void step(TimeNs pace_ns, StationSink& sink) { step(pace_ns, pace_ns, sink); }
  void step(TimeNs pace_ns, TimeNs ask_ns, StationSink& sink);
  // The message owed after step(): a changed promise a neighbour waits on, or a changed need;
  // with `force`, the current one regardless (first message, keep-alive). Frames sent since
  // the last message carry it too, so the caller may attach it to the last of them.
  std::optional<PromiseMessage> take_message(bool force);
  // Marks that the message just taken rides on a frame (not counted as promise-only).
  // The reason counters count promise-only messages too.
  void note_attached() {
    --c_.promise_messages;
    if (last_reason_) --*last_reason_;
  }

  [[nodiscard]] Station& engine() { return engine_; }
  [[nodiscard]] const Station& engine() const { return engine_; }
  // Everything before this is decided: min over present neighbours' promises - 1, the pace
  // and the end.
  [[nodiscard]] TimeNs decided_ns() const { return decided_ns_; }
  [[nodiscard]] bool finished() const { return finished_; }
  // The air decision it waits on (kNever: none), and the neighbour holding it back most.
  [[nodiscard]] TimeNs own_need_ns() const { return own_need_ns_; }
  // The earliest decision the pace has reached that the promises do not allow yet, asked for
  // or not (kNever: none): how far behind the wall clock the station is.
  [[nodiscard]] TimeNs overdue_ns() const { return overdue_ns_; }
  [[nodiscard]] std::optional<int> holding_back() const;
  [[nodiscard]] const ConservativeCounters& counters() const { return c_; }
  [[nodiscard]] TimeNs end_ns() const { return end_ns_; }

 private:
  // Which term bounds a component of a derived promise: the fresh view of another station's
  // component, or (component -1) the station's own message (its own bounds, a frame it may not
  // have handled, an input only it knows, its published promise).
  struct Cause {
    int station = -1;
    int component = -1;  // 0 any, 1 uplink, 2 downlink
  };
  struct NeighbourView;
  // The last frames of one station, in the order it sent them: enough to tell whether it was
  // on the air during an ACK (ack_vouched).
  struct FrameMark {
    TimeNs start_ns = 0;
    TimeNs end_ns = 0;
    double tx_power_dbm = 0.0;
    int channel = 0;
    int ack_sequence = -1;  // an ACK's sequence number (-1: not an ACK)
  };
  struct FrameMarks {
    static constexpr std::size_t kKept = 4;
    std::array<FrameMark, kKept> marks{};
    std::size_t count = 0;  // ever recorded (the last kKept are kept)
    void add(const FrameMark& m) { marks[count++ % kKept] = m; }
    // No frame of it but `except` overlaps [from, to), as far as the kept ones tell (false
    // where a frame no longer kept might).
    [[nodiscard]] bool silent_during(TimeNs from_ns, TimeNs to_ns, const FrameMark* except) const;
    [[nodiscard]] const FrameMark* ack_at(TimeNs start_ns, std::uint8_t sequence) const;
  };
  // An input of a neighbour's message that this station may know better: itself (view
  // nullptr) or one of its neighbours other than the sender.
  struct InputTerm {
    int station = 0;
    const NeighbourView* view = nullptr;
    TimeNs any_ns = 0;
    TimeNs data_ns = 0;
  };
  struct NeighbourView {
    bool present = false;
    bool promised = false;
    bool engine_alive = true;  // what the engine's route table was last told
    bool voided = false;       // its promise was void, and it has not come back since
    // Decided without it up to here (voided: up to decided_ns_, which grows while it is gone).
    TimeNs silent_through_ns = std::numeric_limits<TimeNs>::min();
    // Its own frames starting in [deaf_from_ns, deaf_through_ns] were decided while this one
    // counted it gone: it does not hear them (AirFrame::deaf_stations). The last void only:
    // frames go out in order of their starts, so an earlier window is past.
    TimeNs deaf_from_ns = std::numeric_limits<TimeNs>::max();
    TimeNs deaf_through_ns = std::numeric_limits<TimeNs>::max();
    PromiseMessage last;
    Promise view;    // derived: the latest promise its message and what we know allow
    Promise others;  // the same for its data frames to a station other than its next hop
    std::array<Cause, 3> cause;
    // Its message's inputs as derive() reads them (index_inputs).
    PromiseInputs fixed;
    std::vector<InputTerm> terms;
    FrameMarks frames;  // its last frames heard
    // The last derive() vouched for the ACK its message awaits (relay/promise.hpp).
    mutable bool ack_vouched = false;
  };
  // A frame heard or sent, as far as a neighbour's reaction to it goes.
  struct RecentFrame {
    int station = 0;
    TimeNs end_ns = 0;
    std::vector<std::uint8_t> head;  // the PSDU's first octets (size: up to 7)
  };
  class CheckingSink;
  void record(const AirFrame& frame);
  // The first of recent_ (in order of ends) that ends after t.
  [[nodiscard]] std::deque<RecentFrame>::const_iterator ending_after(TimeNs t) const;
  void refresh();
  [[nodiscard]] PromiseShape own_shape() const;
  // Its promise and its `others` (relay/promise.hpp, others_of).
  [[nodiscard]] std::pair<Promise, Promise> derive(const NeighbourView& v, int k) const;
  // Its promise and `others` from message m of station k with this shape and inputs, and the
  // reactions to the frames k may not have handled (before the published promise's floor).
  [[nodiscard]] std::pair<Promise, Promise> bounds_of(const PromiseMessage& m,
                                                      const PromiseShape& shape,
                                                      const PromiseInputs& in, int k) const;
  // The ACK that station k's message m awaits was decoded, as this station knows for sure
  // (docs/station.md, "The ACK a neighbour can vouch for"): it holds that ACK, sent strong
  // enough, and every neighbour of k (listed in m) and k itself stayed off the air through
  // it as far as the frames and derived views here say. `acked_any_ns`: k's own next frame
  // as derived with the ACK decoded.
  [[nodiscard]] bool ack_vouched(const PromiseMessage& m, int k, TimeNs acked_any_ns) const;
  // Every present neighbour hears every other neighbour of this station and the ACK's sender:
  // each can vouch for its ACK as it can itself.
  [[nodiscard]] bool all_can_vouch(const PromiseMessage& m) const;
  // The shape whose reactions to the frames it may not have handled its neighbours derive
  // from message m: after the ACK where they vouch for it (each can, and so can this station
  // with its own views, for its own message), else m's.
  [[nodiscard]] PromiseShape reacting_shape(const PromiseMessage& m) const;
  [[nodiscard]] const FrameMarks* marks_of(int station) const;
  // The sender of the ACK its published message awaits went void before that ACK came: a
  // neighbour may have vouched for it, so its engine hears it as sent (an ACK not heard is
  // the one thing that makes a station send sooner, and so break what was derived of it).
  void assume_ack(int neighbour);
  struct AssumedAck {
    int station = -1;
    TimeNs start_ns = 0;
  };
  AssumedAck assumed_ack_;
  [[nodiscard]] TimeNs data_from(int from, int to) const;
  void index_inputs(NeighbourView& v, int k);
  [[nodiscard]] PromiseInputs self_inputs() const;
  void find_causes(int node);
  [[nodiscard]] int root_of(Cause c);
  [[nodiscard]] TimeNs void_horizon() const;
  void end_void(NeighbourView& v) const;
  [[nodiscard]] TimeNs settled_ns() const;
  [[nodiscard]] TimeNs horizon_ns() const;
  [[nodiscard]] bool all_present() const;
  // A neighbour's view by its index (nullptr: not a neighbour).
  [[nodiscard]] NeighbourView* find(int station);
  [[nodiscard]] const NeighbourView* find(int station) const;
  // The same, present (nullptr: not a neighbour, or absent).
  [[nodiscard]] const NeighbourView* known(int station) const;
  [[nodiscard]] Promise conveyed(const PromiseMessage& m) const;
  [[nodiscard]] TimeNs liveliness_floor_ns() const;
  [[nodiscard]] PromiseMessage current_message() const;
  void need_of(PromiseMessage& m);
  [[nodiscard]] bool relevant_change(const PromiseMessage& cur, int waiter, TimeNs need) const;
  // The earliest end of a frame it holds that its published message leaves it a reaction to
  // (reaction_to), and that it has not decided past (kNever: none).
  [[nodiscard]] TimeNs unhandled_reaction_end() const;
  // It has decided past the end of such a frame since its last message: it says so unasked.
  [[nodiscard]] bool handled_reaction() const;
  // A need `need` naming station r goes without saying: r will speak by itself before it can
  // matter (r's derived promise waits on a frame it has not handled).
  [[nodiscard]] bool awaits_handling(TimeNs need, int r) const;

  StationConfig config_;
  Station engine_;
  TimeNs end_ns_;
  Submitter* submitter_;
  std::vector<std::pair<int, NeighbourView>> neighbours_;  // by index; fixed after construction
  std::vector<NeighbourView*> by_index_;  // into neighbours_ (never resized, so they stay)
  std::optional<PromiseMessage> published_;
  TimeNs own_need_ns_ = kNever;
  TimeNs overdue_ns_ = kNever;
  TimeNs decided_ns_;
  bool finished_ = false;
  bool started_ = false;
  TimeNs lease_ns_ = 0;
  struct PendingLiveliness {
    TimeNs at_ns;
    int neighbour;
  };
  std::vector<PendingLiveliness>
      deaths_;  // told to the engine when decided reaches at_ns  // presence before the first step
                // is discovery, not a change
  std::vector<std::size_t> open_voids_;  // indices into c_.voids still waiting for their end
  std::deque<RecentFrame> recent_;    // frames a neighbour may not have handled yet, by their ends
  FrameMarks self_frames_;            // its own last frames
  Promise self_view_;                 // its own promise from the derived views
  Promise self_others_;               // and to stations other than its next hops
  PromiseShape self_shape_;           // its shape as of the last refresh
  TimeNs max_horizon_published_ = 0;  // liveliness changes reach the engine no sooner
  bool finishing_ = false;            // its need is the run's end alone
  // The derived views are recomputed only when something they rest on moved (touch()); a
  // message is judged again only when they or what it has decided moved (generation_).
  bool dirty_ = true;
  std::uint64_t refreshes_ = 0;
  // reacting_shape's answer for its own message, and what it was computed from.
  struct SelfVouchKey {
    const PromiseMessage* message = nullptr;
    std::uint64_t generation = ~std::uint64_t{0};
    std::uint64_t refreshes = 0;
    friend bool operator==(const SelfVouchKey&, const SelfVouchKey&) = default;
  };
  mutable SelfVouchKey self_vouch_key_;
  mutable bool self_vouched_ = false;
  std::uint64_t generation_ = 0;
  std::uint64_t taken_generation_ = ~std::uint64_t{0};
  void touch() {
    dirty_ = true;
    settled_valid_ = false;  // presence, or the views with the next refresh, may move
    ++generation_;
  }
  // settled_ns() as of the last change of the views or of presence (it is read on every turn
  // of step's loop).
  mutable TimeNs settled_cache_ = 0;
  mutable bool settled_valid_ = false;
  std::array<Cause, 3> self_cause_;
  // refresh()'s sweep order, kept to spare an allocation per refresh.
  std::vector<std::pair<int, NeighbourView*>> order_;
  ConservativeCounters c_;
  std::uint64_t* last_reason_ = nullptr;  // the counter the last message taken went to
};

}  // namespace ridanet::relay
