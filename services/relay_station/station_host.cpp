#include "services/relay_station/station_host.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

#include "relay/imu_packet.hpp"
#include "relay/station.hpp"
#include "relay/stream_accounting.hpp"
#include "services/bus/participant.hpp"
#include "services/relay_station/model_clock.hpp"
#include "services/relay_station/motor_command_codec.hpp"
#include "services/relay_station/wire_stats.hpp"
#include "services/topics.hpp"

namespace ridanet::station {
namespace {

using relay::TimeNs;
using SteadyNs = std::chrono::steady_clock::time_point;

SteadyNs steady_at(int64_t monotonic) {
  // steady_clock is CLOCK_MONOTONIC on Linux (libstdc++).
  return SteadyNs(std::chrono::nanoseconds(monotonic));
}

constexpr double kGaussToMicrotesla = 100.0;  // 1 G = 1e-4 T

// HostOptions::ack_slack_real_s in model time (its comment gives the rule).
TimeNs ack_slack_model_ns(double slack_real_s, double time_scale) {
  constexpr double kAutoSlack_s = 0.005;
  if (slack_real_s >= 0.0) return static_cast<TimeNs>(slack_real_s * 1e9 * time_scale);
  return time_scale < 1.0 ? 0 : static_cast<TimeNs>(kAutoSlack_s * 1e9 * time_scale);
}

}  // namespace

struct StationHost::Impl {
  struct Hosted;

  // A match or liveliness change of one air writer, as a DDS thread saw it.
  struct WriterEvent {
    bus::EndpointHandle writer;
    int32_t match_change = 0;  // +1 matched, -1 unmatched
    int32_t alive_change = 0;  // +1 became alive, -1 no longer alive (lost or unmatched)
  };
  // What the loop thread knows of one air writer. station < 0: not resolved yet (the vendor
  // may learn the writer's partition after the first event about it).
  struct WriterSeen {
    int station = -1;
    bool matched = false;
    bool alive = false;
  };

  relay::Scenario scenario;
  HostOptions opt;
  std::vector<std::unique_ptr<Hosted>> stations;
  std::mutex mu;
  std::condition_variable cv;
  std::optional<RunControl> control;       // latest for our run id
  bus::Reader<RunControl> control_reader;  // on the first hosted station's participant
  ModelClock clock;
  bool running = false;

  struct Hosted final : relay::StationSink {
    Impl* host = nullptr;
    relay::StationConfig cfg;
    std::unique_ptr<relay::Station> engine;
    std::shared_ptr<bus::Participant> participant;  // own, or the process's shared one
    bus::Writer<RadioFrame> air;
    // One reader over every neighbour's partition (air.J for each J heard): a reader per
    // neighbour made ~35 endpoints per station, and discovery of 200+ stations spent its time
    // on them. Which neighbour a match or liveliness event is about comes from the writer's
    // partition (WriterSeen below).
    std::unique_ptr<bus::Reader<RadioFrame>> ear;
    bus::Writer<StationStats> stats;
    uint32_t frame_counter = 0;
    // Filled by DDS threads under host->mu.
    std::vector<relay::AirFrame> inbox;
    std::vector<WriterEvent> writer_events;
    std::vector<MotorCommand> downlink_inbox;
    // Loop thread only: every air writer the ear matched, by handle, and the neighbour state
    // they add up to.
    std::map<bus::EndpointHandle, WriterSeen> writers;
    std::map<int, bool> alive_reported;  // neighbour -> last liveliness given to the engine
    std::vector<std::pair<int, bool>> alive_events;  // for the engine, once it runs
    uint32_t neighbours_heard = 0;
    std::size_t unresolved = 0;  // writers whose station is not known yet
    // Surface.
    std::unique_ptr<relay::SyntheticSource> replica;
    std::unique_ptr<relay::StreamAccounting> accounting;
    bus::Writer<ridanet::StreamStats> stream_stats;
    bus::Writer<DeliveredImu> imu_out;
    bus::Reader<MotorCommand> cmd_in;
    // BHA.
    std::unique_ptr<relay::SyntheticSource> source;
    bus::Writer<MotorCommand> cmd_out;
    uint64_t route_changes = 0;

