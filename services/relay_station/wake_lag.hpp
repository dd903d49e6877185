// How late a host's loop woke for its own deadlines (timer expiry to running again): with the
// DDS delivery it is what a frame's lateness is made of (docs/station.md, "Settlement").
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace ridanet::station {

class WakeLag {
 public:
  void add(int64_t ns) {
    ++count_;
    max_ns_ = std::max(max_ns_, ns);
    bins_[static_cast<std::size_t>(std::clamp<int64_t>(ns / kBin_ns, 0, kBins - 1))]++;
  }
  [[nodiscard]] double quantile_us(double q) const {
    const auto target = static_cast<uint64_t>(q * static_cast<double>(count_));
    uint64_t seen = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      seen += bins_[i];
      if (seen > target) return static_cast<double>((i + 1) * kBin_ns) * 1e-3;
    }
    return static_cast<double>(max_ns_) * 1e-3;
  }
  void log() const {
    fmt::print(stderr,
               "host wake lag: {} timed wakes, p50 < {:.0f} us, p99 < {:.0f} us, max {:.0f} us\n",
               count_, quantile_us(0.5), quantile_us(0.99), static_cast<double>(max_ns_) * 1e-3);
  }

 private:
  static constexpr int64_t kBin_ns = 10'000;  // 10 us bins up to 50 ms, then one overflow bin
  static constexpr int64_t kBins = 5001;
  std::vector<uint64_t> bins_ = std::vector<uint64_t>(kBins, 0);
  uint64_t count_ = 0;
  int64_t max_ns_ = 0;
};

}  // namespace ridanet::station
