// Model time of a run: nanoseconds since the run's epoch on CLOCK_MONOTONIC, scaled by
// --time-scale. Every station of a run on one host reads the same system-wide monotonic clock,
// so their model times agree (across hosts the run would need synchronised clocks: the run
// states this assumption; ridanet does not synchronise clocks itself).
#pragma once

#include <time.h>

#include <cstdint>

namespace ridanet::kit {

inline int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class ModelClock {
 public:
  ModelClock() = default;
  ModelClock(int64_t epoch_monotonic_ns, double time_scale)
      : epoch_ns_(epoch_monotonic_ns), scale_(time_scale) {}

  int64_t model_at(int64_t monotonic) const {
    return static_cast<int64_t>(static_cast<double>(monotonic - epoch_ns_) * scale_);
  }
  int64_t now() const { return model_at(monotonic_ns()); }
  // The monotonic instant at which model time t is reached.
  int64_t monotonic_for(int64_t model_ns) const {
    return epoch_ns_ + static_cast<int64_t>(static_cast<double>(model_ns) / scale_);
  }
  double scale() const { return scale_; }
  int64_t epoch_ns() const { return epoch_ns_; }

 private:
  int64_t epoch_ns_ = 0;
  double scale_ = 1.0;
};

}  // namespace ridanet::kit
