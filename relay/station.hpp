// The relay-station engine: one 802.15.4 radio of the drill string (BHA, relay or surface) as a
// pure state machine. No threads, no clocks, no globals: the caller gives it model time (int64
// ns), the frames other stations put on the air, and payloads to send; it returns the frames it
// transmits, the payloads it delivers upward and what happened (route changes, drops, queue
// depth) through a StationSink. The same object runs under the in-process virtual air
// (relay/virtual_air.hpp) and as a DDS participant (services/relay_station/).
//
// Settlement: a decision about model time t (a frame's reception at its end, a CCA at its
// window end, an ACK timeout at its deadline, a receiver locking onto a preamble at a frame's
// start) depends on every frame that started before t. The caller promises, with
// `settled_until_ns`, that all such frames have been handed to on_frame_heard; the engine makes
// those decisions only then. Events that depend on nothing heard (end of its own transmission,
// starting the next frame after the interframe space, probe timers) run at `now_ns`. Frames it
// transmits carry the start time its MAC chose, which may lie up to (now - settled) in the past.
// See docs/station.md for the event list, timing and counters.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "relay/csma_ca.hpp"
#include "relay/forwarding_queue.hpp"
#include "relay/mac_frame.hpp"
#include "relay/promise.hpp"
#include "relay/receiver_channel.hpp"
#include "relay/route_table.hpp"
#include "relay/station_config.hpp"