    // Real time of the last write on air (frames and keep-alives).
    int64_t last_air_write_mono = 0;

    // An empty frame (airtime 0: never a radio frame; receivers drop it before the engine)
    // that asserts the air writer's liveliness, which is manual by topic (services/topics.hpp):
    // a station that writes nothing for a lease is not alive to its neighbours. Writing is
    // also what brings a writer declared not alive back with both vendors (with automatic
    // liveliness a Cyclone 0.10 reader did not: measured, not within 12 s after SIGCONT of a
    // stopped idle writer, while a Fast reader recovered in 1 ms).
    void write_keepalive(int64_t mono) {
      RadioFrame r;
      r.station_id = static_cast<uint32_t>(cfg.index);
      r.frame_counter = frame_counter;
      air.write(r);
      last_air_write_mono = mono;
    }

    void transmit(const relay::AirFrame& f) override {
      last_air_write_mono = monotonic_ns();
      RadioFrame r;
      r.station_id = static_cast<uint32_t>(cfg.index);
      r.frame_counter = frame_counter++;
      r.tx_start_ns = static_cast<uint64_t>(f.start_ns);
      r.airtime_ns = static_cast<uint64_t>(f.airtime_ns);
      r.tx_power_dbm = static_cast<float>(f.tx_power_dbm);
      r.channel = static_cast<uint8_t>(f.channel);
      r.psdu = f.psdu;
      air.write(r);
    }

    void deliver(relay::Direction d, std::span<const uint8_t> payload, TimeNs arrival) override {
      if (d == relay::Direction::downlink) {
        if (auto c = decode_motor_command(payload); c && cmd_out) cmd_out.write(*c);
        return;
      }
      if (!accounting) return;
      accounting->on_received(payload, arrival);
      const auto pkt = relay::decode_imu_packet(payload);
      if (!pkt.ok() || !imu_out) return;
      for (std::size_t i = 0; i < pkt.packet.samples.size(); ++i) {
        const auto& s = pkt.packet.samples[i];
        DeliveredImu out;
        out.capsule_id = pkt.packet.stream_id;
        out.sample.capsule_id = pkt.packet.stream_id;
        out.sample.sequence_number = pkt.packet.first_sample_index + static_cast<uint32_t>(i);
        out.sample.sample_time_ns =
            static_cast<uint64_t>(replica->sample_time_ns(out.sample.sequence_number));
        out.sample.gyro_radps = s.gyro_radps;
        out.sample.accel_mps2 = s.accel_mps2;
        for (int k = 0; k < 3; ++k) out.sample.mag_ut[k] = s.mag_gauss[k] * kGaussToMicrotesla;
        out.arrival_time_ns = static_cast<uint64_t>(arrival);
        out.status = IntegrityStatus::INTEGRITY_OK;
        imu_out.write(out);
      }
    }

    void event(const relay::StationEvent& e) override {
      if (e.kind == relay::StationEventKind::route_change) {
        ++route_changes;
        fmt::print(stderr, "station {}: route change ({}) at {:.3f} s: {} -> {}\n", cfg.index,
                   e.direction == relay::Direction::uplink ? "uplink" : "downlink",
                   static_cast<double>(e.at_ns) * 1e-9, e.route.from_index, e.route.to_index);
      } else if (e.kind == relay::StationEventKind::drop) {
        fmt::print(stderr, "station {}: dropped a payload at {:.3f} s: {}\n", cfg.index,
                   static_cast<double>(e.at_ns) * 1e-9, relay::drop_reason_name(e.reason));
      }
    }

    // The station whose air.K partition writer `w` writes in (-1: not known yet, -2: not a
    // neighbour of ours, which the reader's partitions rule out).
    int station_of(const bus::EndpointHandle& w) {
      const auto parts = ear->publication_partitions(w);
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
        for (const auto& n : cfg.neighbours)
          if (n.index == k) return k;
      }
      return -2;
    }

