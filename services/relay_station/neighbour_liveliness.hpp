// Whether a neighbour counts as alive: DDS's liveliness of its air writers, checked against its
// samples. A neighbour is alive while DDS says one of its writers is, or while its samples still
// come (one delivered within five sixths of a lease: a live station writes a sample at least
// every two thirds of one and asserts its liveliness in between, station_air.hpp; the last
// sixth is for delivery). So a loss the vendor reports while they come is not believed until they
// stop: Fast DDS 2.9 was seen to report a writer not alive for good while its samples kept coming
// (its lease timer and a data assertion reported from two threads, the loss last;
// BENCHMARKS.md section 10). A real loss is reported a whole lease after the last sample, so it
// is never overruled, nor delayed.
#pragma once

#include <cstdint>
#include <limits>
#include <set>

namespace ridanet::station {

class NeighbourLiveliness {
 public:
  explicit NeighbourLiveliness(int64_t lease_ns) : window_ns_(lease_ns * 5 / 6) {}
  [[nodiscard]] int64_t window_ns() const { return window_ns_; }

  struct Verdict {
    bool alive = false;
    bool overruled = false;  // DDS, having counted it alive, says not alive; its samples say alive
    bool newly_overruled = false;
  };
  // Starts a round of judgements (one per neighbour) at one instant.
  void begin() { next_check_ns_ = std::numeric_limits<int64_t>::max(); }
  // `heard_ns`: when its last sample was delivered (-1: never).
  Verdict judge(int neighbour, bool matched, bool dds_alive, int64_t heard_ns, int64_t now_ns);
  // When a verdict that rests on samples alone runs out (INT64_MAX: none does).
  [[nodiscard]] int64_t next_check_ns() const { return next_check_ns_; }
  [[nodiscard]] uint64_t overruled() const { return overruled_; }

 private:
  int64_t window_ns_;
  int64_t next_check_ns_ = std::numeric_limits<int64_t>::max();
  std::set<int> dds_seen_alive_, overruled_now_;
  uint64_t overruled_ = 0;
};

}  // namespace ridanet::station
