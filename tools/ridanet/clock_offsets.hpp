// The clocks of a string across hosts, measured at start. The run's epoch goes out in
// sim/run_control as an instant of the launcher's CLOCK_MONOTONIC (services/kit/model_clock.hpp)
// together with, per host, how far that host's clock is ahead; each process reads the epoch
// shifted by its host's figure (services/kit/run_follower.hpp, RIDANET_HOST_INDEX). No decision of
// the air depends on the wall clock (conservative synchronisation, docs/station.md); what an
// unshifted epoch would do:
//  - a host whose clock is behind by d starts d late and decides d late: no decision changes
//    (its neighbours wait for its promises), the string only finishes d later;
//  - a host whose clock is ahead by d sees the epoch d early; once d reaches the start lead
//    (the epoch is announced kStartLead before it falls) minus the run control's delivery, it
//    finds the run already running and joins as a restarted station would, at a model time
//    past 0: then the run is no longer the virtual air's. The shift prevents exactly that.
// Measured from the stations' own reports before the start: every sim/station_stats sample
// carries its sender's CLOCK_MONOTONIC (report_time_ns); report - receipt = offset - one-way
// latency, so the largest value over a host's reports is a lower bound of how far it is ahead
// (one way only: ridanet has no echo to bound it from the other side), and a shifted host sees
// the epoch at most that latency early.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "services/bus/participant.hpp"

namespace ridanet::cli {

// The launcher announces the epoch this long before it (up_command.cpp).
inline constexpr double kStartLead_s = 0.3;
// Above this a difference is worth saying: the string's pace shifts by it.
inline constexpr double kClockWarn_s = 0.010;

class ClockOffsetProbe {
 public:
  explicit ClockOffsetProbe(bus::Participant& p);
  struct Station {
    int64_t max_ahead_ns = INT64_MIN;  // max(report_time - receipt) over its reports
    int reports = 0;
  };
  std::map<uint32_t, Station> stations() const;

 private:
  mutable std::mutex mu_;
  std::map<uint32_t, Station> by_station_;
  bus::Reader<StationStats> reader_;
};

struct HostClock {
  std::string host;
  double ahead_s = 0.0;  // lower bound of how far its clock is ahead of the launcher's
  int64_t ahead_ns = 0;  // the same, as measured (the epoch's shift for it)
  int reports = 0;
};

struct ClockVerdict {
  std::vector<HostClock> hosts;
  std::vector<std::string> warnings;
  std::string refusal;  // empty: the run may start
};

// hosts[i] carries stations first[i]..last[i].
ClockVerdict judge_clocks(const std::map<uint32_t, ClockOffsetProbe::Station>& stations,
                          const std::vector<std::string>& hosts,
                          const std::vector<std::pair<int, int>>& blocks);

}  // namespace ridanet::cli
