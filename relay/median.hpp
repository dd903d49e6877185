// The median of a sample (the mean of the two middle values for an even count; 0 for none):
// the central figure of repeated runs (Digi's throughput test, sweeps, backfill delays).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace ridanet::relay {

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace ridanet::relay
