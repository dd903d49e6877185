#include "relay/virtual_air.hpp"

#include <algorithm>
#include <stdexcept>

namespace ridanet::relay {

std::uint64_t VirtualAirReport::uplink_drops_total() const {
  std::uint64_t n = 0;
  for (auto d : uplink_drops) n += d;
  return n;
}

class VirtualAir::Sink final : public StationSink {
 public:
  Sink(VirtualAir& air, int index) : air_(air), index_(index) {}
  void transmit(const AirFrame& frame) override { air_.on_transmit(index_, frame); }
  void deliver(Direction d, std::span<const std::uint8_t> payload, TimeNs arrival_ns) override {
    if (d == Direction::uplink) {
      air_.accounting_.on_received(payload, arrival_ns);
      air_.totals_.last_uplink_delivery_ns = arrival_ns;
    } else {
      ++air_.totals_.downlink_delivered;
    }
  }
  void event(const StationEvent& e) override {
    if (e.kind == StationEventKind::drop && e.direction == Direction::uplink) {
      ++air_.totals_.uplink_drops[static_cast<std::size_t>(e.reason)];
      const PacketDecodeResult p = decode_imu_packet(e.payload);
      if (p.ok()) air_.dropped_sequences_.push_back(p.packet.sequence);
    } else if (e.kind == StationEventKind::drop) {
      ++air_.totals_.downlink_drops;
    } else if (e.kind == StationEventKind::route_change) {
      air_.totals_.route_changes.push_back({index_, e});
    }
  }

 private:
  VirtualAir& air_;
  int index_;
};

VirtualAir::VirtualAir(std::vector<StationConfig> configs, VirtualAirOptions options)
    : configs_(std::move(configs)),
      options_(options),
      source_(options.stream),
      accounting_(options.stream.stream_id, options.loss_timeout_ns,
                  [expected = SyntheticSource(options.stream)](std::uint32_t seq) {
                    return expected.packet_bytes(seq);
                  }) {
  if (configs_.size() < 2) throw std::invalid_argument("VirtualAir: needs at least 2 stations");
  if (options_.load) {
    const TimeNs first = source_.ready_ns(0);
    load_.emplace(*options_.load, source_.ready_ns(1) - first, first);
  }
  stations_.resize(configs_.size());
  restarts_.assign(configs_.size(), 0);
  scheduled_.assign(configs_.size(), kNever);
  for (std::size_t i = 0; i < configs_.size(); ++i) {
    stations_[i].emplace(configs_[i], 0);
  }
  if (options_.downlink_period_ns > 0) next_downlink_ns_ = options_.downlink_period_ns;
  top_up_bha(0);
  for (std::size_t i = 0; i < configs_.size(); ++i) refresh(static_cast<int>(i));
}

bool VirtualAir::alive(int index) const {
  return stations_.at(static_cast<std::size_t>(index)).has_value();
}

const Station& VirtualAir::station(int index) const {
  const auto& s = stations_.at(static_cast<std::size_t>(index));
  if (!s) throw std::logic_error("VirtualAir::station: station is dead");
  return *s;
}

void VirtualAir::schedule_outage(const StationOutage& o) {
  controls_.push_back({o.down_ns, o.index, Control::die});
  if (options_.liveliness_lease_ns) {
    controls_.push_back({o.down_ns + *options_.liveliness_lease_ns, o.index, Control::tell_dead});
  }
  if (o.up_ns != kNever) controls_.push_back({o.up_ns, o.index, Control::revive});
  std::stable_sort(controls_.begin(), controls_.end(),
                   [](const Control& a, const Control& b) { return a.at_ns < b.at_ns; });
}

void VirtualAir::refresh(int index) {
  const auto i = static_cast<std::size_t>(index);
  const TimeNs next = stations_[i] ? stations_[i]->next_event_ns() : kNever;
  if (next == scheduled_[i]) return;
  scheduled_[i] = next;
  if (next != kNever) {
    heap_.push_back({next, index});
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>{});
  }
}

void VirtualAir::on_transmit(int from, const AirFrame& frame) {
  ++totals_.frames_on_air;
  for (const Neighbour& n : configs_[static_cast<std::size_t>(from)].neighbours) {
    auto& s = stations_[static_cast<std::size_t>(n.index)];
    if (!s) continue;
    s->on_frame_heard(frame);
    dirty_.push_back(n.index);
  }
}