    // Folds the DDS threads' events into per-writer state, then per-neighbour state: a
    // neighbour is heard while one of its writers matches, alive while one is alive (a
    // restarted station has a new writer; the old one is not alive until its participant's
    // lease ends). Liveliness transitions go to alive_events for the engine.
    void apply_writer_events(const std::vector<WriterEvent>& events) {
      if (!ear) return;
      bool changed = !events.empty();
      for (const auto& e : events) {
        auto& w = writers[e.writer];
        if (e.match_change > 0) w.matched = true;
        if (e.match_change < 0) w.matched = false;
        if (e.alive_change > 0) w.alive = true;
        if (e.alive_change < 0) w.alive = false;
      }
      if (!changed && unresolved == 0) return;
      for (auto& [handle, w] : writers) {
        if (w.station != -1) continue;
        w.station = station_of(handle);
        changed = changed || w.station != -1;
      }
      if (!changed) return;
      std::map<int, std::pair<bool, bool>> state;  // neighbour -> (matched, alive)
      for (auto it = writers.begin(); it != writers.end();) {
        const auto& w = it->second;
        if (w.station >= 0) {
          auto& st = state[w.station];
          st.first = st.first || w.matched;
          st.second = st.second || w.alive;
        }
        // Gone for good: unmatched and not alive (the bus remembers its partitions, if they
        // were ever known).
        it = (!w.matched && !w.alive) ? writers.erase(it) : std::next(it);
      }
      unresolved = 0;
      for (const auto& [handle, w] : writers) unresolved += w.station == -1 ? 1 : 0;
      neighbours_heard = 0;
      for (const auto& n : cfg.neighbours) {
        const auto it = state.find(n.index);
        const bool matched = it != state.end() && it->second.first;
        const bool alive = it != state.end() && it->second.second;
        neighbours_heard += matched ? 1 : 0;
        // Like one reader per neighbour: nothing until it was first alive, then every change.
        const auto rep = alive_reported.find(n.index);
        if ((rep == alive_reported.end() && alive) ||
            (rep != alive_reported.end() && rep->second != alive)) {
          if (rep != alive_reported.end())
            fmt::print(stderr, "station {}: neighbour {} {} (DDS liveliness)\n", cfg.index, n.index,
                       alive ? "alive again" : "not alive");
          alive_reported[n.index] = alive;
          alive_events.emplace_back(n.index, alive);
        }
      }
    }

    StationStats make_stats(TimeNs model_now) const {
      const uint32_t heard = neighbours_heard;
      const auto report_ns = static_cast<uint64_t>(monotonic_ns());
      if (!engine) {
        StationStats s = to_station_stats(cfg, relay::StationCounters{}, heard, report_ns);
        s.next_hop = kNoNextHop;
        return s;
      }
      return to_station_stats(cfg, engine->counters(model_now), heard, report_ns);
    }
  };

