#include "services/relay_station/station_host.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <optional>

#include "bha/sample_log.hpp"
#include "relay/conservative_station.hpp"
#include "relay/station.hpp"
#include "services/bus/participant.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/model_clock.hpp"
#include "services/kit/run_follower.hpp"
#include "services/relay_station/doorbell.hpp"
#include "services/relay_station/pace_step.hpp"
#include "services/relay_station/payload_description.hpp"
#include "services/relay_station/role_app.hpp"
#include "services/relay_station/station_air.hpp"
#include "services/relay_station/station_discovery.hpp"
#include "services/relay_station/synthetic_load.hpp"
#include "services/relay_station/wake_lag.hpp"
#include "services/relay_station/wire_stats.hpp"

namespace ridanet::station {
namespace {

using kit::ModelClock;
using kit::monotonic_ns;
using relay::TimeNs;

// Wall time within which a joining station's first promise reaches its neighbours (DDS on one
// host delivers in well under a millisecond; 50 ms absorbs a loaded 2-core machine's wake lag).
constexpr double kJoinDelivery_s = 0.05;

std::chrono::steady_clock::time_point steady_at(int64_t monotonic) {
  // steady_clock is CLOCK_MONOTONIC on Linux (libstdc++).
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(monotonic));
}

// The role app as the engine's submitter: a scheduled app at its own due times (before the
// run's end, as the virtual air's source), an asynchronous one on the hold grid.
class AppSubmitter final : public relay::Submitter {
 public:
  AppSubmitter(RoleApp& app, TimeNs start_ns, TimeNs end_ns, TimeNs hold_ns)
      : app_(app), end_ns_(end_ns), hold_ns_(hold_ns), horizon_ns_(start_ns + hold_ns) {}
  TimeNs earliest_submit_ns() const override {
    if (app_.submits() == Submits::scheduled) {
      const TimeNs t = app_.next_due_ns();
      return t < end_ns_ ? t : relay::kNever;
    }
    return horizon_ns_ <= end_ns_ ? horizon_ns_ : relay::kNever;
  }
  void submit_due(TimeNs at_ns, relay::Station& engine) override {
    app_.poll(at_ns, engine);
    if (app_.submits() == Submits::asynchronous) horizon_ns_ = at_ns + hold_ns_;
  }
  relay::Direction direction() const override { return app_.submit_direction(); }
  std::size_t min_payload_octets() const override {
    return app_.submits() == Submits::scheduled ? app_.next_min_payload_octets() : 0;
  }

 private:
  RoleApp& app_;
  TimeNs end_ns_;
  TimeNs hold_ns_;
  TimeNs horizon_ns_;
};

}  // namespace

struct StationHost::Impl {
  // One hosted station: its air, its engine under conservative synchronisation, its role at
  // the end of the string.
  struct Hosted final : relay::StationSink {
    relay::StationConfig cfg;
    std::shared_ptr<bus::Participant> participant;  // own, or the process's shared one
    std::unique_ptr<StationAir> air;
    bus::Writer<StationStats> stats;
    std::unique_ptr<RoleApp> app;  // none for a relay in the middle
    std::unique_ptr<AppSubmitter> submitter;
    std::unique_ptr<relay::ConservativeStation> sync;
    std::vector<relay::AirFrame> outbox;           // frames of the current step
    std::vector<std::pair<int, bool>> liveliness;  // for the engine, once it runs
    TimeNs max_lag_ns = 0;
    TimeNs watched_decided = std::numeric_limits<TimeNs>::min();
    int64_t watched_since_mono = 0;
    relay::PromiseMessage last;  // the promise it last published