namespace ridanet::relay {

inline constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();

// One transmission on the shared air, as a RadioFrame sample carries it.
struct AirFrame {
  int station = 0;  // index of the transmitting station in the string
  TimeNs start_ns = 0;
  TimeNs airtime_ns = 0;
  double tx_power_dbm = 0.0;
  int channel = 0;
  std::vector<std::uint8_t> psdu;  // real 802.15.4 PSDU with FCS
  // Stations that do not hear it: its sender had counted them gone (their promise void) when
  // it decided the frame, so it was decided as if they were not there (docs/station.md, "A
  // void cuts the link both ways"). Empty but over DDS while a liveliness is lost.
  std::vector<int> deaf_stations;
  [[nodiscard]] TimeNs end_ns() const { return start_ns + airtime_ns; }
};

enum class DropReason : std::uint8_t {
  queue_full,
  retries_exhausted,
  channel_access_failure,
  no_route,
  oversize,  // payload larger than the radio's RF payload limit
  // A received RF packet that did not fit the module's serial transmit (DO) buffer: the XBee
  // drops it whole (90000982, "Flow control"), after its MAC ACK went out.
  serial_buffer_full,
};
inline constexpr std::size_t kDropReasonCount = 6;
std::string_view drop_reason_name(DropReason r);

enum class StationEventKind : std::uint8_t { route_change, drop, queue_depth };

struct StationEvent {
  StationEventKind kind = StationEventKind::queue_depth;
  TimeNs at_ns = 0;
  Direction direction = Direction::uplink;
  DropReason reason = DropReason::queue_full;  // drop
  RouteChange route;                           // route_change
  std::size_t queue_depth = 0;
  std::vector<std::uint8_t> payload;  // drop: what was dropped (to log or account for it)
};

class StationSink {
 public:
  virtual ~StationSink() = default;
  virtual void transmit(const AirFrame& frame) = 0;
  // A payload that reached its end of the string here (uplink at the surface, downlink at the
  // BHA); `arrival_ns` is the end of the frame that carried it.
  virtual void deliver(Direction direction, std::span<const std::uint8_t> payload,
                       TimeNs arrival_ns) = 0;
  virtual void event(const StationEvent& event) = 0;
};

// What a station saw of the frames one neighbour sent to anyone.
struct LinkReceiveStats {
  std::uint64_t data_frames = 0;  // frames it synchronised on with a PSDU longer than an ACK
  std::uint64_t data_ok = 0;      // ... whose FCS checked
  double last_rssi_dbm = 0.0;
  int last_lqi = 0;  // ReceiverChannel's LQI (0..255) of the last good frame
};

// Sender-side view of one next hop: first transmissions of frames and how many were ACKed.
struct HopSendStats {
  std::uint64_t first_transmissions = 0;
  std::uint64_t first_acked = 0;
  [[nodiscard]] double attempt_failure() const {
    return first_transmissions
               ? 1.0 - static_cast<double>(first_acked) / static_cast<double>(first_transmissions)
               : 0.0;
  }
};

struct StationCounters {
  std::uint64_t frames_tx = 0;  // every PPDU sent: data (first and retries) and ACKs
  std::uint64_t data_tx = 0;
  std::uint64_t acks_tx = 0;
  std::uint64_t retries = 0;  // data transmissions after the first of a frame
  std::uint64_t rx_ok = 0;    // frames for this station (and awaited ACKs) whose FCS checked
  std::uint64_t rx_fcs_error = 0;
  std::uint64_t rx_sync_lost = 0;      // bit error in SFD/PHR: never reached the MAC
  std::uint64_t rx_half_duplex = 0;    // arrived while transmitting
  std::uint64_t rx_receiver_busy = 0;  // arrived while locked on another frame
  std::uint64_t heard = 0;             // frames handed in strong enough to lock onto
  std::uint64_t rx_late = 0;           // ... of them handed in after their start was settled
  // ... and after an air decision (CCA, lock, reception, ACK timeout) at or after their start
  // had been taken: only these can have changed an outcome. A late frame with no decision
  // since its start is handled exactly as if it had come in time.
  std::uint64_t rx_late_decisive = 0;
  std::uint64_t rx_malformed = 0;  // PSDU > 127 octets or airtime not its length: ignored
  std::uint64_t acks_rx = 0;
  // Simulation truth, not something a radio can know: ACKs accepted (sequence matched) that
  // were sent by a station other than the addressed next hop. 802.15.4 ACKs carry no address.
  std::uint64_t acks_misattributed = 0;
  std::uint64_t acks_not_sent = 0;  // ACK due while this radio was transmitting
  std::uint64_t overheard = 0;      // frames for another station (or ACKs not awaited): not decoded
  std::uint64_t cca_busy = 0;       // CCAs that found the channel busy
  std::array<std::uint64_t, kDropReasonCount> drops{};
  std::uint64_t duplicates_mac = 0;      // same (source, MAC sequence) again: ACK was lost
  std::uint64_t duplicates_payload = 0;  // same payload again via another route
  std::uint64_t submitted = 0;           // payloads handed in by the caller
  std::uint64_t forwarded = 0;           // payloads taken from the air into the queue
  std::uint64_t delivered = 0;           // payloads handed upward (end of the string)
  std::uint64_t sent_ok = 0;             // frames ACKed by (or sent without ACK to) the next hop
  std::uint64_t rerouted = 0;            // frames put back after their hop was declared down
  std::uint64_t probes = 0;
  std::uint64_t probes_failed = 0;
  std::size_t queue_depth = 0;
  std::size_t queue_high_water = 0;
  int next_hop_up = -1;
  int next_hop_down = -1;
  std::uint64_t route_changes = 0;
  double last_rssi_dbm = 0.0;
  int last_lqi = 0;                  // ReceiverChannel's LQI (0..255) of the last good frame
  double measured_uplink_per = 0.0;  // 1 - first-attempt ACKs / first transmissions, uplink hop
  TimeNs tx_time_ns = 0;
  TimeNs rx_time_ns = 0;
  TimeNs elapsed_ns = 0;
  double charge_used_c = 0.0;  // from TX / RX / idle time and the preset's currents
  // The MCU <-> XBee serial link (zero without a UART).
  std::uint64_t uart_in_octets = 0;   // MCU -> module, on the wire (escapes included)
  std::uint64_t uart_out_octets = 0;  // module -> MCU
  std::uint64_t uart_in_frames = 0;   // TX requests written
  std::uint64_t uart_out_frames = 0;  // RX indicators and TX status frames read
  std::uint64_t tx_status_frames = 0;
  std::uint64_t mcu_resends = 0;  // TX requests written again after a CCA-failure status
  std::uint64_t cts_holds = 0;    // times the MCU had to stop writing: CTS de-asserted
  std::size_t di_high_water_octets = 0;
  std::size_t do_high_water_octets = 0;
  TimeNs uart_in_busy_ns = 0;  // time the MCU -> module line carried octets
  TimeNs uart_out_busy_ns = 0;
  // DigiMesh firmware (zero with 802.15.4): network-level transactions of this station as the
  // source, and what it did as a router.
  std::uint64_t nwk_originated = 0;     // payloads it sent as network-level source
  std::uint64_t nwk_acks_tx = 0;        // network ACKs it sent as destination
  std::uint64_t nwk_acks_rx = 0;        // network ACKs that closed one of its transactions
  std::uint64_t nwk_retries = 0;        // network resends (after a timeout or a MAC failure)
  std::uint64_t nwk_failures = 0;       // transactions given up (no route after discovery)
  std::uint64_t nwk_duplicates = 0;     // data again from the same source and network sequence
  std::uint64_t route_discoveries = 0;  // discoveries it started (MR + 1 attempts failed)
  std::uint64_t route_requests_tx = 0;  // RREQs it broadcast (its own and rebroadcasts)
  std::uint64_t route_replies_tx = 0;   // RREPs it sent as a discovery's target
  [[nodiscard]] std::uint64_t drops_total() const;
  [[nodiscard]] double charge_used_mah() const { return charge_used_c / 3.6; }
};

class Station {
 public:
  // `start_ns`: model time the station powers up (energy is counted from there).
  explicit Station(StationConfig config, TimeNs start_ns = 0);