  void setup(std::vector<relay::StationConfig> hosted) {
    std::shared_ptr<bus::Participant> shared;
    for (auto& cfg : hosted) {
      // Slack in model time at the run's time scale (ridanet up passes --time-scale; a
      // run-control start with another scale only changes how much real lag it covers).
      cfg.ack_decision_extra_ns = ack_slack_model_ns(opt.ack_slack_real_s, opt.time_scale);
      auto h = std::make_unique<Hosted>();
      h->host = this;
      h->cfg = std::move(cfg);
      if (!opt.shared_participant || !shared)
        h->participant = bus::Participant::create(opt.vendor, opt.domain);
      else
        h->participant = shared;
      if (opt.shared_participant) shared = h->participant;
      auto& p = *h->participant;
      h->air = p.writer<RadioFrame>(
          topics::kAir, topics::air_qos().in_partitions({topics::air_partition(h->cfg.index)}));
      std::vector<std::string> heard;
      for (const auto& n : h->cfg.neighbours) heard.push_back(topics::air_partition(n.index));
      Hosted* self = h.get();
      if (!heard.empty()) {
        bus::Reader<RadioFrame>::Handlers hs;
        hs.on_data = [this, self](const RadioFrame& f, const bus::SampleInfo&) {
          if (f.airtime_ns == 0) return;  // a keep-alive (write_keepalive), not a frame
          relay::AirFrame a;
          a.station = static_cast<int>(f.station_id);
          a.start_ns = static_cast<TimeNs>(f.tx_start_ns);
          a.airtime_ns = static_cast<TimeNs>(f.airtime_ns);
          a.tx_power_dbm = f.tx_power_dbm;
          a.channel = f.channel;
          a.psdu = f.psdu;
          {
            std::lock_guard lk(mu);
            self->inbox.push_back(std::move(a));
          }
          cv.notify_one();
        };
        // Resolved to a station on the loop thread (process_writer_events), not here: the
        // vendor's partition lookup must not run on its own listener thread.
        auto note = [this, self](const bus::EndpointHandle& w, int32_t match, int32_t alive) {
          {
            std::lock_guard lk(mu);
            self->writer_events.push_back({w, match, alive});
          }
          cv.notify_one();
        };
        hs.on_match = [note](const bus::MatchStatus& s) {
          note(s.last_handle, s.current_count_change, 0);
        };
        hs.on_liveliness = [note](const bus::LivelinessStatus& s) {
          note(s.last_publication_handle, 0, s.alive_count_change);
        };
        // In place before the reader exists: local writers match while it is created.
        h->ear = std::make_unique<bus::Reader<RadioFrame>>(p.reader<RadioFrame>(
            topics::kAir, topics::air_qos().in_partitions(heard), std::move(hs)));
      }
      h->stats = p.writer<StationStats>(topics::kStationStats, topics::stats_qos());
      // Run control is the host's, not each station's: one reader per process (on the first
      // station's participant) obeys it for all the stations it hosts.
      if (!control_reader) {
        control_reader = p.reader<RunControl>(topics::kRunControl, topics::run_control_qos());
        control_reader.on_data([this](const RunControl& c, const bus::SampleInfo&) {
          if (c.run_id != opt.run_id) return;
          {
            std::lock_guard lk(mu);
            control = c;
          }
          cv.notify_all();
        });
      }
      if (h->cfg.role == relay::StationRole::surface) {
        h->stream_stats = p.writer<ridanet::StreamStats>(topics::kStreamStats, topics::stats_qos());
        h->imu_out = p.writer<DeliveredImu>(topics::kSurfaceImu, topics::sensor_qos());
        h->cmd_in = p.reader<MotorCommand>(topics::kSurfaceMotorCmd, topics::command_qos());
        h->cmd_in.on_data([this, self](const MotorCommand& c, const bus::SampleInfo&) {
          {
            std::lock_guard lk(mu);
            self->downlink_inbox.push_back(c);
          }
          cv.notify_one();
        });
      }
      if (h->cfg.role == relay::StationRole::bha)
        h->cmd_out = p.writer<MotorCommand>(topics::kBhaMotorCmd, topics::command_qos());
      stations.push_back(std::move(h));
      // Creating a few hundred participants takes seconds: keep the stations made so far alive
      // meanwhile (their readers' neighbours match them as soon as they exist).
      write_keepalives(monotonic_ns());
    }
  }

  // A station silent on air for a third of its liveliness lease writes a keep-alive.
  static constexpr int64_t kKeepaliveAfterNs =
      std::chrono::nanoseconds(topics::kStationLease).count() / 3;

  void write_keepalives(int64_t mono) {
    for (auto& h : stations)
      if (mono - h->last_air_write_mono >= kKeepaliveAfterNs) h->write_keepalive(mono);
  }

