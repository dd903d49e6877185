// ridanet-navigator: the surface navigator. It reads the samples the relay chain delivered
// (surface/imu, and the encoder count latched with each, surface/encoder), puts them in sequence
// order, and runs the online navigator (nav/online_navigator.hpp): stops found in the data,
// coarse alignment, ZUPT and R-IDA updates, gaps as prediction only. At each stop it sends the
// R-IDA rotation as a signed command on surface/motor_cmd; it publishes surface/nav_state at
// 10 Hz of model time (deadline QoS) and surface/survey at the end of each stop. Every sample it
// consumed goes to RUN_DIR/navigator-input.csv, so `ridanet nav FILE --format increments`
// replays the run offline; its counters and final state go to RUN_DIR/navigator.json.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "bha/command_auth.hpp"
#include "bha/command_retry.hpp"
#include "bha/imu_flags.hpp"
#include "nav/imu_preset.hpp"
#include "nav/imu_simulator.hpp"
#include "nav/increment_csv.hpp"
#include "nav/online_navigator.hpp"
#include "nav/online_navigator_preset.hpp"
#include "nav/survey.hpp"
#include "services/kit/drilling_plan_options.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/service_run.hpp"

using namespace ridanet;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Options {
  kit::ServiceOptions service;
  std::string run_dir = ".";
  std::string key_file;          // default RUN_DIR/motor.key
  std::string imu = "memsense";  // the sensor the filter is tuned to
  uint32_t capsule_id = 1;
  uint32_t motor_id = 1;
  double lat_deg = nav::kThesisLabLatitude_deg;
  double lon_deg = nav::kThesisLabLongitude_deg;
  double height_m = nav::kThesisLabHeight_m;
  double declination_deg = nav::kThesisDeclination_deg;
  double alignment_s = 30.0;
  double rida_after_static_s = 40.0;
  double rida_duration_s = 60.0;
  double rida_rate_dps = 281.25;
  double nav_rate_hz = 10.0;
  double hold_s = 3.0;  // how long a gap in the sequence is waited for before it is bridged
  double md_m = 0.0;
  bool no_rotation = false;
  std::string aiding = "rida";        // rida | rida+mag
  std::string mag_reference = "wmm";  // with rida+mag: wmm | ifr
  // --well: the surveys' md from the drilling plan the capsule follows (the rig's depth), and
  // their positions by minimum curvature from its start point (the tie-on).
  kit::DrillingPlanOptions plan;
};

nav::OnlineNavigatorConfig nav_config(const Options& o) {
  nav::OnlineNavigatorConfig c;
  c.lat_rad = o.lat_deg * kDeg;
  c.lon_rad = o.lon_deg * kDeg;
  c.height_m = o.height_m;
  c.declination_rad = o.declination_deg * kDeg;
  c.alignment_s = o.alignment_s;
  c.request_rotation = !o.no_rotation;
  c.rida_request_after_static_s = o.rida_after_static_s;
  c.rida_rate_radps = o.rida_rate_dps * kDeg;
  c.rida_duration_s = o.rida_duration_s;
  const nav::ImuPreset preset = nav::imu_preset_by_name(o.imu);
  nav::apply_sensor_preset(c, preset);
  if (o.aiding == "rida+mag") {
    c.magnetometer = nav::site_magnetometer_aiding(
        c, preset, nav::magnetic_reference_from_string(o.mag_reference));
  }
  return c;
}

NavMode wire_mode(nav::OnlineMode m) {
  switch (m) {
    case nav::OnlineMode::kAligning:
      return NavMode::NAV_ALIGNING;
    case nav::OnlineMode::kZupt:
      return NavMode::NAV_ZUPT;
    case nav::OnlineMode::kRida:
      return NavMode::NAV_RIDA;
    case nav::OnlineMode::kOutage:
      return NavMode::NAV_OUTAGE;
    case nav::OnlineMode::kNavigating:
      return NavMode::NAV_NAVIGATING;
  }
  return NavMode::NAV_IDLE;
}