void VirtualAir::advance_station(int index, TimeNs t) {
  auto& s = stations_[static_cast<std::size_t>(index)];
  if (!s) return;
  Sink sink(*this, index);
  s->advance(t, t, sink);
  dirty_.push_back(index);
}

bool VirtualAir::source_exhausted() const {
  return options_.packet_limit && source_.next_sequence() >= *options_.packet_limit;
}

void VirtualAir::top_up_bha(TimeNs t) {
  auto& bha = stations_[0];
  if (!bha || !options_.saturate) return;
  // The engine refills its MCU queue itself whenever it has room (Station::set_uplink_feed).
  bha->set_uplink_feed(
      [this](TimeNs at_ns) -> std::optional<std::vector<std::uint8_t>> {
        if (at_ns >= options_.source_duration_ns || source_exhausted()) return std::nullopt;
        SourcePacket p = source_.take();
        accounting_.on_sent(p.sequence, at_ns, p.bytes.size());
        return std::move(p.bytes);
      },
      t);
  dirty_.push_back(0);
}

void VirtualAir::apply(const Control& c) {
  auto& s = stations_[static_cast<std::size_t>(c.index)];
  const StationConfig& cfg = configs_[static_cast<std::size_t>(c.index)];
  switch (c.kind) {
    case Control::die:
      if (!s) return;
      totals_.uplink_lost_in_dead_stations += s->held(Direction::uplink);
      s->for_each_held(Direction::uplink, [&](std::span<const std::uint8_t> bytes) {
        const PacketDecodeResult p = decode_imu_packet(bytes);
        if (p.ok()) dead_sequences_.push_back(p.packet.sequence);
      });
      s.reset();
      break;
    case Control::tell_dead:
      if (s) return;  // back already
      for (const Neighbour& n : cfg.neighbours) {
        auto& other = stations_[static_cast<std::size_t>(n.index)];
        if (!other) continue;
        other->set_neighbour_alive(c.index, false, c.at_ns);
        dirty_.push_back(n.index);
      }
      break;
    case Control::revive: {
      if (s) return;
      StationConfig fresh = cfg;
      ++restarts_[static_cast<std::size_t>(c.index)];
      fresh.seed = cfg.seed +
                   7919u * static_cast<std::uint64_t>(restarts_[static_cast<std::size_t>(c.index)]);
      s.emplace(fresh, c.at_ns);
      scheduled_[static_cast<std::size_t>(c.index)] = kNever;
      if (options_.liveliness_lease_ns) {
        for (const Neighbour& n : cfg.neighbours) {
          auto& other = stations_[static_cast<std::size_t>(n.index)];
          if (!other) continue;
          other->set_neighbour_alive(c.index, true, c.at_ns);
          dirty_.push_back(n.index);
        }
      }
      if (c.index == 0) top_up_bha(c.at_ns);
      break;
    }
  }
  dirty_.push_back(c.index);
}