    void transmit(const relay::AirFrame& f) override { outbox.push_back(f); }
    void deliver(relay::Direction d, std::span<const uint8_t> payload, TimeNs arrival) override {
      if (app) app->deliver(d, payload, arrival);
    }
    void event(const relay::StationEvent& e) override {
      if (e.kind == relay::StationEventKind::route_change) {
        if (app) app->on_route_change();
        fmt::print(stderr, "station {}: route change ({}) at {:.3f} s: {} -> {}\n", cfg.index,
                   e.direction == relay::Direction::uplink ? "uplink" : "downlink",
                   static_cast<double>(e.at_ns) * 1e-9, e.route.from_index, e.route.to_index);
      } else if (e.kind == relay::StationEventKind::drop) {
        // The reason stays the line's last word (deploy/bench/scale.sh counts by it).
        fmt::print(stderr, "station {}: dropped a payload ({}) at {:.3f} s: {}\n", cfg.index,
                   describe_payload(e.direction, e.payload), static_cast<double>(e.at_ns) * 1e-9,
                   relay::drop_reason_name(e.reason));
      }
    }
    // The model time its numbers are as of: what it has decided (its end once finished).
    TimeNs model_time() const {
      if (!sync) return 0;
      return sync->finished() ? sync->end_ns() : std::max<TimeNs>(0, sync->decided_ns());
    }
    StationStats make_stats() const {
      const uint32_t heard = air->neighbours_heard();
      const auto report_ns = static_cast<uint64_t>(monotonic_ns());
      if (!sync) {
        StationStats s = to_station_stats(cfg, relay::StationCounters{}, heard, report_ns);
        s.next_hop = kNoNextHop;
        return s;
      }
      const TimeNs t = model_time();
      StationStats s = to_station_stats(cfg, sync->engine().counters(t), heard, report_ns);
      const auto& c = sync->counters();
      s.model_time_ns = static_cast<uint64_t>(t);
      s.finished = sync->finished();
      s.max_lag_ns = static_cast<uint64_t>(max_lag_ns);
      s.promises_sent = c.promise_messages;
      s.air_frames_sent = c.frames_sent;
      s.promise_violations = c.promise_violations;
      s.promise_voids = static_cast<uint32_t>(c.voids.size());
      s.frames_in_void = c.frames_in_void;
      s.frames_deaf = c.frames_deaf;
      s.acks_assumed = c.acks_assumed;
      if (!c.voids.empty()) {
        s.void_from_ns = static_cast<uint64_t>(std::max<TimeNs>(0, c.voids.back().from_ns));
        s.void_to_ns = static_cast<uint64_t>(std::max<TimeNs>(0, c.voids.back().to_ns));
      }
      return s;
    }
  };

  relay::Scenario scenario;
  HostOptions opt;
  std::vector<std::unique_ptr<Hosted>> stations;
  Doorbell bell;
  std::unique_ptr<kit::RunFollower> follower;  // on the first station's participant
  std::atomic<bool> stop{false};
  WakeLag lag;
  PaceStep step{0};         // set once the run's time scale is known
  TimeNs ask_delay_ns = 0;  // model time, likewise
  int exit_code = 0;

  static constexpr int64_t kRefusalLinger_ns = 1'000'000'000;
  // A neighbour on another firmware: its frames cannot be read as this station's, so the
  // string is refused rather than run with nonsense on its air (exit 2).
  bool firmware_refused() {
    for (auto& h : stations) {
      const auto m = h->air->firmware_mismatch();
      if (!m) continue;
      fmt::print(stderr,
                 "ridanet-relay: station {} runs firmware {} but its neighbour {} runs {}: one "
                 "string runs one firmware; start every relay with the same --firmware "
                 "(ridanet up --firmware passes one to all)\n",
                 h->cfg.index, relay::firmware_name(h->cfg.firmware), m->neighbour,
                 relay::firmware_name(m->firmware));
      exit_code = 2;
      // Stay on the air a moment longer, so the neighbour that has not heard this station yet
      // does (and refuses too) rather than waiting for a start that will not come.
      const int64_t until = monotonic_ns() + kRefusalLinger_ns;
      for (auto& other : stations) other->air->keepalive_now(monotonic_ns());
      while (!stop && monotonic_ns() < until) {
        write_keepalives(monotonic_ns());
        bell.wait_until(steady_at(until));
      }
      return true;
    }
    return false;
  }

