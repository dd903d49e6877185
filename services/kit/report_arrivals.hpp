// When a reporter (a relay station's sim/station_stats, or any keyed report) counts as silent,
// from the arrival of its reports (wall clock of the observer). One rule for every tool that
// watches a string (ridanet up, measure, monitor: kit/latest_by_key.hpp), so all call a station
// silent at the same moment.
#pragma once

#include <algorithm>
#include <chrono>

namespace ridanet::kit {

// A station is silent after missing about three of its reports, but never later than
// kSilentMax_s, so a killed relay shows within 2 s (issue 4), and never sooner than kSilentMin_s
// (DDS delivery jitter on a loaded 2-core machine).
inline constexpr double kSilentMax_s = 1.9;
inline constexpr double kSilentMin_s = 0.5;
inline constexpr double kReportsMissed = 3.0;

// interval_s: the smoothed interval between the station's reports, 0 while not known.
inline double silent_after_s(double interval_s) {
  if (interval_s <= 0.0) return kSilentMax_s;
  return std::clamp(kReportsMissed * interval_s, kSilentMin_s, kSilentMax_s);
}

// The arrival times of one station's reports: when it was last heard and the smoothed interval
// between reports (its --stats-period-s, as received).
class ReportArrivals {
 public:
  using Clock = std::chrono::steady_clock;
  // Returns true for the first report.
  bool heard(Clock::time_point now) {
    if (!heard_once_) {
      heard_once_ = true;
      last_ = now;
      return true;
    }
    const double dt = std::chrono::duration<double>(now - last_).count();
    interval_s_ = interval_s_ == 0.0 ? dt : 0.8 * interval_s_ + 0.2 * dt;
    last_ = now;
    return false;
  }
  double age_s(Clock::time_point now) const {
    return std::chrono::duration<double>(now - last_).count();
  }
  double interval_s() const { return interval_s_; }
  double silent_after() const { return silent_after_s(interval_s_); }
  bool silent(Clock::time_point now) const { return age_s(now) > silent_after(); }

 private:
  bool heard_once_ = false;
  Clock::time_point last_{};
  double interval_s_ = 0.0;  // 0 until two reports arrived
};

}  // namespace ridanet::kit