  // A transmission by another station (any channel; frames from stations not in the config's
  // neighbour list are ignored).
  void on_frame_heard(const AirFrame& frame);
  // A payload to send up the string (BHA) or down (surface; downlink may also be injected at a
  // relay). False when it was dropped at once (queue full, oversize); the drop is counted and
  // reported with the next advance.
  bool submit_uplink(TimeNs now_ns, std::vector<std::uint8_t> payload);
  bool submit_downlink(TimeNs now_ns, std::vector<std::uint8_t> payload);
  // A saturating source behind the MCU, as Digi's throughput test runs one: whenever the
  // payloads this station holds (queue_depth) fall below the queue capacity, the engine takes
  // the next uplink payload from `feed` at that model time, after every event of that time
  // (and once now). The feed returns nullopt when it has nothing more. The in-process virtual
  // air and the DDS host use this one mechanism, so both take the same payloads at the same
  // times.
  using UplinkFeed = std::function<std::optional<std::vector<std::uint8_t>>(TimeNs at_ns)>;
  void set_uplink_feed(UplinkFeed feed, TimeNs now_ns);
  // Liveliness of a neighbour as the caller sees it (e.g. DDS liveliness lost / regained).
  void set_neighbour_alive(int index, bool alive, TimeNs now_ns);

  // Processes every event due: air-dependent ones up to settled_until_ns, the others up to
  // now_ns, in time order (it stops at the first one it may not decide yet).
  void advance(TimeNs now_ns, TimeNs settled_until_ns, StationSink& sink);
  // Earliest pending event (kNever when idle); `next_event_needs_settlement` says whether the
  // caller must let settled_until_ns (rather than now_ns) reach it.
  [[nodiscard]] TimeNs next_event_ns() const;
  [[nodiscard]] bool next_event_needs_settlement() const;
  // The model time the next event may be decided at: its time, plus the ACK-timeout slack
  // (StationConfig::ack_decision_extra_ns) when it is an ACK timeout. kNever when idle.
  [[nodiscard]] TimeNs next_decision_ns() const;
  // When a real-time caller with this guard (now - settled) must call advance next.
  [[nodiscard]] TimeNs next_wake_ns(TimeNs guard_ns) const;

  // Conservative synchronisation (relay/promise.hpp, docs/station.md): lower bounds on the
  // start of every frame this station has not transmitted yet, from its pending events and
  // from what its inputs can still bring. Valid after advance() and until the next input.
  [[nodiscard]] Promise promise(const PromiseInputs& in) const;
  // The same promise as a function of the inputs (promise_of(shape, in) == promise(in)): what
  // its own state fixes, with the earliest submissions the application may make.
  // `submit_octets`: the fewest payload octets the next submission has (0: unknown). With the
  // UART modelled in API mode, the frame it leads to starts no sooner than its TX16 request has
  // crossed the line, then a CCA and the turnaround.
  [[nodiscard]] PromiseShape promise_shape(TimeNs submit_uplink_ns, TimeNs submit_downlink_ns,
                                           std::size_t submit_octets = 0) const;
  // Airtime of the shortest data frame this station can receive (header and FCS, no payload).
  [[nodiscard]] TimeNs min_data_airtime_ns() const { return min_data_airtime_ns_; }
  // From the end of a data frame it receives to the soonest data frame that can follow from
  // it: through the MCU (the RX16 indication out and the TX16 request back over the UART,
  // each at least its empty-payload length) when the UART is modelled, then a CCA and the
  // turnaround.
  [[nodiscard]] TimeNs min_forward_ns() const { return min_forward_ns_; }

