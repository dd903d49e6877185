// Pace real in steps: a station decides up to the last step boundary the wall clock has passed,
// so the string settles each step of model time in one sweep, as at pace max, instead of
// reaching every decision the moment the wall clock does. Stations blocked at a moving frontier
// ask their neighbours for promises again and again (BENCHMARKS.md 5e, "What the paced needs
// are"); in steps they ask once per step. The price is up to one step of lag behind the wall
// clock, by design. Results do not change: the exact air's decisions do not depend on when
// they are taken (docs/station.md).
#pragma once

#include <cstdint>
#include <limits>

namespace ridanet::station {

// The default step (ridanet up and ridanet-relay --pace-step-ms): 100 stations one participant
// each at 89 % of a core instead of 192 %, a navigation state at most ~50 ms older
// (BENCHMARKS.md 5g).
inline constexpr double kDefaultPaceStep_ms = 100.0;

class PaceStep {
 public:
  // step_ns <= 0: no steps (the pace is the wall clock's model time itself).
  explicit PaceStep(int64_t step_ns) : step_ns_(step_ns > 0 ? step_ns : 0) {}

  // The pace a station may decide up to at model time `now_ns` of the wall clock: the last
  // step boundary at or before it (model time 0 is a boundary; before it, `now_ns` itself).
  [[nodiscard]] int64_t pace_at(int64_t now_ns) const {
    if (step_ns_ == 0 || now_ns <= 0) return now_ns;
    return now_ns - now_ns % step_ns_;
  }

  // The model time of the wall clock at which a decision at `t_ns` may be taken: the first
  // step boundary at or after it.
  [[nodiscard]] int64_t decidable_from(int64_t t_ns) const {
    if (step_ns_ == 0 || t_ns <= 0) return t_ns;
    const int64_t r = t_ns % step_ns_;
    if (r == 0) return t_ns;
    // No boundary after it fits (kNever and its neighbourhood): it stays where it is.
    if (t_ns > std::numeric_limits<int64_t>::max() - step_ns_) return t_ns;
    return t_ns + (step_ns_ - r);
  }

  [[nodiscard]] int64_t step_ns() const { return step_ns_; }

 private:
  int64_t step_ns_;
};

}  // namespace ridanet::station
