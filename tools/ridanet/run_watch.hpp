// What a launcher or a tool sees of a running string: the latest sample of every topic it
// watches, by key (services/kit/latest_by_key.hpp), plus the counts and histories a summary
// needs (nav_state samples and missed deadlines, every survey, the capsule's truth by time).
// One participant's readers; handlers only store, readers of the views take snapshots.
#pragma once

#include <atomic>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <vector>

#include "ridanet/types.hpp"
#include "services/bus/participant.hpp"
#include "services/kit/latest_by_key.hpp"
#include "tools/ridanet/measure_view.hpp"

namespace ridanet::cli {

class RunWatch {
 public:
  explicit RunWatch(bus::Participant& p);

  kit::LatestByKey<StationStats> stations{[](const StationStats& s) { return s.station_id; }};
  kit::LatestByKey<StreamStats> streams{[](const StreamStats& s) { return s.stream_id; }};
  kit::LatestByKey<NavState> nav{[](const NavState& s) { return s.capsule_id; }};
  kit::LatestByKey<MotorStatus> motor{[](const MotorStatus& s) { return s.motor_id; }};
  kit::LatestByKey<MotorStatus> motor_at_surface{[](const MotorStatus& s) { return s.motor_id; }};

  // Stations 0..n-1 that hear all their neighbours.
  std::size_t ready(std::size_t n) const;
  // True when each of stations 0..n-1 reported after `since` (steady clock).
  // `gone`: stations whose process exited during the run (killed): they never report again,
  // never finish, and are not waited for.
  bool all_reported_since(std::size_t n, kit::LatestByKey<StationStats>::Clock::time_point since,
                          const std::set<uint32_t>& gone = {}) const;
  std::vector<StationView> station_views() const;
  // Conservative synchronisation: how many of stations 0..n-1 reported that they decided the
  // whole run, and the least model time any of them has decided (-1 until all reported).
  struct Progress {
    std::size_t finished = 0;
    int64_t min_model_ns = -1;
  };
  Progress decided_progress(std::size_t n, const std::set<uint32_t>& gone = {}) const;
  // The worst overdue decision over the stations' latest reports (model s).
  double max_lag_s() const;
  std::vector<StreamStats> stream_list() const { return streams.samples(); }

  uint64_t nav_samples() const;
  uint64_t nav_deadline_missed() const;
  std::vector<SurveyStation> surveys() const;
  // The truth sample at exactly `time_ns` (the capsule's output grid), if one was seen.
  std::optional<Truth> truth_at(uint64_t time_ns) const;
  // Wakes every waiter on the views (e.g. on a signal).
  void notify();
  // From now on missed deadlines are not counted (the run stopped: nothing is due any more).
  void freeze_deadlines() { deadlines_frozen_ = true; }

 private:
  bus::Reader<StationStats> stations_in_;
  bus::Reader<StreamStats> streams_in_;
  bus::Reader<NavState> nav_in_;
  bus::Reader<MotorStatus> motor_in_, motor_surface_in_;
  bus::Reader<SurveyStation> survey_in_;
  bus::Reader<Truth> truth_in_;
  mutable std::mutex mu_;
  uint64_t nav_samples_ = 0;
  int32_t deadline_missed_ = 0;
  std::atomic<bool> deadlines_frozen_{false};
  std::vector<SurveyStation> surveys_;
  std::map<uint64_t, Truth> truth_;  // by time
};

}  // namespace ridanet::cli