  [[nodiscard]] StationCounters counters(TimeNs now_ns) const;
  [[nodiscard]] const StationConfig& config() const { return config_; }
  [[nodiscard]] const RouteTable& routes() const { return routes_; }
  // Payloads waiting to go on the air: queued in the MCU, being written over the UART, and
  // complete in the module (the slots the queue capacity bounds).
  [[nodiscard]] std::size_t queue_depth() const;
  // Octets in the module's DI (serial receive) buffer and whether CTS is asserted.
  [[nodiscard]] std::size_t di_fill_octets() const { return di_fill_; }
  [[nodiscard]] bool cts_asserted() const { return cts_; }
  // Payloads this station holds in a direction: queued, on the UART, and the one its MAC is
  // sending.
  [[nodiscard]] std::size_t held(Direction d) const;
  void for_each_held(Direction d,
                     const std::function<void(std::span<const std::uint8_t>)>& visit) const;
  [[nodiscard]] const std::map<int, LinkReceiveStats>& receive_stats() const { return rx_from_; }
  [[nodiscard]] const std::map<int, HopSendStats>& send_stats() const { return tx_to_; }

 private:
  enum class Ev : std::uint8_t {
    tx_end,
    rx_end,
    rx_start,
    ack_timeout,
    cca_end,
    serial_in,   // the MCU -> module line reached the end of a frame or the CTS threshold
    serial_out,  // the module -> MCU line finished a frame
    mac_kick,
    nwk_timeout,  // DigiMesh: a network ACK or a route discovery is overdue
    nwk_release   // DigiMesh: a route request's random rebroadcast delay is over
  };
  struct Event {
    TimeNs at_ns;
    Ev kind;
    std::uint64_t order;  // insertion order; the sender's index for heard-frame events
    std::uint64_t ref;    // MAC token or heard-frame id
    bool operator>(const Event& o) const {
      if (at_ns != o.at_ns) return at_ns > o.at_ns;
      if (kind != o.kind) return kind > o.kind;
      return order > o.order;
    }
  };
  struct Heard {
    AirFrame frame;
    double rx_power_dbm = -200.0;
    bool candidate = false;  // strong enough to synchronise on
    bool synced = false;
    bool decided = false;
  };
  struct Interval {
    TimeNs start_ns;
    TimeNs end_ns;
  };
  struct InFlight {
    QueuedPayload item;
    HopChoice hop;
    std::vector<std::uint8_t> psdu;
    std::uint8_t sequence = 0;
    TimeNs cca_start_ns = 0;
    TimeNs ack_deadline_ns = 0;
    bool awaiting_ack = false;
    TimeNs tx_end_ns = kNever;  // end of its transmission on the air (kNever: none yet, or a
                                // CSMA again after an ACK timeout)
  };

  static bool needs_settlement(Ev kind);
  // A MAC event its token no longer matches (cancelled): handle() would ignore it.
  [[nodiscard]] bool stale(const Event& e) const;
  void schedule(TimeNs at_ns, Ev kind, std::uint64_t ref);
  void schedule_heard(TimeNs at_ns, Ev kind, std::uint64_t ref, int sender);
  void handle(const Event& e, StationSink& sink);
  bool submit(Direction d, TimeNs now_ns, std::vector<std::uint8_t> payload);
  void top_up(TimeNs at_ns);
  // Drops cancelled MAC events off the top of the heap; the time of the first live one.
  TimeNs next_live_event_ns();
  // Takes a payload into the MCU's queue (with a UART) or the radio's (without).
  bool admit(Direction d, std::vector<std::uint8_t> payload, TimeNs at_ns);
  // The serial link: MCU writes to the module while CTS allows; the module's output line.
  void mcu_pump(TimeNs at_ns);
  void di_continue(TimeNs at_ns);
  void on_serial_in(TimeNs at_ns);
  void module_took(QueuedPayload& item, TimeNs at_ns);
  void do_push(bool status, QueuedPayload item, bool deliver, std::size_t frame_octets,
               std::size_t wire_octets, TimeNs at_ns);
  void do_pump(TimeNs at_ns);
  void on_serial_out(TimeNs at_ns, StationSink& sink);
  [[nodiscard]] TimeNs serial_time_ns(std::size_t wire_octets) const;
  void enqueue(QueuedPayload item, TimeNs at_ns);
  void kick(TimeNs at_ns);
  void note_queue_depth(TimeNs at_ns);
  void drop(Direction d, DropReason r, TimeNs at_ns, std::vector<std::uint8_t> payload);
  void note_route(const std::optional<RouteChange>& c, TimeNs at_ns);

