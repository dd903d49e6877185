#include "relay/load_source.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ridanet::relay {

std::string_view load_kind_name(LoadKind k) {
  switch (k) {
    case LoadKind::periodic:
      return "periodic";
    case LoadKind::jittered:
      return "jittered";
    case LoadKind::poisson:
      return "poisson";
  }
  return "?";
}

std::optional<LoadKind> parse_load_kind(std::string_view name) {
  if (name == "periodic") return LoadKind::periodic;
  if (name == "jittered") return LoadKind::jittered;
  if (name == "poisson") return LoadKind::poisson;
  return std::nullopt;
}

LoadSchedule::LoadSchedule(LoadTiming timing, TimeNs period_ns, TimeNs epoch_ns)
    : timing_(timing),
      period_(static_cast<double>(period_ns) / (1.0 + timing.clock_ppm * 1e-6)),
      epoch_ns_(epoch_ns),
      rng_(timing.seed) {
  if (period_ns <= 0) throw std::invalid_argument("LoadSchedule: period_ns must be > 0");
  if (timing_.jitter_rms_ns < 0) throw std::invalid_argument("LoadSchedule: jitter_rms_ns < 0");
  last_ns_ = std::numeric_limits<TimeNs>::min();
  next_ns_ = draw(0);
}

TimeNs LoadSchedule::draw(std::uint64_t k) {
  double t = 0.0;
  switch (timing_.kind) {
    case LoadKind::periodic:
      t = static_cast<double>(epoch_ns_) + static_cast<double>(k) * period_;
      break;
    case LoadKind::jittered: {
      std::normal_distribution<double> n(0.0, static_cast<double>(timing_.jitter_rms_ns));
      t = static_cast<double>(epoch_ns_) + static_cast<double>(k) * period_ +
          (timing_.jitter_rms_ns > 0 ? n(rng_) : 0.0);
      break;
    }
    case LoadKind::poisson: {
      std::exponential_distribution<double> e(1.0 / period_);
      poisson_t_ += e(rng_);
      t = static_cast<double>(epoch_ns_) - period_ + poisson_t_;
      break;
    }
  }
  auto out = static_cast<TimeNs>(std::llround(t));
  // Hand-overs stay in order (a jittered packet cannot overtake the one before it).
  if (last_ns_ != std::numeric_limits<TimeNs>::min() && out <= last_ns_) out = last_ns_ + 1;
  return out;
}

TimeNs LoadSchedule::pop_ns() {
  const TimeNs t = next_ns_;
  last_ns_ = t;
  next_ns_ = draw(++k_);
  return t;
}

}  // namespace ridanet::relay
