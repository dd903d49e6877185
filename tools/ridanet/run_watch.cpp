#include "tools/ridanet/run_watch.hpp"

#include <algorithm>

#include "services/kit/endpoints.hpp"

namespace ridanet::cli {

namespace {
constexpr std::size_t kTruthHistory = 20000;  // > 1 h of a 5 Hz capsule
}

RunWatch::RunWatch(bus::Participant& p) {
  bus::Reader<StationStats>::Handlers hs;
  hs.on_data = [this](const StationStats& s, const bus::SampleInfo&) { stations.put(s); };
  stations_in_ = kit::open_reader(p, topics::station_stats, std::move(hs));
  bus::Reader<StreamStats>::Handlers hst;
  hst.on_data = [this](const StreamStats& s, const bus::SampleInfo&) { streams.put(s); };
  streams_in_ = kit::open_reader(p, topics::stream_stats, std::move(hst));
  bus::Reader<NavState>::Handlers hn;
  hn.on_data = [this](const NavState& s, const bus::SampleInfo&) {
    {
      std::lock_guard lk(mu_);
      ++nav_samples_;
    }
    nav.put(s);
  };
  hn.on_deadline_missed = [this](const bus::DeadlineMissedStatus& s) {
    if (deadlines_frozen_) return;
    std::lock_guard lk(mu_);
    deadline_missed_ = s.total_count;
  };
  nav_in_ = kit::open_reader(p, topics::nav_state, std::move(hn));
  bus::Reader<MotorStatus>::Handlers hm;
  hm.on_data = [this](const MotorStatus& s, const bus::SampleInfo&) { motor.put(s); };
  motor_in_ = kit::open_reader(p, topics::bha_motor_status, std::move(hm));
  bus::Reader<MotorStatus>::Handlers hms;
  hms.on_data = [this](const MotorStatus& s, const bus::SampleInfo&) { motor_at_surface.put(s); };
  motor_surface_in_ = kit::open_reader(p, topics::surface_motor_status, std::move(hms));
  bus::Reader<SurveyStation>::Handlers hv;
  hv.on_data = [this](const SurveyStation& s, const bus::SampleInfo&) {
    std::lock_guard lk(mu_);
    surveys_.push_back(s);
  };
  survey_in_ = kit::open_reader(p, topics::survey, std::move(hv));
  bus::Reader<Truth>::Handlers ht;
  ht.on_data = [this](const Truth& t, const bus::SampleInfo&) {
    std::lock_guard lk(mu_);
    truth_[t.time_ns] = t;
    while (truth_.size() > kTruthHistory) truth_.erase(truth_.begin());
  };
  // Every truth sample, not only the latest: reliable, keep all.
  truth_in_ = p.reader<Truth>(topics::kTruth, bus::Qos::reliable_keep_all(), std::move(ht));
}

std::size_t RunWatch::ready(std::size_t n) const {
  return stations.count_if([n](const StationStats& s) {
    return s.station_id < n && s.neighbours_heard >= s.neighbours_expected;
  });
}

bool RunWatch::all_reported_since(std::size_t n,
                                  kit::LatestByKey<StationStats>::Clock::time_point since,
                                  const std::set<uint32_t>& gone) const {
  for (uint32_t i = 0; i < n; ++i) {
    if (gone.count(i)) continue;
    const auto t = stations.arrived(i);
    if (!t || *t < since) return false;
  }
  return true;
}

RunWatch::Progress RunWatch::decided_progress(std::size_t n, const std::set<uint32_t>& gone) const {
  Progress p;
  int64_t least = INT64_MAX;
  for (uint32_t i = 0; i < n; ++i) {
    if (gone.count(i)) {
      ++p.finished;
      continue;
    }
    const auto s = stations.get(i);
    if (!s) return {p.finished, -1};
    if (s->finished) ++p.finished;
    least = std::min(least, static_cast<int64_t>(s->model_time_ns));
  }
  p.min_model_ns = n == 0 ? -1 : least;
  return p;
}

double RunWatch::max_lag_s() const {
  uint64_t worst = 0;
  for (const auto& e : stations.snapshot()) worst = std::max(worst, e.sample.max_lag_ns);
  return static_cast<double>(worst) * 1e-9;
}

std::vector<StationView> RunWatch::station_views() const {
  std::vector<StationView> v;
  for (const auto& e : stations.snapshot())
    v.push_back({e.sample, e.age_s, e.arrivals.silent_after()});
  return v;
}

uint64_t RunWatch::nav_samples() const {
  std::lock_guard lk(mu_);
  return nav_samples_;
}

uint64_t RunWatch::nav_deadline_missed() const {
  std::lock_guard lk(mu_);
  return static_cast<uint64_t>(deadline_missed_);
}

std::vector<SurveyStation> RunWatch::surveys() const {
  std::lock_guard lk(mu_);
  return surveys_;
}

std::optional<Truth> RunWatch::truth_at(uint64_t time_ns) const {
  std::lock_guard lk(mu_);
  auto it = truth_.find(time_ns);
  if (it == truth_.end()) return std::nullopt;
  return it->second;
}

void RunWatch::notify() {
  stations.notify();
}

}  // namespace ridanet::cli
