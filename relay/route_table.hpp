// Next hop of one station, per direction, with route-around. Candidates are the stations the
// link budget reaches (rx power >= sensitivity) on the way to the destination (surface for
// uplink, BHA for downlink), nearest first; the nearest one that is up is the next hop.
// A hop goes down after `failures_before_reroute` consecutive MAC failures (no ACK after all
// retries) or when the caller reports its liveliness lost; it comes back when a probe to it is
// ACKed (one frame per probe interval is offered to the nearer hop first) or its liveliness
// returns. Every change of next hop is returned to the caller to be reported.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "relay/forwarding_queue.hpp"
#include "relay/station_config.hpp"

namespace ridanet::relay {

struct RouteChange {
  Direction direction = Direction::uplink;
  int from_index = -1;  // -1: none
  int to_index = -1;    // -1: no hop is up
};

struct HopChoice {
  int index = -1;
  bool probe = false;  // offered to a hop that is down, to see whether it answers again
};

class RouteTable {
 public:
  explicit RouteTable(const StationConfig& config);

  // Where the next frame in `d` goes at `now`; nullopt when no hop is up and no probe is due
  // (then wait until next_probe_ns) or when there is no candidate at all (has_candidates).
  std::optional<HopChoice> choose(Direction d, TimeNs now_ns);
  // The MAC finished a frame to `hop`.
  std::optional<RouteChange> report_success(Direction d, int hop, TimeNs now_ns);
  std::optional<RouteChange> report_failure(Direction d, int hop, bool was_probe, TimeNs now_ns);
  // Liveliness of a neighbour as the caller sees it (DDS liveliness, operator, test).
  std::vector<RouteChange> set_alive(int index, bool alive, TimeNs now_ns);

  [[nodiscard]] int current(Direction d) const { return side(d).current; }
  [[nodiscard]] bool has_candidates(Direction d) const { return !side(d).hops.empty(); }
  // When the next probe is due; std::nullopt when no hop could be probed (every hop that is
  // down has lost its liveliness: only its return, through set_alive, brings a route back).
  [[nodiscard]] std::optional<TimeNs> next_probe_ns(Direction d) const;
  [[nodiscard]] std::vector<int> candidates(Direction d) const;
  [[nodiscard]] bool is_up(Direction d, int index) const;
  // Every candidate in `d` is up (then no probe is due: frames go to current() alone).
  [[nodiscard]] bool all_up(Direction d) const;

 private:
  struct Hop {
    int index = 0;
    int consecutive_failures = 0;
    bool up = true;
    bool alive = true;  // liveliness; a hop without liveliness is not probed
  };
  struct Side {
    std::vector<Hop> hops;  // nearest first
    int current = -1;
    TimeNs next_probe_ns = 0;
    std::size_t probe_cursor = 0;
  };
  Side& side(Direction d) { return sides_[static_cast<std::size_t>(d)]; }
  [[nodiscard]] const Side& side(Direction d) const { return sides_[static_cast<std::size_t>(d)]; }
  Hop* find(Side& s, int index);
  std::optional<RouteChange> update(Direction d, TimeNs now_ns);

  RoutePolicy policy_;
  std::array<Side, 2> sides_;
};

}  // namespace ridanet::relay
