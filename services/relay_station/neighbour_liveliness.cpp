#include "services/relay_station/neighbour_liveliness.hpp"

#include <algorithm>

namespace ridanet::station {

NeighbourLiveliness::Verdict NeighbourLiveliness::judge(int neighbour, bool matched, bool dds_alive,
                                                        int64_t heard_ns, int64_t now_ns) {
  Verdict v;
  const bool coming = matched && heard_ns >= 0 && now_ns - heard_ns < window_ns_;
  v.alive = dds_alive || coming;
  if (dds_alive) dds_seen_alive_.insert(neighbour);
  if (!dds_alive && coming) {
    next_check_ns_ = std::min(next_check_ns_, heard_ns + window_ns_);
    // Before DDS's first report its samples alone count: nothing to overrule yet.
    if (dds_seen_alive_.count(neighbour) != 0) {
      v.overruled = true;
      v.newly_overruled = overruled_now_.insert(neighbour).second;
      if (v.newly_overruled) ++overruled_;
    }
  } else {
    overruled_now_.erase(neighbour);
  }
  return v;
}

}  // namespace ridanet::station