  std::unique_ptr<RoleApp> make_app(const relay::StationConfig& cfg, bus::Participant& p) {
    const bool bha = cfg.role == relay::StationRole::bha;
    const bool surface = cfg.role == relay::StationRole::surface;
    switch (opt.source) {
      case Source::none:
        return nullptr;
      case Source::synthetic: {
        if (bha) return std::make_unique<SyntheticLoadBha>(opt.stream, opt.saturate_packets);
        if (!surface) return nullptr;
        const double loss_timeout_s = std::max(
            opt.loss_timeout_s, opt.loss_timeout_per_hop_s * static_cast<double>(cfg.index));
        return std::make_unique<SyntheticLoadSurface>(p, opt.stream, loss_timeout_s,
                                                      opt.saturate_packets);
      }
      case Source::capsule: {
        if (bha) return std::make_unique<BhaBridge>(p, opt.bridge, bell);
        if (!surface) return nullptr;
        std::function<void(const DeliveredImu&)> log;
        if (!opt.delivered_log_path.empty()) {
          // The surface's own record of what it delivered, for `ridanet verify`.
          auto w = std::make_shared<bha::SampleLogWriter>(opt.delivered_log_path);
          log = [w](const DeliveredImu& d) { w->append(d); };
        }
        return std::make_unique<SurfaceBridge>(p, opt.surface, bell, std::move(log));
      }
    }
    return nullptr;
  }

  void setup(std::vector<relay::StationConfig> hosted) {
    std::shared_ptr<bus::Participant> shared;
    // Cyclone's participants of one domain in a process share its configuration, so they all
    // get the process's scope; Fast's each have their own.
    const bool one_scope = opt.shared_participant || opt.vendor == bus::Vendor::cyclonedds;
    const auto common_scope = process_scope(hosted);
    for (auto& cfg : hosted) {
      cfg.ack_decision_extra_ns = 0;  // promises, not slack, make decisions exact
      auto h = std::make_unique<Hosted>();
      h->cfg = std::move(cfg);
      if (!opt.shared_participant || !shared)
        h->participant = bus::Participant::create(opt.vendor, opt.domain, opt.profile,
                                                  one_scope ? common_scope : station_scope(h->cfg));
      else
        h->participant = shared;
      if (opt.shared_participant) shared = h->participant;
      auto& p = *h->participant;
      h->air = std::make_unique<StationAir>(p, h->cfg, bell);
      h->stats = kit::open_writer(p, topics::station_stats);
      h->app = make_app(h->cfg, p);
      // Run control is the host's, not each station's: one reader per process.
      if (!follower)
        follower = std::make_unique<kit::RunFollower>(p, opt.run_id, [this] { bell.ring(); });
      stations.push_back(std::move(h));
      // Creating a few hundred participants takes seconds: keep the stations made so far alive
      // meanwhile (their readers' neighbours match them as soon as they exist).
      write_keepalives(monotonic_ns());
    }
  }

  void write_keepalives(int64_t mono) {
    for (auto& h : stations) h->air->keepalive_if_due(mono);
  }
  // The sooner of `wake` and the next keep-alive any station owes.
  [[nodiscard]] int64_t keepalive_wake(int64_t wake) const {
    for (const auto& h : stations) wake = std::min(wake, h->air->next_keepalive_mono_ns());
    return wake;
  }

  // Loop thread: liveliness changes go to the engine, or wait for it.
  void collect_liveliness() {
    for (auto& h : stations) {
      auto changes = h->air->take_liveliness_changes();
      h->liveliness.insert(h->liveliness.end(), changes.begin(), changes.end());
    }
  }

  void publish_stats() {
    for (auto& h : stations) {
      h->stats.write(h->make_stats());
      if (h->app) h->app->publish(h->model_time());
    }
  }