  void try_start_frame(TimeNs now_ns);
  void apply(const MacAction& a, StationSink& sink);
  void finish_frame(const MacAction& a);
  void on_rx_start(std::uint64_t id, TimeNs at_ns);
  void on_rx_end(std::uint64_t id, TimeNs at_ns, StationSink& sink);
  void on_good_frame(const MacFrame& f, int from, TimeNs end_ns, StationSink& sink);
  void send_ack(std::uint8_t sequence, TimeNs at_ns, StationSink& sink);
  bool own_tx_overlaps(TimeNs start_ns, TimeNs end_ns) const;
  Heard* heard(std::uint64_t id);
  [[nodiscard]] const Heard* heard(std::uint64_t id) const;
  void prune(TimeNs horizon_ns);
  bool seen_payload(Direction d, std::span<const std::uint8_t> payload);
  // DigiMesh network layer (config_.firmware == digimesh).
  void nwk_originate(QueuedPayload item, TimeNs at_ns);
  void nwk_start(QueuedPayload item, TimeNs at_ns);
  void nwk_attempt_failed(TimeNs at_ns);
  void nwk_resend(TimeNs at_ns);
  void nwk_finish(std::uint8_t delivery_status, TimeNs at_ns);
  bool nwk_send(QueuedPayload item, TimeNs at_ns);
  void on_nwk_frame(const MacFrame& f, int from, TimeNs end_ns, StationSink& sink);
  void set_route(int target, int hop, TimeNs at_ns);
  void finish_nwk_frame(const MacAction& a);
  [[nodiscard]] Direction towards(int target) const {
    return target > config_.index ? Direction::uplink : Direction::downlink;
  }
  [[nodiscard]] bool addressed_here(std::span<const std::uint8_t> psdu) const;

  StationConfig config_;
  TimeNs start_ns_;
  TimeNs min_data_airtime_ns_ = 0;
  TimeNs min_forward_ns_ = 0;
  TimeNs min_request_serial_ns_ = 0;  // a TX16 request with no payload over the MCU's UART
  std::mt19937_64 rng_;
  ReceiverChannel channel_;
  MacTransmitter mac_;
  RouteTable routes_;
  ForwardingQueue queue_;
  // A heap the promise can look through (std::priority_queue keeps its container protected).
  struct EventQueue : std::priority_queue<Event, std::vector<Event>, std::greater<>> {
    [[nodiscard]] const std::vector<Event>& items() const { return c; }
  };
  EventQueue events_;
  // The earliest start of a frame one pending event can lead to (kNever: none).
  // Lower bounds on the next ACK and the next data frame a pending event can release.
  struct FrameBounds {
    TimeNs ack_ns = kNever;
    TimeNs data_ns = kNever;
  };
  [[nodiscard]] FrameBounds earliest_frames_after(const Event& e) const;
  // From a submission of this many payload octets to the soonest frame it can lead to.
  [[nodiscard]] TimeNs submit_lookahead_ns(std::size_t octets) const;
  mutable std::pair<std::size_t, TimeNs> submit_lookahead_cache_{SIZE_MAX, 0};
  [[nodiscard]] FrameBounds after_serial_out(TimeNs at_ns) const;
  // The ACK its data frame on the air awaits (relay/promise.hpp, AckExpectation), without its
  // `own` (from = -1: none a neighbour can vouch for), and whether event e is part of that
  // wait (its end, its ACK timeout, the ACK's reception).
  [[nodiscard]] AckExpectation awaited_ack() const;
  [[nodiscard]] bool part_of_ack_wait(const Event& e, const AckExpectation& a) const;
  std::uint64_t order_ = 0;
  TimeNs processed_ns_ = std::numeric_limits<TimeNs>::min();  // settled (decided or idle) up to
  TimeNs decided_ns_ = std::numeric_limits<TimeNs>::min();    // latest air decision taken

