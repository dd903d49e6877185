#include "relay/route_table.hpp"

#include <algorithm>

namespace ridanet::relay {

RouteTable::RouteTable(const StationConfig& config) : policy_(config.route) {
  for (const Neighbour& n : config.neighbours) {
    if (!n.reachable) continue;
    if (n.index > config.index) side(Direction::uplink).hops.push_back({n.index});
    if (n.index < config.index) side(Direction::downlink).hops.push_back({n.index});
  }
  // Nearest first: ascending index going up, descending going down.
  auto& down = side(Direction::downlink).hops;
  std::sort(down.begin(), down.end(), [](const Hop& a, const Hop& b) { return a.index > b.index; });
  auto& up = side(Direction::uplink).hops;
  std::sort(up.begin(), up.end(), [](const Hop& a, const Hop& b) { return a.index < b.index; });
  for (Direction d : {Direction::uplink, Direction::downlink}) {
    Side& s = side(d);
    s.current = s.hops.empty() ? -1 : s.hops.front().index;
  }
}

RouteTable::Hop* RouteTable::find(Side& s, int index) {
  for (Hop& h : s.hops) {
    if (h.index == index) return &h;
  }
  return nullptr;
}

std::vector<int> RouteTable::candidates(Direction d) const {
  std::vector<int> out;
  for (const Hop& h : side(d).hops) out.push_back(h.index);
  return out;
}

bool RouteTable::is_up(Direction d, int index) const {
  for (const Hop& h : side(d).hops) {
    if (h.index == index) return h.up;
  }
  return false;
}

bool RouteTable::all_up(Direction d) const {
  for (const Hop& h : side(d).hops)
    if (!h.up) return false;
  return true;
}

std::optional<RouteChange> RouteTable::update(Direction d, TimeNs now_ns) {
  Side& s = side(d);
  int next = -1;
  for (const Hop& h : s.hops) {
    if (h.up) {
      next = h.index;
      break;
    }
  }
  if (next == s.current) return std::nullopt;
  const RouteChange change{d, s.current, next};
  // Losing the nearest hop starts the probe clock: the first probe comes one interval later.
  if (s.next_probe_ns <= now_ns) s.next_probe_ns = now_ns + policy_.probe_interval_ns;
  s.current = next;
  return change;
}

std::optional<TimeNs> RouteTable::next_probe_ns(Direction d) const {
  const Side& s = side(d);
  for (const Hop& h : s.hops) {
    if (s.current >= 0 && h.index == s.current) break;  // as choose(): only nearer hops
    if (!h.up && h.alive) return s.next_probe_ns;
  }
  return std::nullopt;
}

std::optional<HopChoice> RouteTable::choose(Direction d, TimeNs now_ns) {
  Side& s = side(d);
  if (s.hops.empty()) return std::nullopt;
  // A down hop nearer than the current one (or any, when none is up) is probed when due.
  if (now_ns >= s.next_probe_ns) {
    std::vector<std::size_t> probeable;
    for (std::size_t i = 0; i < s.hops.size(); ++i) {
      const Hop& h = s.hops[i];
      if (s.current >= 0 && h.index == s.current) break;  // only hops nearer than current
      if (!h.up && h.alive) probeable.push_back(i);
    }
    if (!probeable.empty()) {
      const std::size_t pick = probeable[s.probe_cursor % probeable.size()];
      ++s.probe_cursor;
      s.next_probe_ns = now_ns + policy_.probe_interval_ns;
      return HopChoice{s.hops[pick].index, true};
    }
  }
  if (s.current < 0) return std::nullopt;
  return HopChoice{s.current, false};
}

std::optional<RouteChange> RouteTable::report_success(Direction d, int hop, TimeNs now_ns) {
  Side& s = side(d);
  Hop* h = find(s, hop);
  if (!h) return std::nullopt;
  h->consecutive_failures = 0;
  h->up = true;
  h->alive = true;
  return update(d, now_ns);
}

std::optional<RouteChange> RouteTable::report_failure(Direction d, int hop, bool was_probe,
                                                      TimeNs now_ns) {
  Side& s = side(d);
  Hop* h = find(s, hop);
  if (!h) return std::nullopt;
  if (was_probe) return std::nullopt;  // it was down already; the next probe is scheduled
  ++h->consecutive_failures;
  if (h->consecutive_failures >= policy_.failures_before_reroute) h->up = false;
  return update(d, now_ns);
}

std::vector<RouteChange> RouteTable::set_alive(int index, bool alive, TimeNs now_ns) {
  std::vector<RouteChange> out;
  for (Direction d : {Direction::uplink, Direction::downlink}) {
    Side& s = side(d);
    Hop* h = find(s, index);
    if (!h) continue;
    h->alive = alive;
    h->up = alive;
    h->consecutive_failures = 0;
    if (auto c = update(d, now_ns)) out.push_back(*c);
  }
  return out;
}

}  // namespace ridanet::relay