  // Loop thread: the match and liveliness events the DDS threads queued, per station.
  void process_writer_events() {
    std::vector<std::vector<WriterEvent>> events(stations.size());
    {
      std::lock_guard lk(mu);
      for (std::size_t i = 0; i < stations.size(); ++i) events[i].swap(stations[i]->writer_events);
    }
    for (std::size_t i = 0; i < stations.size(); ++i) stations[i]->apply_writer_events(events[i]);
  }

  void start_engines(TimeNs model_now) {
    for (auto& h : stations) {
      h->engine = std::make_unique<relay::Station>(h->cfg, model_now);
      if (!opt.synthetic_source) continue;
      auto params = opt.stream;
      params.epoch_ns = 0;
      if (h->cfg.role == relay::StationRole::bha) {
        h->source = std::make_unique<relay::SyntheticSource>(params);
        // A restarted BHA resumes the schedule where model time is now.
        while (h->source->next_ready_ns() < model_now) h->source->take();
      }
      if (h->cfg.role == relay::StationRole::surface) {
        h->replica = std::make_unique<relay::SyntheticSource>(params);
        auto* rep = h->replica.get();
        const double loss_timeout_s = std::max(
            opt.loss_timeout_s, opt.loss_timeout_per_hop_s * static_cast<double>(h->cfg.index));
        h->accounting = std::make_unique<relay::StreamAccounting>(
            params.stream_id, static_cast<TimeNs>(loss_timeout_s * 1e9),
            [rep](uint32_t seq) { return rep->packet_bytes(seq); });
        fmt::print(stderr, "station {}: stream loss timeout {:.1f} s (model)\n", h->cfg.index,
                   loss_timeout_s);
      }
    }
  }

  void publish_stats(TimeNs model_now) {
    for (auto& h : stations) {
      h->stats.write(h->make_stats(model_now));
      if (h->accounting) {
        const double interval_s =
            static_cast<double>(h->replica->samples_per_packet()) / opt.stream.sample_rate_hz;
        StreamReportContext ctx;
        ctx.stream_id = opt.stream.stream_id;
        ctx.report_time_ns = static_cast<uint64_t>(model_now);
        ctx.offered_bps = static_cast<double>(h->replica->packet_octets() * 8) / interval_s;
        ctx.route_changes = static_cast<uint32_t>(h->route_changes);
        const auto out = to_stream_stats(h->accounting->stats(model_now), ctx);
        h->stream_stats.write(out);
      }
    }
  }

  std::atomic<bool> stop{false};

  // How late the loop woke for its own deadlines (timer expiry to running again): with the DDS
  // delivery it is what a frame's lateness is made of (docs/station.md, "Settlement").
  struct WakeLag {
    static constexpr int64_t kBin_ns = 10'000;  // 10 us bins up to 50 ms, then one overflow bin
    std::vector<uint64_t> bins = std::vector<uint64_t>(5001, 0);
    uint64_t count = 0;
    int64_t max_ns = 0;
    void add(int64_t ns) {
      ++count;
      max_ns = std::max(max_ns, ns);
      bins[static_cast<std::size_t>(std::clamp<int64_t>(ns / kBin_ns, 0, 5000))]++;
    }
    [[nodiscard]] double quantile_us(double q) const {
      const auto target = static_cast<uint64_t>(q * static_cast<double>(count));
      uint64_t seen = 0;
      for (std::size_t i = 0; i < bins.size(); ++i) {
        seen += bins[i];
        if (seen > target) return static_cast<double>((i + 1) * kBin_ns) * 1e-3;
      }
      return static_cast<double>(max_ns) * 1e-3;
    }
  } lag;