  std::deque<Heard> heard_;
  std::uint64_t heard_front_id_ = 0;
  std::deque<Interval> own_tx_;
  TimeNs rx_locked_until_ns_ = std::numeric_limits<TimeNs>::min();

  std::optional<InFlight> in_flight_;
  std::uint64_t mac_token_ = 0;
  TimeNs mac_idle_from_ns_ = 0;
  bool kick_pending_ = false;
  std::uint8_t next_sequence_ = 0;

  struct LastSeen {
    std::uint8_t sequence;
    TimeNs at_ns;
  };
  std::map<int, LastSeen> last_from_;
  std::array<std::uint64_t, 128> recent_payloads_{};
  std::size_t recent_cursor_ = 0;

  // Serial link state (config_.uart_octet_ns > 0). The MCU's queue feeds the line into the
  // module; complete frames wait in the module (queue_) and hold DI buffer octets until the
  // radio takes them; the line out carries RX indicators and TX status frames in order.
  struct DiWrite {
    QueuedPayload item;
    std::size_t frame_octets = 0;  // unescaped: what it occupies in the DI buffer
    std::size_t wire_octets = 0;   // on the wire (escaped in API mode 2)
    std::size_t written = 0;       // unescaped octets in the DI buffer so far
    std::size_t step = 0;          // octets the scheduled serial_in event adds
    TimeNs step_ns = 0;            // ... and the wire time they take
    bool paused = false;           // CTS de-asserted mid-frame
  };
  struct DoItem {
    bool status = false;  // a TX status frame (no payload unless the MCU resends it)
    QueuedPayload item;
    // RX: end of the string, to the application (else forward); status: carries the packet
    // the MCU writes again (CCA failure).
    bool deliver = false;
    std::size_t frame_octets = 0;
    std::size_t wire_octets = 0;
  };
  std::deque<QueuedPayload> mcu_queue_;
  std::optional<DiWrite> di_;
  std::uint64_t di_token_ = 0;
  std::size_t di_fill_ = 0;
  bool cts_ = true;
  std::deque<DoItem> do_;
  bool do_busy_ = false;
  std::size_t do_fill_ = 0;
  std::uint8_t frame_id_ = 0;
  bool awaiting_tx_status_ = false;  // serial.host_waits_tx_status: a TX request is unanswered
  std::size_t path_high_water_ = 0;

  // DigiMesh: the source's one network-level transaction at a time (its payload kept for
  // resends), payloads waiting behind it in the module, the route table (destination -> next
  // hop), the last route request seen per origin, the last data per source (duplicates) and
  // rebroadcasts waiting out their random delay.
  bool dm_ = false;
  enum class TxnState : std::uint8_t { sending, awaiting_ack, discovering };
  struct Transaction {
    QueuedPayload item;
    int target = 0;
    int attempts = 1;
    TxnState state = TxnState::sending;
    bool queued = true;  // a copy is in the queue or the MAC
    bool discovered = false;
  };
  std::optional<Transaction> txn_;
  std::deque<QueuedPayload> nwk_wait_;
  std::uint64_t nwk_token_ = 0;
  std::uint8_t next_nwk_sequence_ = 0;
  std::uint8_t next_request_id_ = 0;
  std::map<int, int> route_;
  std::map<int, std::uint8_t> last_request_;
  std::map<int, LastSeen> last_nwk_from_;
  std::map<std::uint64_t, QueuedPayload> delayed_;
  std::uint64_t next_delayed_ = 0;

  UplinkFeed feed_;
  std::map<int, LinkReceiveStats> rx_from_;
  std::map<int, HopSendStats> tx_to_;
  std::vector<StationEvent> pending_events_;
  StationCounters c_;
};

}  // namespace ridanet::relay