  void log_final() {
    lag.log();
    for (auto& h : stations) {
      const auto st = h->make_stats();
      const double t = static_cast<double>(h->model_time()) * 1e-9;
      fmt::print(
          stderr,
          "station {} final at {:.3f} s: tx {} rx_ok {} fcs_err {} acks {} retries {} "
          "cca_fail {} drop_full {} drop_retry {} fwd {} queue {} next_hop {} routes {} "
          "per {:.4f} charge {:.3f} mAh heard {} rx_late {} decisive {} promises {} "
          "frames {} violations {} voids {} max_lag {:.3f} s\n",
          st.station_id, t, st.frames_tx, st.frames_rx_ok, st.frames_rx_fcs_error, st.acks_rx,
          st.retries, st.cca_failures, st.drops_queue_full, st.drops_retry_exhausted, st.forwarded,
          st.queue_depth, static_cast<int64_t>(st.next_hop == UINT32_MAX ? -1 : st.next_hop),
          st.route_changes, st.per_measured, st.charge_used_mah, st.frames_heard, st.frames_rx_late,
          st.frames_rx_late_decisive, st.promises_sent, st.air_frames_sent, st.promise_violations,
          st.promise_voids, static_cast<double>(st.max_lag_ns) * 1e-9);
      if (h->sync) {
        const auto& c = h->sync->counters();
        fmt::print(stderr,
                   "station {} promise-only messages: {} for a need, {} for a waiting "
                   "neighbour, {} unasked (a leap), {} forced (first, keep-alive); {} frames "
                   "not heard (sent in a void), {} not heard (decided while their sender counted "
                   "it gone); {} ACKs assumed (their sender went void)\n",
                   st.station_id, c.messages_for_need, c.messages_for_waiter, c.messages_for_leap,
                   c.messages_forced, c.frames_in_void, c.frames_deaf, c.acks_assumed);
        if (c.promise_violations > 0)
          fmt::print(stderr,
                     "station {} first promise violation: a frame at {:.6f} s under a promise "
                     "of {:.6f} s\n",
                     st.station_id, static_cast<double>(c.first_violation_start_ns) * 1e-9,
                     c.first_violation_promise_ns == relay::kNever
                         ? -1.0
                         : static_cast<double>(c.first_violation_promise_ns) * 1e-9);
      }
      if (h->app) h->app->log_final(h->model_time());
    }
  }

