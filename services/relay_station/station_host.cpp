#include "services/relay_station/station_host.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <optional>

#include "bha/sample_log.hpp"
#include "relay/station.hpp"
#include "services/bus/participant.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/model_clock.hpp"
#include "services/kit/run_follower.hpp"
#include "services/relay_station/doorbell.hpp"
#include "services/relay_station/role_app.hpp"
#include "services/relay_station/station_air.hpp"
#include "services/relay_station/synthetic_load.hpp"
#include "services/relay_station/wake_lag.hpp"
#include "services/relay_station/wire_stats.hpp"

namespace ridanet::station {
namespace {

using kit::ModelClock;
using kit::monotonic_ns;
using relay::TimeNs;

std::chrono::steady_clock::time_point steady_at(int64_t monotonic) {
  // steady_clock is CLOCK_MONOTONIC on Linux (libstdc++).
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(monotonic));
}

// HostOptions::ack_slack_real_s in model time (its comment gives the rule).
TimeNs ack_slack_model_ns(double slack_real_s, double time_scale) {
  constexpr double kAutoSlack_s = 0.005;
  if (slack_real_s >= 0.0) return static_cast<TimeNs>(slack_real_s * 1e9 * time_scale);
  return time_scale < 1.0 ? 0 : static_cast<TimeNs>(kAutoSlack_s * 1e9 * time_scale);
}

}  // namespace

struct StationHost::Impl {
  // One hosted station: its air, its engine, its role at the end of the string.
  struct Hosted final : relay::StationSink {
    relay::StationConfig cfg;
    std::shared_ptr<bus::Participant> participant;  // own, or the process's shared one
    std::unique_ptr<StationAir> air;
    bus::Writer<StationStats> stats;
    std::unique_ptr<RoleApp> app;  // none for a relay in the middle
    std::unique_ptr<relay::Station> engine;
    std::vector<std::pair<int, bool>> liveliness;  // for the engine, once it runs