  // One line per station for the run folder's log (the same numbers go out on sim/).
  void log_final(TimeNs model_now) {
    fmt::print(stderr,
               "host wake lag: {} timed wakes, p50 < {:.0f} us, p99 < {:.0f} us, max {:.0f} us\n",
               lag.count, lag.quantile_us(0.5), lag.quantile_us(0.99),
               static_cast<double>(lag.max_ns) * 1e-3);
    for (auto& h : stations) {
      const auto st = h->make_stats(model_now);
      fmt::print(stderr,
                 "station {} final at {:.3f} s: tx {} rx_ok {} fcs_err {} acks {} retries {} "
                 "cca_fail {} drop_full {} drop_retry {} fwd {} queue {} next_hop {} routes {} "
                 "per {:.4f} charge {:.3f} mAh heard {} rx_late {} decisive {}\n",
                 st.station_id, static_cast<double>(model_now) * 1e-9, st.frames_tx,
                 st.frames_rx_ok, st.frames_rx_fcs_error, st.acks_rx, st.retries, st.cca_failures,
                 st.drops_queue_full, st.drops_retry_exhausted, st.forwarded, st.queue_depth,
                 static_cast<int64_t>(st.next_hop == UINT32_MAX ? -1 : st.next_hop),
                 st.route_changes, st.per_measured, st.charge_used_mah, st.frames_heard,
                 st.frames_rx_late, st.frames_rx_late_decisive);
      if (h->accounting) {
        const auto a = h->accounting->stats(model_now);
        fmt::print(stderr,
                   "stream {}: sent {} delivered {} missing {} in_flight {} corrupted_detected {} "
                   "undetected {} duplicates {} goodput {:.1f} b/s latency p50 {:.2f} p99 {:.2f} "
                   "max {:.2f} ms\n",
                   opt.stream.stream_id, a.sent, a.delivered, a.missing, a.in_flight,
                   a.corrupted_detected, a.undetected_corrupted, a.duplicates, a.goodput_bps,
                   a.latency.p50_ms, a.latency.p99_ms, a.latency.max_ms);
      }
    }
  }