  // A station that rejoins a running string steps only once it has matched its neighbours' air
  // (or waited kRejoinDiscovery for those that are gone): a neighbour not matched is not
  // present, and with none present it would decide ahead of frames still on their way to it
  // (Fast DDS can match a second after the run control is seen; docs/station.md, "Joining a
  // running string"). Meanwhile its keep-alives promise where it may start at the earliest (two
  // join horizons past now), so that a neighbour that counts it present from them is not held
  // back.
  void wait_for_neighbours(const ModelClock& clock) {
    constexpr int64_t kRejoinDiscovery_ns = 5'000'000'000;
    constexpr int64_t kRecheck_ns = 50'000'000;
    const int64_t until = monotonic_ns() + kRejoinDiscovery_ns;
    for (;;) {
      collect_liveliness();
      bool all = true;
      for (auto& h : stations)
        for (const auto& n : h->cfg.neighbours) all = all && h->air->matched(n.index);
      const int64_t mono = monotonic_ns();
      if (all || stop || mono >= until) {
        if (!all && !stop)
          fmt::print(stderr,
                     "ridanet-relay: rejoining without every neighbour matched after {} s\n",
                     kRejoinDiscovery_ns / 1'000'000'000);
        return;
      }
      for (auto& h : stations)
        h->air->set_prestart_ns(std::max<TimeNs>(0, clock.now()) + 2 * relay::kJoinHorizon_ns);
      write_keepalives(mono);
      bell.wait_until(steady_at(std::min(until, mono + kRecheck_ns)));
    }
  }

  // 1. Until the start: report (neighbours heard is what the launcher waits on), keep alive.
  // `late`: the run's epoch lies before this station began waiting for it (a restarted
  // station). Not "the run is running when the clock is first seen": Fast DDS may deliver the
  // run control a second after a restarted station starts looking, and such a station must
  // still join as one (found in the KillMiddle runs on Fast DDS, docs/station.md).
  std::optional<ModelClock> wait_for_start(bool& late) {
    late = false;
    const int64_t looking_since = monotonic_ns();
    if (opt.autostart_after_s >= 0.0)
      return kit::autostart_clock(opt.autostart_after_s, opt.time_scale);
    const auto period = static_cast<int64_t>(opt.stats_period_s * 1e9);
    int64_t next_stats = 0;
    for (;;) {
      if (stop || firmware_refused()) return std::nullopt;
      collect_liveliness();
      const int64_t mono = monotonic_ns();
      if (mono >= next_stats) {
        publish_stats();
        next_stats = mono + period;
      }
      write_keepalives(mono);
      if (follower->stopping()) return std::nullopt;
      if (auto c = follower->clock()) {
        late = c->epoch_ns() < looking_since;
        return c;
      }
      bell.wait_until(steady_at(keepalive_wake(next_stats)));
    }
  }

  // One station's turn: hand in what it heard, decide what the promises allow, publish its
  // frames and the promise it owes.
  // The pace of one hosted station at wall-clock model time `now`: stepped, except where DDS
  // input enters the radio (a bridge stamps it when it polls, so a step would stamp it early).
  [[nodiscard]] TimeNs pace_of(const Hosted& h, TimeNs now) const {
    if (opt.pace == Pace::max) return relay::kNever;
    return steps_for(h).pace_at(now);
  }
  // Up to where it may ask its neighbours for what it waits on: in steps, a decision of the
  // step the wall clock has just entered only once the step is ask_delay old, so the news the
  // neighbours send anyway as they sweep the same step is not asked for (the main job's string:
  // 291 promise-only messages in 20 s asking at once, 24 after 5 ms; BENCHMARKS.md 5g).
  [[nodiscard]] TimeNs ask_of(const Hosted& h, TimeNs now) const {
    const PaceStep s = steps_for(h);
    if (opt.pace == Pace::max || s.step_ns() == 0) return pace_of(h, now);
    return s.pace_at(now - ask_delay_ns);
  }
  [[nodiscard]] PaceStep steps_for(const Hosted& h) const {
    return h.app && h.app->submits() == Submits::asynchronous ? PaceStep(0) : step;
  }

  void turn(Hosted& h, TimeNs now, int64_t mono) {
    const TimeNs pace = pace_of(h, now);
    auto& s = *h.sync;
    for (auto& heard : h.air->take_heard()) {
      if (heard.frame) s.on_frame(*heard.frame);
      s.on_promise(std::move(heard.promise));
    }
    for (auto [idx, up] : h.liveliness) s.set_present(idx, up, std::min(pace, s.end_ns()));
    h.liveliness.clear();
    s.step(pace, ask_of(h, now), h);
    // A non-submitting app (the synthetic surface's ledger) follows what is decided; the
    // source sends nothing at the end instant itself (as the virtual air's).
    if (h.app && h.app->submits() == Submits::none)
      h.app->poll(std::max<TimeNs>(
                      0, std::min(s.decided_ns(),
                                  s.end_ns() == relay::kNever ? relay::kNever : s.end_ns() - 1)),
                  s.engine());
    const bool frames = !h.outbox.empty();
    // Liveliness: asserted when due, a sample only after a long silence (station_air.hpp).
    auto m = s.take_message(frames || h.air->sample_due(mono));
    if (frames) {
      for (std::size_t k = 0; k < h.outbox.size(); ++k) {
        // Every frame carries the promise in force; the last one the new one.
        relay::PromiseMessage carried;
        if (k + 1 == h.outbox.size() && m) {
          carried = *m;
          s.note_attached();
        } else {
          carried = h.last;
        }
        h.air->transmit(h.outbox[k], carried);
      }
      h.outbox.clear();
    } else if (m) {
      h.air->promise(*m);
    } else if (h.air->keepalive_due(mono) && !h.air->assert_liveliness(mono)) {
      // Refused (Fast DDS after a freeze, tests/bus/test_qos_events.cpp): a sample instead.
      m = s.take_message(true);
      if (m) h.air->promise(*m);
    }
    if (m) h.last = *m;
    // How far an overdue decision fell behind the wall clock (pace real), the step's wait
    // included.
    if (opt.pace == Pace::real && s.overdue_ns() != relay::kNever)
      h.max_lag_ns = std::max(h.max_lag_ns, now - s.overdue_ns());
    watchdog(h, mono);
  }

  // A station that waits on the same decision for watchdog_s of wall time names the neighbour
  // whose promise holds it back (deadlock freedom is argued in docs/station.md; this is how a
  // stall would show itself).
  void watchdog(Hosted& h, int64_t mono) {
    const auto& s = *h.sync;
    if (s.own_need_ns() == relay::kNever || s.decided_ns() != h.watched_decided) {
      h.watched_decided = s.decided_ns();
      h.watched_since_mono = mono;
      return;
    }
    if (mono - h.watched_since_mono < static_cast<int64_t>(opt.watchdog_s * 1e9)) return;
    const auto who = s.holding_back();
    fmt::print(stderr,
               "station {}: waiting {:.1f} s (wall) to decide model time {:.6f} s; held back by "
               "neighbour {}\n",
               h.cfg.index, static_cast<double>(mono - h.watched_since_mono) * 1e-9,
               static_cast<double>(s.own_need_ns()) * 1e-9, who ? *who : -1);
    h.watched_since_mono = mono;
  }

  int run() {
    const auto period = static_cast<int64_t>(opt.stats_period_s * 1e9);
    bool late = false;
    const auto start = wait_for_start(late);
    if (!start) return exit_code;
    const ModelClock clock = *start;
    step = PaceStep(static_cast<int64_t>(opt.pace_step_s * clock.scale() * 1e9));
    ask_delay_ns = static_cast<TimeNs>(opt.step_ask_delay_s * clock.scale() * 1e9);
    // Wait for the epoch itself without spinning (the doorbell may ring meanwhile), alive: on a
    // host whose clock is behind the launcher's the epoch lies up to that offset ahead, and
    // a silent lease there would make its neighbours, already running, go ahead without it.
    while (!stop && monotonic_ns() < clock.epoch_ns()) {
      write_keepalives(monotonic_ns());
      bell.wait_until(steady_at(keepalive_wake(clock.epoch_ns())));
    }
    if (stop) return 0;
    // Every station of a run starts at model time 0. A restarted one joins two join horizons
    // and a delivery margin past where the run is now: its neighbours, promising no further
    // than two horizons past what they decided while it was absent (relay/promise.hpp), hear
    // its first promise before they decide that far, so no promise they published lies after
    // its first frame.
    if (late) wait_for_neighbours(clock);
    const auto join_margin_ns = static_cast<TimeNs>(kJoinDelivery_s * clock.scale() * 1e9);
    const TimeNs t0 =
        late ? std::max<TimeNs>(0, clock.now()) + 2 * relay::kJoinHorizon_ns + join_margin_ns : 0;
    if (late)
      fmt::print(stderr, "ridanet-relay: joining the running string at model time {:.3f} s\n",
                 static_cast<double>(t0) * 1e-9);
    double duration_s = opt.autostart_after_s >= 0.0 ? opt.duration_s : 0.0;
    if (opt.autostart_after_s < 0.0)
      if (auto rc = follower->latest()) duration_s = rc->duration_s;
    const TimeNs end = duration_s > 0 ? static_cast<TimeNs>(duration_s * 1e9) : relay::kNever;
    const auto hold = static_cast<TimeNs>(opt.async_hold_s * 1e9);
    for (auto& h : stations) {
      if (h->app) {
        h->app->start(t0);
        if (h->app->submits() != Submits::none)
          h->submitter = std::make_unique<AppSubmitter>(*h->app, t0, end, hold);
      }
      // A dead neighbour reaches the route table one liveliness lease (in model time) after
      // its last promise, as DDS would tell a real-time string.
      const auto lease_ns = static_cast<TimeNs>(
          std::chrono::duration<double>(topics::kStationLease).count() * clock.scale() * 1e9);
      h->sync = std::make_unique<relay::ConservativeStation>(h->cfg, t0, end, h->submitter.get(),
                                                             lease_ns);
      if (h->app) h->app->attach(h->sync->engine(), t0, end);
      // Discovery before the start: every neighbour the launcher saw matched is present.
      for (const auto& n : h->cfg.neighbours)
        if (h->air->matched(n.index)) h->sync->set_present(n.index, true, t0);
      // One that was not (a relay not yet in a growing string's hole) is no route until it is:
      // frames offered to it would be lost unanswered.
      for (const auto& n : h->cfg.neighbours)
        if (!h->air->matched(n.index)) h->sync->set_absent_at_start(n.index, t0);
    }
    int64_t next_stats = monotonic_ns();
    bool all_finished_reported = false;
    // 2. Run.
    for (;;) {
      const int64_t mono = monotonic_ns();
      collect_liveliness();
      if (stop || follower->stopping()) break;
      if (firmware_refused()) return exit_code;
      for (auto& h : stations) {
        const int64_t at = monotonic_ns();
        turn(*h, clock.model_at(at), at);
      }
      bool all_finished = true;
      for (auto& h : stations) all_finished = all_finished && h->sync->finished();
      if (mono >= next_stats || (all_finished && !all_finished_reported)) {
        publish_stats();
        next_stats = mono + period;
        if (all_finished && !all_finished_reported) {
          all_finished_reported = true;
          log_final();
          if (opt.autostart_after_s >= 0.0) return 0;
        }
      }
      // Next wake: a doorbell (frames, promises, run control) or, at pace real, the wall
      // clock reaching the next decision that waits only for it; the stats and keep-alives.
      int64_t wake = next_stats;
      const TimeNs now_model = clock.model_at(mono);
      for (auto& h : stations) {
        wake = std::min(wake, h->air->next_keepalive_mono_ns());
        wake = std::min(wake, h->air->next_liveliness_check_mono_ns());
        if (opt.pace == Pace::real && !h->sync->finished()) {
          TimeNs t = h->sync->engine().next_event_ns();
          if (h->submitter) t = std::min(t, h->submitter->earliest_submit_ns());
          if (end != relay::kNever) t = std::min(t, end);
          const PaceStep s = steps_for(*h);
          const TimeNs pace = s.pace_at(now_model);
          if (t != relay::kNever) t = s.decidable_from(t);
          if (t != relay::kNever && t > pace) wake = std::min(wake, clock.monotonic_for(t));
          // A need held back at this step's start is announced once the delay is over.
          if (ask_delay_ns > 0 && s.step_ns() > 0 && pace + ask_delay_ns > now_model)
            wake = std::min(wake, clock.monotonic_for(pace + ask_delay_ns));
        }
      }
      const bool rung = bell.wait_until(steady_at(wake));
      if (!rung && wake > mono) lag.add(monotonic_ns() - wake);
    }
    // 3. Final report: the state at the end (or at the stop), repeated until the launcher
    // ends us, so a late reader still gets it (keep-last 1, reliable) — or until it is gone
    // (a process another launcher started, on a host of a string across hosts).
    publish_stats();
    if (!all_finished_reported) log_final();
    while (!stop && !follower->launcher_gone()) {
      bell.wait_until(steady_at(monotonic_ns() + period));
      if (!stop) publish_stats();
    }
    return 0;
  }
};

StationHost::StationHost(const relay::Scenario& scenario, std::vector<relay::StationConfig> hosted,
                         HostOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->scenario = scenario;
  impl_->opt = std::move(options);
  impl_->setup(std::move(hosted));
}

StationHost::~StationHost() = default;

int StationHost::run() {
  return impl_->run();
}

void StationHost::request_stop() {
  impl_->stop = true;
  impl_->bell.ring();
}

}  // namespace ridanet::station