NavState to_wire(const nav::OnlineNavigator& n, uint32_t capsule_id) {
  const auto out = n.output();
  NavState s;
  s.capsule_id = capsule_id;
  s.time_ns = out.time_ns;
  s.mode = out.aligned ? wire_mode(out.mode) : NavMode::NAV_ALIGNING;
  s.roll_rad = out.attitude.roll_rad;
  s.pitch_rad = out.attitude.pitch_rad;
  s.azimuth_rad = out.attitude.azimuth_rad;
  s.sigma_roll_rad = out.attitude_sigma_rad[0];
  s.sigma_pitch_rad = out.attitude_sigma_rad[1];
  s.sigma_azimuth_rad = out.attitude_sigma_rad[2];
  for (int i = 0; i < 3; ++i) {
    s.vel_ned_mps[i] = out.vel_ned_mps[i];
    s.sigma_vel_mps[i] = out.vel_sigma_mps[i];
    s.accel_bias_mps2[i] = out.accel_bias_mps2[i];
    s.gyro_bias_radps[i] = out.gyro_bias_radps[i];
  }
  const auto& cfg = n.config();
  s.lat_rad = cfg.lat_rad;
  s.lon_rad = cfg.lon_rad;
  s.height_m = cfg.height_m;
  return s;
}

// Delivered samples in sequence order: a sample is consumed when it is the next sequence (and
// its encoder count is in, when one was latched), or when a later sample has waited `hold` for
// the gap before it to fill; a sample older than what was consumed came too late to use.
class SequenceOrder {
 public:
  void imu(const DeliveredImu& d, int64_t mono) {
    std::lock_guard lk(mu_);
    if (consumed_any_ && d.sample.sequence_number < next_) {
      ++late_;
      return;
    }
    pending_.emplace(d.sample.sequence_number, Entry{d.sample, mono});
  }
  void encoder(const DeliveredEncoder& e) {
    std::lock_guard lk(mu_);
    encoder_[e.sample.sequence_number] = e.sample.angle_rad;
  }
  // The next sample to consume, if one is ready at `mono`.
  std::optional<nav::IncrementRow> next(int64_t mono, int64_t hold_ns) {
    std::lock_guard lk(mu_);
    if (pending_.empty()) return std::nullopt;
    auto it = pending_.begin();
    const bool in_order = !consumed_any_ || it->first == next_;
    if (!in_order && mono - it->second.arrived_mono < hold_ns) return std::nullopt;
    const auto& s = it->second.sample;
    std::optional<double> enc;
    if (auto e = encoder_.find(it->first); e != encoder_.end()) enc = e->second;
    // An encoder count was latched with it: wait for it as for a gap.
    if (!enc && (s.flags & bha::kImuFlagEncoderLatched) != 0 &&
        mono - it->second.arrived_mono < hold_ns)
      return std::nullopt;
    nav::IncrementRow row;
    row.seq = it->first;
    row.sample.time_ns = s.sample_time_ns;
    row.sample.interval_ns = s.interval_ns;
    for (int i = 0; i < 3; ++i) {
      row.sample.gyro_radps[i] = s.gyro_radps[i];
      row.sample.accel_mps2[i] = s.accel_mps2[i];
      row.sample.mag_ut[i] = s.mag_ut[i];
    }
    row.sample.encoder_rad = enc;
    if (consumed_any_ && it->first != next_) skipped_ += it->first - next_;
    next_ = it->first + 1;
    consumed_any_ = true;
    encoder_.erase(encoder_.begin(), encoder_.upper_bound(it->first));
    pending_.erase(it);
    return row;
  }
  // The monotonic instant the head of the queue stops waiting (INT64_MAX: nothing waits).
  int64_t next_deadline(int64_t hold_ns) const {
    std::lock_guard lk(mu_);
    if (pending_.empty()) return INT64_MAX;
    return pending_.begin()->second.arrived_mono + hold_ns;
  }
  uint64_t late() const {
    std::lock_guard lk(mu_);
    return late_;
  }
  uint64_t skipped() const {
    std::lock_guard lk(mu_);
    return skipped_;
  }

 private:
  struct Entry {
    ImuSample sample;
    int64_t arrived_mono;
  };
  mutable std::mutex mu_;
  std::map<uint32_t, Entry> pending_;
  std::map<uint32_t, double> encoder_;
  uint32_t next_ = 0;
  bool consumed_any_ = false;
  uint64_t late_ = 0, skipped_ = 0;
};

nlohmann::json quantiles(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  return {{"p50", at(0.5)}, {"p99", at(0.99)}, {"max", v.back()}, {"count", v.size()}};
}

