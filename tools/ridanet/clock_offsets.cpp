#include "tools/ridanet/clock_offsets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "services/kit/model_clock.hpp"
#include "services/topics.hpp"

namespace ridanet::cli {

ClockOffsetProbe::ClockOffsetProbe(bus::Participant& p) {
  bus::Reader<StationStats>::Handlers h;
  h.on_data = [this](const StationStats& s, const bus::SampleInfo&) {
    const int64_t receipt = kit::monotonic_ns();
    const int64_t ahead = static_cast<int64_t>(s.report_time_ns) - receipt;
    std::lock_guard lk(mu_);
    auto& st = by_station_[s.station_id];
    st.max_ahead_ns = std::max(st.max_ahead_ns, ahead);
    ++st.reports;
  };
  reader_ = p.reader<StationStats>(topics::kStationStats, topics::stats_qos(), std::move(h));
}

std::map<uint32_t, ClockOffsetProbe::Station> ClockOffsetProbe::stations() const {
  std::lock_guard lk(mu_);
  return by_station_;
}

ClockVerdict judge_clocks(const std::map<uint32_t, ClockOffsetProbe::Station>& stations,
                          const std::vector<std::string>& hosts,
                          const std::vector<std::pair<int, int>>& blocks) {
  ClockVerdict v;
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    HostClock hc{hosts[i], 0.0, 0};
    int64_t best = INT64_MIN;
    for (int k = blocks[i].first; k <= blocks[i].second; ++k) {
      auto it = stations.find(static_cast<uint32_t>(k));
      if (it == stations.end()) continue;
      best = std::max(best, it->second.max_ahead_ns);
      hc.reports += it->second.reports;
    }
    if (hc.reports == 0) {
      v.refusal = fmt::format(
          "no station report from host '{}' reached the launcher, so its clock offset is "
          "unknown",
          hosts[i]);
      v.hosts.push_back(hc);
      continue;
    }
    hc.ahead_ns = best;
    hc.ahead_s = static_cast<double>(best) * 1e-9;
    if (std::abs(hc.ahead_s) > kClockWarn_s)
      v.warnings.push_back(fmt::format(
          "host '{}' clock differs from the launcher's by {:+.3f} s (one-way, latency "
          "included): its processes are sent the epoch shifted by that, so they start with the "
          "others and pace up to the latency early; decisions do not depend on it",
          hosts[i], hc.ahead_s));
    v.hosts.push_back(hc);
  }
  return v;
}

}  // namespace ridanet::cli