  int run() {
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(opt.stats_period_s * 1e9));
    // 1. Wait for the start: run control from the launcher, or autostart.
    double duration_s = opt.duration_s;
    if (opt.autostart_after_s >= 0.0) {
      clock = ModelClock(monotonic_ns() + static_cast<int64_t>(opt.autostart_after_s * 1e9),
                         opt.time_scale);
    } else {
      const std::chrono::nanoseconds keepalive_period(kKeepaliveAfterNs);
      int64_t next_wait_stats = 0;
      for (;;) {
        if (stop) return 0;
        // neighbours_heard, which the launcher waits on, is as fresh as each report.
        process_writer_events();
        if (monotonic_ns() >= next_wait_stats) {
          publish_stats(0);
          next_wait_stats = monotonic_ns() + period.count();
        }
        write_keepalives(monotonic_ns());
        std::unique_lock lk(mu);
        cv.wait_for(lk, std::min<std::chrono::nanoseconds>(period, keepalive_period),
                    [&] { return stop || (control && control->state != RunState::RUN_WAITING); });
        if (control && control->state == RunState::RUN_RUNNING) {
          clock = ModelClock(static_cast<int64_t>(control->start_time_ns), control->time_scale);
          duration_s = 0.0;  // the launcher says when to stop
          break;
        }
        if (control && control->state == RunState::RUN_STOPPING) return 0;
      }
    }
    // Wait for the epoch itself without spinning.
    {
      std::unique_lock lk(mu);
      cv.wait_until(lk, steady_at(clock.epoch_ns()), [&] { return stop.load(); });
    }
    start_engines(std::max<TimeNs>(0, clock.now()));
    const auto guard_real = static_cast<int64_t>(opt.guard_real_s * 1e9);
    int64_t next_stats = monotonic_ns();
    const int64_t end_mono =
        duration_s > 0 ? clock.monotonic_for(static_cast<TimeNs>(duration_s * 1e9)) : INT64_MAX;
    TimeNs model_now = 0;
    // 2. Run.
    for (;;) {
      const int64_t mono = monotonic_ns();
      model_now = clock.model_at(mono);
      const TimeNs settled = clock.model_at(mono - guard_real);
      std::vector<std::vector<relay::AirFrame>> heard(stations.size());
      std::vector<std::vector<std::pair<int, bool>>> alive(stations.size());
      std::vector<std::vector<MotorCommand>> cmds(stations.size());
      bool stopping = false;
      process_writer_events();
      for (std::size_t i = 0; i < stations.size(); ++i) alive[i].swap(stations[i]->alive_events);
      {
        std::lock_guard lk(mu);
        for (std::size_t i = 0; i < stations.size(); ++i) {
          heard[i].swap(stations[i]->inbox);
          cmds[i].swap(stations[i]->downlink_inbox);
        }
        stopping = control && control->state == RunState::RUN_STOPPING;
      }
      if (stop || stopping || mono >= end_mono) break;
      for (std::size_t i = 0; i < stations.size(); ++i) {
        auto& h = *stations[i];
        for (auto& f : heard[i]) h.engine->on_frame_heard(f);
        for (auto [idx, up] : alive[i]) h.engine->set_neighbour_alive(idx, up, model_now);
        for (auto& c : cmds[i]) h.engine->submit_downlink(model_now, encode_motor_command(c));
        // A packet enters the radio at its ready time, as in the virtual air, not when this
        // loop woke: the loop's lag must not add to the latency the surface measures.
        if (h.source)
          while (auto pkt = h.source->poll(model_now))
            h.engine->submit_uplink(pkt->ready_ns, std::move(pkt->bytes));
        if (h.replica)
          while (h.replica->next_ready_ns() <= model_now) {
            const auto seq = h.replica->next_sequence();
            h.accounting->on_sent(seq, h.replica->ready_ns(seq));
            h.replica->take();
          }
        h.engine->advance(model_now, settled, h);
      }
      if (mono >= next_stats) {
        publish_stats(model_now);
        next_stats = mono + period.count();
      }
      write_keepalives(monotonic_ns());
      // Next wake: the earliest engine event (plus the guard when it waits for the air), the
      // next source packet, the next stats report, the end of the run.
      int64_t wake = std::min(next_stats, end_mono);
      for (auto& h : stations) {
        wake = std::min(wake, h->last_air_write_mono + kKeepaliveAfterNs);
        // The model instant the next decision may be taken at (an ACK timeout waits its slack
        // too), then the guard in real time for decisions that wait for the air.
        const TimeNs t = h->engine->next_decision_ns();
        if (t != relay::kNever)
          wake = std::min(wake, clock.monotonic_for(t) +
                                    (h->engine->next_event_needs_settlement() ? guard_real : 0));
        if (h->source) wake = std::min(wake, clock.monotonic_for(h->source->next_ready_ns()));
        if (h->replica) wake = std::min(wake, clock.monotonic_for(h->replica->next_ready_ns()));
      }
      std::unique_lock lk(mu);
      const bool woken = cv.wait_until(lk, steady_at(wake), [&] {
        if (stop) return true;
        for (auto& h : stations)
          if (!h->inbox.empty() || !h->writer_events.empty() || !h->downlink_inbox.empty())
            return true;
        return control && control->state == RunState::RUN_STOPPING;
      });
      if (!woken && wake > mono) lag.add(monotonic_ns() - wake);
    }
    // 3. Final report: the frozen state at the stop, repeated until the launcher ends us, so a
    // late reader still gets it (keep-last 1, reliable).
    publish_stats(model_now);
    log_final(model_now);
    if (opt.autostart_after_s >= 0.0 && duration_s > 0) return 0;
    while (!stop) {
      std::unique_lock lk(mu);
      cv.wait_for(lk, period, [&] { return stop.load(); });
      lk.unlock();
      publish_stats(model_now);
    }
    return 0;
  }
};

StationHost::StationHost(const relay::Scenario& scenario, std::vector<relay::StationConfig> hosted,
                         HostOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->scenario = scenario;
  impl_->opt = options;
  impl_->setup(std::move(hosted));
}

StationHost::~StationHost() = default;

int StationHost::run() {
  return impl_->run();
}

void StationHost::request_stop() {
  {
    std::lock_guard lk(impl_->mu);
    impl_->stop = true;
  }
  impl_->cv.notify_all();
}

}  // namespace ridanet::station