int run(const Options& o, kit::ServiceRun& svc) {
  const std::filesystem::path dir(o.run_dir);
  const auto key_path = o.key_file.empty() ? (dir / "motor.key").string() : o.key_file;
  const auto key = bha::load_command_key_file(key_path);
  auto& p = svc.participant();
  SequenceOrder order;
  bus::Reader<DeliveredImu>::Handlers hi;
  hi.on_data = [&](const DeliveredImu& d, const bus::SampleInfo&) {
    if (d.capsule_id != o.capsule_id || d.status != IntegrityStatus::INTEGRITY_OK) return;
    order.imu(d, kit::monotonic_ns());
    svc.wake();
  };
  auto imu_in = kit::open_reader(p, topics::surface_imu, std::move(hi));
  bus::Reader<DeliveredEncoder>::Handlers he;
  he.on_data = [&](const DeliveredEncoder& e, const bus::SampleInfo&) {
    if (e.motor_id != o.motor_id) return;
    order.encoder(e);
    svc.wake();
  };
  auto encoder_in = kit::open_reader(p, topics::surface_encoder, std::move(he));
  auto nav_out = kit::open_writer(p, topics::nav_state);
  auto survey_out = kit::open_writer(p, topics::survey);
  auto cmd_out = kit::open_writer(p, topics::surface_motor_cmd);
  // A command is sent again until the motor's relayed status names it (bha/command_retry.hpp).
  std::mutex retry_mu;
  bha::CommandRetry retry;
  bus::Reader<MotorStatus>::Handlers hs;
  hs.on_data = [&](const MotorStatus& st, const bus::SampleInfo&) {
    if (st.motor_id != o.motor_id) return;
    std::lock_guard lk(retry_mu);
    const auto before = retry.outcome();
    const auto now = retry.on_status(st);
    if (before == bha::CommandRetry::Outcome::pending && now != before)
      fmt::print(
          stderr, "navigator: R-IDA command {} {} by the motor ({} re-sends)\n", st.last_command_id,
          now == bha::CommandRetry::Outcome::accepted ? "accepted" : "rejected", retry.resends());
  };
  auto status_in = kit::open_reader(p, topics::surface_motor_status, std::move(hs));

  nav::OnlineNavigator navigator(nav_config(o));
  navigator.set_measured_depth_m(o.md_m);
  // The string's figures do not change md; the plan is only asked for depth and the tie-on.
  nav::DrillingMotionParams no_string;
  no_string.ramp_s = 0.0;
  const auto plan =
      kit::make_drilling_plan(o.plan, no_string, o.lat_deg * kDeg, o.lon_deg * kDeg, o.height_m);
  std::vector<nav::SurveyStation> surveyed;
  std::set<int> rida_stands;  // connections (plan stands) that had their R-IDA
  nlohmann::json surveys_json = nlohmann::json::array();
  std::ofstream csv(dir / "navigator-input.csv");
  nav::write_increment_csv_header(csv);

  const auto clock = svc.wait_for_start();
  if (!clock) return 0;
  const auto hold_ns = static_cast<int64_t>(o.hold_s * 1e9 / clock->scale());
  // 10 Hz of real time whatever the time scale: the deadline QoS is in real time too.
  const auto nav_period = static_cast<int64_t>(1e9 / o.nav_rate_hz);
  int64_t next_nav_mono = 0;
  uint32_t command_id = 0;
  uint64_t nav_published = 0, commands = 0;
  // Benchmarks: the age of each published state (model time now - the sample time it
  // describes: capsule sample -> navigator publish) and the filter's cost per sample.
  std::vector<double> age_ms, cost_us;
  uint32_t survey_index = 0;
  auto publish_survey = [&](const nav::OnlineSurvey& sv) {
    SurveyStation st;
    st.well_id = o.capsule_id;
    st.station_index = survey_index++;
    st.md_m = sv.md_m;
    st.inc_rad = sv.inclination_rad;
    st.azi_rad = sv.azimuth_rad;
    st.sigma_inc_rad = sv.inclination_sigma_rad;
    st.sigma_azi_rad = sv.azimuth_sigma_rad;
    if (plan) {
      // The rig's depth when the pumps went off (the stop's start): the string stands still
      // from then on, while the stop's last quiet sample may already be a few cm into the
      // next stand (the string's speed ramps up from rest).
      st.md_m = plan->md_at(static_cast<double>(sv.start_ns) * 1e-9);
      // Minimum curvature through every survey so far, from the plan's start (the tie-on).
      const auto tie = plan->path().at_md(plan->start_md_m());
      surveyed.push_back({st.md_m, sv.inclination_rad, sv.azimuth_rad});
      if (surveyed.size() > 1 && !(surveyed.back().md_m > surveyed[surveyed.size() - 2].md_m)) {
        // Two stops at one depth (a stop split by a pause): the later survey replaces it.
        surveyed.erase(surveyed.end() - 2);
      }
      const auto pts = nav::minimum_curvature(surveyed, {tie.tvd_m, tie.north_m, tie.east_m});
      st.tvd_m = pts.back().tvd_m;
      st.north_m = pts.back().north_m;
      st.east_m = pts.back().east_m;
      st.dls_rad_per_m = pts.back().dogleg_severity_radpm;
    }
    survey_out.write(st);
    surveys_json.push_back({{"station_index", st.station_index},
                            {"stop_index", sv.stop_index},
                            {"start_s", static_cast<double>(sv.start_ns) * 1e-9},
                            {"end_s", static_cast<double>(sv.end_ns) * 1e-9},
                            {"rotated", sv.rotated},
                            {"md_m", st.md_m},
                            {"inc_rad", st.inc_rad},
                            {"azi_rad", st.azi_rad},
                            {"sigma_inc_rad", st.sigma_inc_rad},
                            {"sigma_azi_rad", st.sigma_azi_rad},
                            {"tvd_m", st.tvd_m},
                            {"north_m", st.north_m},
                            {"east_m", st.east_m}});
    fmt::print(stderr,
               "navigator: survey {} at md {:.1f} m: inc {:.3f} ± {:.3f}°, azi {:.3f} ± {:.3f}°\n",
               st.station_index, st.md_m, st.inc_rad / kDeg, st.sigma_inc_rad / kDeg,
               st.azi_rad / kDeg, st.sigma_azi_rad / kDeg);
    if (sv.magnetic_taken) {
      const auto& m = sv.magnetic;
      fmt::print(stderr,
                 "navigator: survey {} magnetometer: |B| {:+.3f} uT (tol {:.3f}), dip {:+.3f}° "
                 "(tol {:.3f}), heading innovation {:+.3f} ± {:.3f}°: {}\n",
                 st.station_index, m.quality.total_error_ut, m.quality.total_tolerance_ut,
                 m.quality.dip_error_rad / kDeg, m.quality.dip_tolerance_rad / kDeg,
                 m.heading.innovation_rad / kDeg, m.heading.sigma_rad / kDeg,
                 m.applied             ? "applied"
                 : !m.quality.passed() ? "flagged by the field-quality check, not used"
                                       : "gated out");
    }
  };
  while (!svc.stopping()) {
    const int64_t mono = kit::monotonic_ns();
    while (auto row = order.next(mono, hold_ns)) {
      nav::write_increment_csv_row(csv, row->seq, row->sample);
      if (plan)
        navigator.set_measured_depth_m(
            plan->md_at(static_cast<double>(row->sample.time_ns) * 1e-9));
      const int64_t t0 = kit::monotonic_ns();
      const auto step = navigator.push(row->sample);
      cost_us.push_back(static_cast<double>(kit::monotonic_ns() - t0) * 1e-3);
      if (step.survey) publish_survey(*step.survey);
      // With the rig's schedule (the plan), one R-IDA per connection, and only one that ends
      // before drilling resumes: a stop split in two (a transient in the data) must not spin
      // the motor on top of the string's rotation, which clips the gyros (docs/drilling.md).
      std::optional<std::string> held;
      if (step.rotation && plan) {
        const double now_s = static_cast<double>(row->sample.time_ns) * 1e-9;
        const auto here = plan->point_at(now_s);
        const auto after = plan->point_at(now_s + step.rotation->duration_s);
        if (here.phase != nav::DrillingPhase::kStop || after.phase != nav::DrillingPhase::kStop ||
            after.stand != here.stand)
          held = "drilling resumes before the rotation would end";
        else if (rida_stands.count(here.stand) != 0)
          held = "this connection had its rotation";
        else
          rida_stands.insert(here.stand);
        if (held)
          fmt::print(stderr, "navigator: stop {}: no R-IDA command: {} (the rig's schedule)\n",
                     step.rotation->stop_index, *held);
      }
      if (step.rotation && !held) {
        MotorCommand c;
        c.motor_id = o.motor_id;
        // Strictly increasing within the run, also across a navigator restart.
        command_id = std::max<uint32_t>(
            command_id + 1, static_cast<uint32_t>(std::max<int64_t>(1, clock->now() / 10'000'000)));
        c.command_id = command_id;
        c.mode = MotorMode::MOTOR_CONSTANT_RATE;
        c.rate_radps = step.rotation->rate_radps;
        c.duration_s = step.rotation->duration_s;
        c.issued_time_ns = static_cast<uint64_t>(std::max<int64_t>(0, clock->now()));
        bha::sign_command(key, c);
        cmd_out.write(c);
        {
          // Of no use once the rotation would have ended: give up then (real time).
          const int64_t m = kit::monotonic_ns();
          std::lock_guard lk(retry_mu);
          retry.sent(c, m, m + static_cast<int64_t>(c.duration_s * 1e9 / clock->scale()));
        }
        ++commands;
        fmt::print(
            stderr,
            "navigator: stop {} static for {:.0f} s: R-IDA command {} ({:.2f} °/s for {:.0f} s)\n",
            step.rotation->stop_index, o.rida_after_static_s, c.command_id, c.rate_radps / kDeg,
            c.duration_s);
      }
    }
    const int64_t now_mono = kit::monotonic_ns();
    if (now_mono >= next_nav_mono) {
      if (navigator.counters().samples > 0) {
        const auto state = to_wire(navigator, o.capsule_id);
        nav_out.write(state);
        ++nav_published;
        age_ms.push_back(static_cast<double>(clock->now() - static_cast<int64_t>(state.time_ns)) *
                         1e-6);
      }
      next_nav_mono = now_mono + nav_period;
    }
    int64_t next_retry_mono = 0;
    {
      std::lock_guard lk(retry_mu);
      if (auto again = retry.due(now_mono)) {
        // With the rig's schedule: not once the rotation would no longer end within this stop
        // (it would spin the motor on top of the string's rotation, as at issue above).
        bool in_stop = true;
        if (plan) {
          const double now_s = static_cast<double>(clock->now()) * 1e-9;
          const auto here = plan->point_at(now_s);
          const auto after = plan->point_at(now_s + again->duration_s);
          in_stop = here.phase == nav::DrillingPhase::kStop &&
                    after.phase == nav::DrillingPhase::kStop && after.stand == here.stand;
        }
        if (in_stop) {
          cmd_out.write(*again);
          fmt::print(stderr, "navigator: R-IDA command {} sent again (no verdict seen)\n",
                     again->command_id);
        } else {
          retry.abandon();
          fmt::print(stderr,
                     "navigator: R-IDA command {} not sent again: drilling resumes before the "
                     "rotation would end (the rig's schedule)\n",
                     again->command_id);
        }
      }
      next_retry_mono = retry.next_due_ns();
    }
    const int64_t wake = std::min({next_nav_mono, order.next_deadline(hold_ns), next_retry_mono});
    svc.sleep_until(wake);
  }
  if (auto sv = navigator.finish()) publish_survey(*sv);
  std::unique_lock retry_lk(retry_mu);  // the status reader is still open
  csv.flush();
  const auto out = navigator.output();
  const auto& c = navigator.counters();
  nlohmann::json j = {
      {"samples", c.samples},
      {"refused", c.refused},
      {"gaps", c.gaps},
      {"missing_samples", c.missing_samples},
      {"late_unused", order.late()},
      {"skipped", order.skipped()},
      {"stops", c.stops},
      {"rotations_requested", c.rotations_requested},
      {"commands_sent", commands},
      {"commands_resent", retry.resends()},
      {"commands_acknowledged", retry.acknowledged()},
      {"commands_abandoned", retry.abandoned()},
      {"surveys", c.surveys},
      {"aiding", o.aiding},
      {"magnetic_surveys", c.magnetic_surveys},
      {"magnetic_applied", c.magnetic_applied},
      {"magnetic_flagged", c.magnetic_flagged},
      {"nav_state_published", nav_published},
      {"nav_state_age_ms", quantiles(age_ms)},
      {"cost_per_sample_us", quantiles(cost_us)},
      {"aligned", out.aligned},
      {"final_time_ns", out.time_ns},
      {"final_mode", std::string(nav::to_string(out.mode))},
      {"final_roll_deg", out.attitude.roll_rad / kDeg},
      {"final_pitch_deg", out.attitude.pitch_rad / kDeg},
      {"final_azimuth_deg", out.attitude.azimuth_rad / kDeg},
      {"final_azimuth_sigma_deg", out.attitude_sigma_rad[2] / kDeg},
      {"survey_stations", surveys_json},
      // The same samples through the same filter, offline.
      {"replay_command",
       fmt::format("ridanet nav {} --format increments --imu {} --alignment-s {} "
                   "--rida-request-after-s {} --rida-duration-s {} --rida-rate-dps {} --lat-deg {} "
                   "--lon-deg {} --height-m {} --declination-deg {} --aiding {} "
                   "--mag-reference {} --json",
                   (dir / "navigator-input.csv").string(), o.imu, o.alignment_s,
                   o.rida_after_static_s, o.rida_duration_s, o.rida_rate_dps, o.lat_deg, o.lon_deg,
                   o.height_m, o.declination_deg, o.aiding, o.mag_reference)}};
  std::ofstream(dir / "navigator.json") << j.dump(2) << "\n";
  fmt::print(stderr, "navigator: {}\n", j.dump());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ridanet-navigator: the surface navigator (alignment, ESKF with ZUPT / R-IDA, surveys)"};
  Options o;
  kit::add_service_options(app, o.service);
  app.add_option("--run-dir", o.run_dir,
                 "Run folder: navigator-input.csv and navigator.json go here")
      ->capture_default_str();
  app.add_option("--key", o.key_file, "Command key file (default: RUN_DIR/motor.key)");
  app.add_option("--imu", o.imu, "The capsule's sensor preset, which the filter is tuned to")
      ->check(CLI::IsMember({"memsense", "adis16488a", "stim300"}))
      ->capture_default_str();
  app.add_option("--capsule-id", o.capsule_id)->capture_default_str();
  app.add_option("--motor-id", o.motor_id)->capture_default_str();
  app.add_option("--lat-deg", o.lat_deg)->capture_default_str();
  app.add_option("--lon-deg", o.lon_deg)->capture_default_str();
  app.add_option("--height-m", o.height_m)->capture_default_str();
  app.add_option("--declination-deg", o.declination_deg, "Magnetic declination, east +")
      ->capture_default_str();
  app.add_option("--alignment-s", o.alignment_s, "Static data averaged for the coarse alignment")
      ->capture_default_str();
  app.add_option("--rida-after-s", o.rida_after_static_s,
                 "Command the R-IDA rotation once a stop has been static this long")
      ->capture_default_str();
  app.add_option("--rida-duration-s", o.rida_duration_s, "R-IDA rotation length")
      ->capture_default_str();
  app.add_option("--rida-rate-dps", o.rida_rate_dps, "R-IDA rotation rate (thesis: 281.25)")
      ->capture_default_str();
  app.add_flag("--no-rotation", o.no_rotation, "Never command a rotation (ZUPT only)");
  app.add_option("--aiding", o.aiding,
                 "rida | rida+mag (adds one magnetometer survey and heading update per rotation)")
      ->check(CLI::IsMember({"rida", "rida+mag"}))
      ->capture_default_str();
  app.add_option("--mag-reference", o.mag_reference,
                 "rida+mag: the reference field's uncertainty model, wmm | ifr")
      ->check(CLI::IsMember({"wmm", "ifr"}))
      ->capture_default_str();
  app.add_option("--nav-rate-hz", o.nav_rate_hz, "surface/nav_state rate (real time)")
      ->capture_default_str();
  app.add_option("--hold-s", o.hold_s,
                 "How long a gap is waited for before it is bridged (model s)")
      ->capture_default_str();
  app.add_option("--md-m", o.md_m, "Measured depth of the surveys (without --well)")
      ->capture_default_str();
  kit::add_drilling_plan_options(app, o.plan);
  CLI11_PARSE(app, argc, argv);
  kit::ServiceRun svc("ridanet-navigator");
  try {
    svc.start(o.service);
    return run(o, svc);
  } catch (const nav::CsvError& e) {
    fmt::print(stderr, "ridanet-navigator: {}\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "ridanet-navigator: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "ridanet-navigator: error: {}\n", e.what());
    return 1;
  }
}