    void transmit(const relay::AirFrame& f) override { air->transmit(f); }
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
        fmt::print(stderr, "station {}: dropped a payload at {:.3f} s: {}\n", cfg.index,
                   static_cast<double>(e.at_ns) * 1e-9, relay::drop_reason_name(e.reason));
      }
    }
    StationStats make_stats(TimeNs model_now) const {
      const uint32_t heard = air->neighbours_heard();
      const auto report_ns = static_cast<uint64_t>(monotonic_ns());
      if (!engine) {
        StationStats s = to_station_stats(cfg, relay::StationCounters{}, heard, report_ns);
        s.next_hop = kNoNextHop;
        return s;
      }
      return to_station_stats(cfg, engine->counters(model_now), heard, report_ns);
    }
  };

  relay::Scenario scenario;
  HostOptions opt;
  std::vector<std::unique_ptr<Hosted>> stations;
  Doorbell bell;
  std::unique_ptr<kit::RunFollower> follower;  // on the first station's participant
  std::atomic<bool> stop{false};
  WakeLag lag;

  std::unique_ptr<RoleApp> make_app(const relay::StationConfig& cfg, bus::Participant& p) {
    const bool bha = cfg.role == relay::StationRole::bha;
    const bool surface = cfg.role == relay::StationRole::surface;
    switch (opt.source) {
      case Source::none:
        return nullptr;
      case Source::synthetic: {
        if (bha) return std::make_unique<SyntheticLoadBha>(opt.stream);
        if (!surface) return nullptr;
        const double loss_timeout_s = std::max(
            opt.loss_timeout_s, opt.loss_timeout_per_hop_s * static_cast<double>(cfg.index));
        return std::make_unique<SyntheticLoadSurface>(p, opt.stream, loss_timeout_s);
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
    for (auto& cfg : hosted) {
      // Slack in model time at the run's time scale (ridanet up passes --time-scale; a
      // run-control start with another scale only changes how much real lag it covers).
      cfg.ack_decision_extra_ns = ack_slack_model_ns(opt.ack_slack_real_s, opt.time_scale);
      auto h = std::make_unique<Hosted>();
      h->cfg = std::move(cfg);
      if (!opt.shared_participant || !shared)
        h->participant = bus::Participant::create(opt.vendor, opt.domain);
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

  // Loop thread: liveliness changes go to the engine, or wait for it.
  void collect_liveliness() {
    for (auto& h : stations) {
      auto changes = h->air->take_liveliness_changes();
      h->liveliness.insert(h->liveliness.end(), changes.begin(), changes.end());
    }
  }

  void publish_stats(TimeNs model_now) {
    for (auto& h : stations) {
      h->stats.write(h->make_stats(model_now));
      if (h->app) h->app->publish(model_now);
    }
  }

  void log_final(TimeNs model_now) {
    lag.log();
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
      if (h->app) h->app->log_final(model_now);
    }
  }

  // 1. Until the start: report (neighbours heard is what the launcher waits on), keep alive.
  std::optional<ModelClock> wait_for_start() {
    if (opt.autostart_after_s >= 0.0)
      return kit::autostart_clock(opt.autostart_after_s, opt.time_scale);
    const auto period = static_cast<int64_t>(opt.stats_period_s * 1e9);
    int64_t next_stats = 0;
    for (;;) {
      if (stop) return std::nullopt;
      collect_liveliness();
      const int64_t mono = monotonic_ns();
      if (mono >= next_stats) {
        publish_stats(0);
        next_stats = mono + period;
      }
      write_keepalives(mono);
      if (follower->stopping()) return std::nullopt;
      if (auto c = follower->clock()) return c;
      int64_t wake = next_stats;
      for (auto& h : stations) wake = std::min(wake, h->air->next_keepalive_mono_ns());
      bell.wait_until(steady_at(wake));
    }
  }

  int run() {
    const auto period = static_cast<int64_t>(opt.stats_period_s * 1e9);
    const auto start = wait_for_start();
    if (!start) return 0;
    const ModelClock clock = *start;
    // Wait for the epoch itself without spinning (the doorbell may ring meanwhile).
    while (!stop && monotonic_ns() < clock.epoch_ns()) bell.wait_until(steady_at(clock.epoch_ns()));
    if (stop) return 0;
    const TimeNs t0 = std::max<TimeNs>(0, clock.now());
    for (auto& h : stations) {
      h->engine = std::make_unique<relay::Station>(h->cfg, t0);
      if (h->app) h->app->start(t0);
    }
    const double duration_s = opt.autostart_after_s >= 0.0 ? opt.duration_s : 0.0;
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
      collect_liveliness();
      if (stop || follower->stopping() || mono >= end_mono) break;
      for (auto& hp : stations) {
        auto& h = *hp;
        for (auto& f : h.air->take_heard()) h.engine->on_frame_heard(f);
        for (auto [idx, up] : h.liveliness) h.engine->set_neighbour_alive(idx, up, model_now);
        h.liveliness.clear();
        if (h.app) h.app->poll(model_now, *h.engine);
        h.engine->advance(model_now, settled, h);
      }
      if (mono >= next_stats) {
        publish_stats(model_now);
        next_stats = mono + period;
      }
      write_keepalives(monotonic_ns());
      // Next wake: the earliest engine decision (plus the guard when it waits for the air), the
      // apps' next work, the next stats report and keep-alive, the end of the run.
      int64_t wake = std::min(next_stats, end_mono);
      for (auto& h : stations) {
        wake = std::min(wake, h->air->next_keepalive_mono_ns());
        const TimeNs t = h->engine->next_decision_ns();
        if (t != relay::kNever)
          wake = std::min(wake, clock.monotonic_for(t) +
                                    (h->engine->next_event_needs_settlement() ? guard_real : 0));
        if (h->app) {
          const TimeNs due = h->app->next_due_ns();
          if (due != relay::kNever) wake = std::min(wake, clock.monotonic_for(due));
        }
      }
      const bool rung = bell.wait_until(steady_at(wake));
      if (!rung && wake > mono) lag.add(monotonic_ns() - wake);
    }
    // 3. Final report: the frozen state at the stop, repeated until the launcher ends us, so a
    // late reader still gets it (keep-last 1, reliable).
    publish_stats(model_now);
    log_final(model_now);
    if (opt.autostart_after_s >= 0.0 && duration_s > 0) return 0;
    while (!stop) {
      bell.wait_until(steady_at(monotonic_ns() + period));
      if (!stop) publish_stats(model_now);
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
  impl_->stop = true;
  impl_->bell.ring();
}

}  // namespace ridanet::station