void VirtualAir::run_until(TimeNs until_ns) {
  std::size_t next_control = 0;
  while (next_control < controls_.size() && controls_[next_control].at_ns < now_ns_) ++next_control;
  controls_.erase(controls_.begin(), controls_.begin() + static_cast<std::ptrdiff_t>(next_control));
  while (true) {
    // Lazy heap: entries whose time no longer matches the station's schedule are stale.
    while (!heap_.empty()) {
      const Entry& top = heap_.front();
      if (scheduled_[static_cast<std::size_t>(top.index)] == top.at_ns) break;
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>{});
      heap_.pop_back();
    }
    const TimeNs t_station = heap_.empty() ? kNever : heap_.front().at_ns;
    const TimeNs t_control = controls_.empty() ? kNever : controls_.front().at_ns;
    const TimeNs next_source = load_ ? load_->peek_ns() : source_.next_ready_ns();
    const TimeNs t_source =
        (!options_.saturate && !source_exhausted() && next_source < options_.source_duration_ns)
            ? next_source
            : kNever;
    const TimeNs t_downlink =
        next_downlink_ns_ < options_.source_duration_ns ? next_downlink_ns_ : kNever;
    const TimeNs t = std::min({t_station, t_control, t_source, t_downlink});
    if (t == kNever || t > until_ns) break;
    now_ns_ = t;
    if (t == t_control) {
      const Control c = controls_.front();
      controls_.erase(controls_.begin());
      apply(c);
    } else if (t == t_source) {
      SourcePacket p = source_.take();
      if (load_) p.ready_ns = load_->pop_ns();
      accounting_.on_sent(p.sequence, p.ready_ns, p.bytes.size());
      if (stations_[0]) {
        stations_[0]->submit_uplink(t, std::move(p.bytes));
        dirty_.push_back(0);
      } else {
        ++totals_.uplink_lost_in_dead_stations;
      }
    } else if (t == t_downlink) {
      auto& surface = stations_.back();
      ++totals_.downlink_sent;
      if (surface) {
        std::vector<std::uint8_t> cmd(options_.downlink_octets, 0);
        for (std::size_t k = 0; k < 4 && k < cmd.size(); ++k) {
          cmd[k] = static_cast<std::uint8_t>(downlink_seq_ >> (8 * k));
        }
        ++downlink_seq_;
        surface->submit_downlink(t, std::move(cmd));
        dirty_.push_back(static_cast<int>(stations_.size() - 1));
      }
      next_downlink_ns_ += options_.downlink_period_ns;
    } else {
      const int index = heap_.front().index;
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>{});
      heap_.pop_back();
      scheduled_[static_cast<std::size_t>(index)] = kNever;
      advance_station(index, t);
    }
    for (std::size_t k = 0; k < dirty_.size(); ++k) refresh(dirty_[k]);
    dirty_.clear();
  }
  now_ns_ = std::max(now_ns_, until_ns);
  // Stations that were not woken still ran (in model time) up to here.
  for (std::size_t i = 0; i < stations_.size(); ++i) {
    if (!stations_[i]) continue;
    Sink sink(*this, static_cast<int>(i));
    stations_[i]->advance(now_ns_, now_ns_, sink);
    refresh(static_cast<int>(i));
  }
}

VirtualAirReport VirtualAir::run() {
  run_until(options_.source_duration_ns + options_.drain_ns);
  return report();
}

VirtualAirReport VirtualAir::report() const {
  VirtualAirReport r = totals_;
  r.model_time_ns = now_ns_;
  r.stream = accounting_.stats(now_ns_);
  r.uplink_held_at_end = 0;
  std::vector<char> accounted(r.stream.sent, 0);
  auto mark = [&](std::uint32_t seq) {
    if (seq < accounted.size()) accounted[seq] = 1;
  };
  for (std::size_t i = 0; i < stations_.size(); ++i) {
    if (stations_[i]) {
      r.stations.push_back(stations_[i]->counters(now_ns_));
      r.acks_misattributed += r.stations.back().acks_misattributed;
      stations_[i]->for_each_held(Direction::uplink, [&](std::span<const std::uint8_t> bytes) {
        ++r.uplink_held_at_end;
        const PacketDecodeResult p = decode_imu_packet(bytes);
        if (p.ok()) mark(p.packet.sequence);
      });
    } else {
      r.stations.emplace_back();
    }
  }
  r.uplink_drops_of_delivered = static_cast<std::uint64_t>(
      std::count_if(dropped_sequences_.begin(), dropped_sequences_.end(),
                    [&](std::uint32_t seq) { return accounting_.delivered(seq); }));
  std::vector<std::uint32_t> lost = dropped_sequences_;
  std::sort(lost.begin(), lost.end());
  lost.erase(std::unique(lost.begin(), lost.end()), lost.end());
  r.uplink_sequences_dropped = static_cast<std::uint64_t>(std::count_if(
      lost.begin(), lost.end(), [&](std::uint32_t seq) { return !accounting_.delivered(seq); }));
  for (auto seq : dropped_sequences_) mark(seq);
  for (auto seq : dead_sequences_) mark(seq);
  for (std::uint32_t seq = 0; seq < accounted.size(); ++seq) {
    if (accounting_.delivered(seq)) continue;
    if (accounted[seq]) {
      ++r.uplink_undelivered_accounted;
    } else {
      ++r.uplink_silently_lost;
    }
  }
  return r;
}

}  // namespace ridanet::relay
