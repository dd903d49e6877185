// The engine's counters as the wire reports them: relay::StationCounters -> sim/station_stats
// and relay::StreamStats -> surface/stream_stats (mapping in docs/station.md). No DDS here, so
// the DDS station host and the in-process virtual air (`ridanet up --air virtual`) report the
// same numbers the same way.
#pragma once

#include <cstdint>

#include "relay/station.hpp"
#include "relay/station_config.hpp"
#include "relay/stream_accounting.hpp"
#include "ridanet/types.hpp"

namespace ridanet::station {

// StationStats.next_hop when a station has no next hop (the surface, or no route).
inline constexpr uint32_t kNoNextHop = UINT32_MAX;

// `neighbours_heard`: how many of the config's neighbours the caller hears (DDS matches).
StationStats to_station_stats(const relay::StationConfig& cfg, const relay::StationCounters& c,
                              uint32_t neighbours_heard, uint64_t report_time_ns);

struct StreamReportContext {
  uint32_t stream_id = 0;
  uint64_t report_time_ns = 0;
  double offered_bps = 0.0;  // the source's nominal rate (packet bits / packet interval)
  uint32_t route_changes = 0;
  uint64_t last_delivery_ns = 0;  // model time of the last delivery (0: none)
};
ridanet::StreamStats to_stream_stats(const relay::StreamStats& st, const StreamReportContext& ctx);

}  // namespace ridanet::station
