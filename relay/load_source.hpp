// When the capsule's MCU hands packets to its radio: the timing of a synthetic load, apart from
// the bytes (relay/synthetic_source.hpp makes those). Three kinds:
//   - periodic: every packet period exactly, on a sample clock that runs fast or slow by
//     `clock_ppm` (a crystal's frequency tolerance);
//   - jittered: the same, each hand-over displaced by Gaussian jitter (`jitter_rms_ns`: the
//     MCU's interrupt and task latency, an assumption of the scenario, not a crystal figure);
//   - poisson: exponential gaps with the same mean (unsynchronised sources, the worst case for
//     a queue of a given load).
// Each is a pure function of its seed: the same seed gives the same schedule.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string_view>

#include "relay/phy_constants.hpp"

namespace ridanet::relay {

enum class LoadKind { periodic, jittered, poisson };
std::string_view load_kind_name(LoadKind k);
std::optional<LoadKind> parse_load_kind(std::string_view name);

// An MCU crystal's error, from CTS Model SA324 (12-40 MHz AT-cut, datasheet 008-0421-0 rev B):
// frequency tolerance at 25 C ordered as +-10/15/20/30/50 ppm (code 2: +-20 ppm), stability over
// the operating range (-40..+105 C, referenced to 25 C) +-15..+-100 ppm (code 5: +-50 ppm). A
// capsule's clock lies anywhere within tolerance + stability of nominal; scenarios pick a value.
inline constexpr double kCrystalTolerancePpm = 20.0;
inline constexpr double kCrystalStabilityPpm = 50.0;

struct LoadTiming {
  LoadKind kind = LoadKind::periodic;
  double clock_ppm = 0.0;    // + runs fast (shorter periods), - slow
  TimeNs jitter_rms_ns = 0;  // jittered only
  std::uint64_t seed = 1;
};

class LoadSchedule {
 public:
  // `period_ns`: nominal time between packets (samples per packet / sample rate);
  // `epoch_ns`: the time of the first nominal hand-over (one period after sample 0).
  LoadSchedule(LoadTiming timing, TimeNs period_ns, TimeNs epoch_ns);
  // Hand-over time of the next packet; strictly increasing.
  [[nodiscard]] TimeNs peek_ns() const { return next_ns_; }
  TimeNs pop_ns();
  [[nodiscard]] double effective_period_ns() const { return period_; }

 private:
  TimeNs draw(std::uint64_t k);
  LoadTiming timing_;
  double period_;  // with the clock's drift
  TimeNs epoch_ns_;
  std::uint64_t k_ = 0;
  TimeNs next_ns_ = 0;
  TimeNs last_ns_ = 0;
  double poisson_t_ = 0.0;
  std::mt19937_64 rng_;
};

}  // namespace ridanet::relay
