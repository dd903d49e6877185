// `ridanet nav`: the navigator offline.
//   ridanet nav FILE [--method rida|zupt|none] [--skip-bad-rows] ...   replay a record, CSV out
//   ridanet nav --monte-carlo --runs N --imu memsense|adis16488a|stim300 [--json] [--seed S]
//   ridanet nav FILE --format increments [--json] ...   delivered increments, online navigator
// Replay reads the thesis' 9-column text or ridanet's own record (nav/record_reader.hpp) and
// writes one CSV row per filter epoch (10 Hz by default) to stdout or --output. A bad row stops
// the run with its line number (exit 2) unless --skip-bad-rows, which skips and counts it.
// The Monte Carlo runs the thesis experiment (nav/monte_carlo.hpp) and prints its table, or JSON
// with --json. Progress goes to stderr. `--format increments` replays the delivered-increment
// CSV a navigator service wrote (nav/increment_csv.hpp) through nav/online_navigator, which finds
// the stops itself: the same CSV rows, one per sample; --json prints the final attitude, stops,
// rotation requests and surveys instead.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nav/attitude.hpp"
#include "nav/imu_preset.hpp"
#include "nav/imu_simulator.hpp"
#include "nav/increment_csv.hpp"
#include "nav/monte_carlo.hpp"
#include "nav/navigator.hpp"
#include "nav/online_navigator.hpp"
#include "nav/online_navigator_preset.hpp"
#include "nav/record_reader.hpp"
#include "tools/ridanet/commands.hpp"

namespace ridanet::cli {
namespace {

// Thesis results (section 3.1.5, Fig. 3.7): mean azimuth error after R-IDA / ZUPT.
constexpr double kThesisRidaMeanAzimuthError_deg = 0.9802;
constexpr double kThesisZuptMeanAzimuthError_deg = 1.6720;

struct NavArgs {
  std::string file;
  std::string format = "auto";
  std::string method = "rida";
  std::string imu = "memsense";
  std::string output;
  bool skip_bad_rows = false;
  std::optional<double> lat_deg, lon_deg, height_m, declination_deg;
  double alignment_s = nav::kThesisStaticDuration_s;
  std::optional<double> azimuth_deg;
  std::vector<std::string> outages;
  std::optional<double> rida_rate_dps;
  double rida_start_s = nav::kThesisStaticDuration_s;
  double thesis_accel_scale = 9.80665;
  double update_interval_s = 0.1;
  // Increments (online navigator).
  double rida_request_after_s = 120.0;
  double rida_duration_s = nav::kThesisRotationDuration_s;
  // Monte Carlo.
  bool monte_carlo = false;
  int runs = 30;
  std::uint64_t seed = 1;
  bool json = false;
  bool quiet = false;
  std::string aiding = "rida";
  std::string mag_reference = "wmm";
  double stop_s = nav::kThesisRotationDuration_s;
  bool estimated_linearization = false;
  bool current_attitude_jacobian = false;
  bool still_stop = false;
  bool scale_from_prior = false;
  bool track_reference_tilt = false;
  std::string encoder_reading = "truncating";
  std::string table_position_error = "none";
  double table_roll_deg = 0.0;
  double table_pitch_deg = 0.0;
};

[[noreturn]] void bad_input(const std::string& what) {
  std::fprintf(stderr, "ridanet nav: error: %s\n", what.c_str());
  throw Exit{2};
}

// The value of a two-way option by its name; anything else is refused naming both.
template <typename E>
E choice(const char* option, const std::string& value, std::pair<const char*, E> a,
         std::pair<const char*, E> b) {
  if (value == a.first) return a.second;
  if (value == b.first) return b.second;
  bad_input(std::string(option) + " '" + value + "': use " + a.first + " or " + b.first);
}

nav::TimeInterval parse_outage(const std::string& s) {
  const auto colon = s.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    std::size_t used = 0;
    const double a = std::stod(s.substr(0, colon), &used);
    const double b = std::stod(s.substr(colon + 1));
    if (!(b > a)) throw std::invalid_argument("empty");
    return {a, b};
  } catch (const std::exception&) {
    bad_input("--outage '" + s + "' must be START:END in seconds with END > START, e.g. 120:135");
  }
}

constexpr const char* kNavCsvHeader =
    "time_s,mode,roll_deg,pitch_deg,azimuth_deg,vel_n_mps,vel_e_mps,vel_d_mps,lat_deg,"
    "lon_deg,height_m,sigma_tilt_n_deg,sigma_tilt_e_deg,sigma_azimuth_deg,"
    "gyro_bias_x_dph,gyro_bias_y_dph,gyro_bias_z_dph,gyro_scale_z_ppm\n";

// One row of the nav CSV (both navigators print the same columns).
void write_row(std::ostream& out, double time_s, std::string_view mode, const nav::EulerAngles& att,
               const Eigen::Vector3d& vel, double lat_rad, double lon_rad, double height_m,
               const Eigen::Vector3d& eps_sigma_rad, const Eigen::Vector3d& gyro_bias_radps,
               double gyro_scale_z) {
  constexpr double kDph = nav::kRadToDeg * 3600.0;
  out << fmt::format(
      "{:.4f},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.9f},{:.9f},{:.3f},{:.6f},{:.6f},"
      "{:.6f},{:.3f},{:.3f},{:.3f},{:.1f}\n",
      time_s, mode, att.roll_rad * nav::kRadToDeg, att.pitch_rad * nav::kRadToDeg,
      att.azimuth_rad * nav::kRadToDeg, vel.x(), vel.y(), vel.z(), lat_rad * nav::kRadToDeg,
      lon_rad * nav::kRadToDeg, height_m, eps_sigma_rad.x() * nav::kRadToDeg,
      eps_sigma_rad.y() * nav::kRadToDeg, eps_sigma_rad.z() * nav::kRadToDeg,
      gyro_bias_radps.x() * kDph, gyro_bias_radps.y() * kDph, gyro_bias_radps.z() * kDph,
      gyro_scale_z * 1e6);
}

nlohmann::json magnetometer_json(const nav::MonteCarloResult& r) {
  return {{"surveys", r.mag_surveys},
          {"surveys_applied", r.mag_surveys_applied},
          {"surveys_failed_qc", r.mag_surveys_failed_qc},
          {"error_budget_1sigma_deg",
           {{"reference_declination", r.mag_declination_sigma_deg},
            {"survey_measurement", r.mag_heading_sigma_deg},
            {"tilt_times_tan_dip", r.mag_tilt_share_deg}}}};
}

nlohmann::json per_state_json(const nav::PerStateNees& n, bool median = false) {
  nlohmann::json j = nlohmann::json::object();
  for (int i = 0; i < nav::kStateCount; ++i) {
    // States the method never holds (zero variance: the encoder reference without R-IDA) are
    // left out rather than reported as a perfect 0.
    if (n.used(i)) {
      j[std::string(nav::state_name(i))] = median ? n.median(i) : n.mean(i);
    }
  }
  return j;
}

void run_monte_carlo(const NavArgs& a) {
  if (a.runs < 1) bad_input("--runs must be >= 1");
  if (!(a.stop_s > 0.0)) bad_input("--stop-s must be > 0");
  nav::MonteCarloConfig mc;
  try {
    mc.preset = nav::imu_preset_by_name(a.imu);
  } catch (const std::invalid_argument& e) {
    bad_input(std::string("--imu: ") + e.what());
  }
  if (a.aiding != "rida" && a.aiding != "zupt" && a.aiding != "rida+mag") {
    bad_input("--aiding '" + a.aiding + "': use rida, zupt or rida+mag");
  }
  try {
    mc.mag_reference = nav::magnetic_reference_from_string(a.mag_reference);
  } catch (const std::invalid_argument& e) {
    bad_input(std::string("--mag-reference: ") + e.what());
  }
  mc.magnetometer_heading = a.aiding == "rida+mag";
  // The table's true azimuth (thesis: 70 deg) when given.
  if (a.azimuth_deg) mc.azimuth_deg = *a.azimuth_deg;
  // The reference outage (thesis: 120-135 s, the rotation's first 15 s) when given.
  if (a.outages.size() > 1) bad_input("--monte-carlo takes at most one --outage");
  if (!a.outages.empty()) mc.outage = parse_outage(a.outages.front());
  mc.runs = a.runs;
  mc.seed = a.seed;
  mc.rotate_s = a.stop_s;
  // The R-IDA table rate, signed (the sense of the spin), when given.
  if (a.rida_rate_dps) {
    if (!std::isfinite(*a.rida_rate_dps) || *a.rida_rate_dps == 0.0) {
      bad_input("--rida-rate-dps must be finite and non-zero (sign = sense of the spin)");
    }
    mc.rida_rate_dps = *a.rida_rate_dps;
  }
  mc.update_interval_s = a.update_interval_s;
  mc.linearize_at_rest = !a.estimated_linearization;
  mc.first_estimate_attitude = !a.current_attitude_jacobian;
  mc.zupt_residual_motion = !a.still_stop;
  mc.scale_from_prior = a.scale_from_prior;
  mc.track_reference_tilt = a.track_reference_tilt;
  using Mc = nav::MonteCarloConfig;
  mc.encoder_reading = choice<Mc::EncoderReading>("--encoder-reading", a.encoder_reading,
                                                  {"truncating", Mc::EncoderReading::kTruncating},
                                                  {"white", Mc::EncoderReading::kWhite});
  mc.table_position_error = choice<Mc::TablePositionError>(
      "--table-position-error", a.table_position_error, {"none", Mc::TablePositionError::kNone},
      {"stepper", Mc::TablePositionError::kStepper});
  if (!(std::abs(a.table_roll_deg) < 90.0) || !(std::abs(a.table_pitch_deg) < 90.0)) {
    bad_input("--table-roll-deg / --table-pitch-deg must be within (-90, 90)");
  }
  mc.table_roll_deg = a.table_roll_deg;
  mc.table_pitch_deg = a.table_pitch_deg;
  if (!a.quiet) {
    mc.progress = [](int done, int total) {
      std::fprintf(stderr, "ridanet nav: monte carlo run %d/%d\n", done, total);
    };
  }
  const nav::MonteCarloResult r = nav::run_thesis_monte_carlo(mc);
  const nav::MethodSummary& chosen = a.aiding == "zupt" ? r.zupt : r.rida;
  if (a.json) {
    nlohmann::json j;
    j["imu"] = r.imu;
    j["runs"] = r.runs;
    j["seed"] = r.seed;
    j["aiding"] = a.aiding;
    j["mag_reference"] = a.mag_reference;
    j["linearization"] = mc.linearize_at_rest ? "at_rest" : "estimated";
    j["attitude_jacobian"] =
        mc.linearize_at_rest && mc.first_estimate_attitude ? "first_estimate" : "current";
    j["zupt_residual_motion"] = mc.zupt_residual_motion;
    j["zupt_sigma_mps"] = mc.zupt_sigma_mps;
    j["gyro_scale_truth"] = mc.scale_from_prior ? "from_prior" : "preset";
    j["reference_tilt"] = mc.track_reference_tilt ? "tracked" : "untracked";
    j["encoder_reading"] = a.encoder_reading;
    j["table_position_error"] = a.table_position_error;
    j["experiment"] = {{"azimuth_deg", mc.azimuth_deg},
                       {"table_roll_deg", mc.table_roll_deg},
                       {"table_pitch_deg", mc.table_pitch_deg},
                       {"initial_azimuth_sigma_deg", mc.initial_azimuth_sigma_deg},
                       {"static_s", mc.static_s},
                       {"rotation_s", mc.rotate_s},
                       {"stop_s", mc.rotate_s},
                       {"rotation_rate_dps", mc.rida_rate_dps},
                       {"outage_s", {mc.outage.start_s, mc.outage.end_s}}};
    auto method = [&j](const std::string& name, const nav::MethodSummary& s) {
      j[name + "_mean_azimuth_error_deg"] = s.mean_abs_error_deg;
      j[name + "_rms_azimuth_error_deg"] = s.rms_error_deg;
      j[name + "_azimuth_error_std_deg"] = s.std_error_deg;
      j[name + "_azimuth_sigma_deg"] = s.mean_sigma_deg;
      j[name + "_mean_nees_azimuth"] = s.mean_nees_azimuth;
      j[name + "_azimuth_nees"] = s.mean_nees_azimuth;
      j[name + "_pooled_nees"] = s.nees.pooled_mean();
      j[name + "_per_state_nees"] = per_state_json(s.nees);
      // chi-square(1) median 0.4549 when consistent (PerStateNees::median).
      j[name + "_per_state_nees_median"] = per_state_json(s.nees, true);
      // The realised errors against the prior at the stop's first epoch: where a weakly
      // observed state's end NEES comes from (nav/monte_carlo.hpp, MethodSummary::nees_start).
      j[name + "_per_state_nees_start"] = per_state_json(s.nees_start);
      j[name + "_azimuth_errors_deg"] = s.azimuth_error_deg;
    };
    method("rida", r.rida);
    method("zupt", r.zupt);
    j["per_state_nees"] = per_state_json(chosen.nees);
    j["nees_band_95"] = {r.nees_band.low, r.nees_band.high};
    j["gyro_arw_effective_deg_per_sqrt_h"] = r.gyro_arw_rad_per_sqrt_s * nav::kRadToDeg * 60.0;
    j["azimuth_bound_deg"] = r.azimuth_bound_deg;
    j["azimuth_bound_with_prior_deg"] = r.azimuth_bound_with_prior_deg;
    j["thesis_metric_rida_deg"] = r.rida.thesis_metric_deg;
    j["thesis_metric_zupt_deg"] = r.zupt.thesis_metric_deg;
    j["thesis_metric_runs"] = r.rida.thesis_metric_runs_deg.size();
    j["thesis_rida_mean_azimuth_error_deg"] = kThesisRidaMeanAzimuthError_deg;
    j["thesis_zupt_mean_azimuth_error_deg"] = kThesisZuptMeanAzimuthError_deg;
    if (mc.magnetometer_heading) j["magnetometer"] = magnetometer_json(r);
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << fmt::format(
      "Thesis experiment ({}, {} runs, seed {}): 70 deg azimuth, 2 deg initial sigma,\n"
      "120 s static + {:g} s stop ({} at {:g} deg/s; ZUPT: static), reference outage "
      "120-135 s\n\n",
      r.imu, r.runs, r.seed, mc.rotate_s, a.aiding == "rida+mag" ? "R-IDA+mag" : "R-IDA",
      mc.rida_rate_dps);
  std::cout << fmt::format("{:<8} {:>14} {:>10} {:>10} {:>12} {:>10} {:>12} {:>10}\n", "method",
                           "mean |err| deg", "rms deg", "std deg", "filter 1s", "az NEES",
                           "thesis-like", "thesis");
  auto row = [](const char* name, const nav::MethodSummary& s, double thesis) {
    std::cout << fmt::format(
        "{:<8} {:>14.4f} {:>10.4f} {:>10.4f} {:>12.4f} {:>10.3f} {:>12.4f} "
        "{:>10.4f}\n",
        name, s.mean_abs_error_deg, s.rms_error_deg, s.std_error_deg, s.mean_sigma_deg,
        s.mean_nees_azimuth, s.thesis_metric_deg, thesis);
  };
  row(a.aiding == "rida+mag" ? "R-IDA+m" : "R-IDA", r.rida, kThesisRidaMeanAzimuthError_deg);
  row("ZUPT", r.zupt, kThesisZuptMeanAzimuthError_deg);
  std::cout << fmt::format(
      "\ngyrocompass bound ({:.2f} deg/sqrt(h) effective ARW, {:g} s): {:.3f} deg; with the "
      "2 deg prior {:.3f} deg\n",
      r.gyro_arw_rad_per_sqrt_s * nav::kRadToDeg * 60.0, mc.rotate_s, r.azimuth_bound_deg,
      r.azimuth_bound_with_prior_deg);
  std::cout << fmt::format("\nper-state NEES (95 % band [{:.3f}, {:.3f}] for {} runs)\n",
                           r.nees_band.low, r.nees_band.high, r.runs);
  std::cout << fmt::format("{:<16} {:>10} {:>10}\n", "state", "R-IDA", "ZUPT");
  for (int i = 0; i < nav::kStateCount; ++i) {
    auto cell = [&](const nav::MethodSummary& s) {
      if (!s.nees.used(i)) return std::string("-");
      const double v = s.nees.mean(i);
      return fmt::format("{:.3f}{}", v, r.nees_band.contains(v) ? " " : "*");
    };
    std::cout << fmt::format("{:<16} {:>10} {:>10}\n", nav::state_name(i), cell(r.rida),
                             cell(r.zupt));
  }
  std::cout << fmt::format("{:<16} {:>10.3f} {:>10.3f}\n", "pooled", r.rida.nees.pooled_mean(),
                           r.zupt.nees.pooled_mean());
}

// The online navigator over a delivered-increment CSV (nav/increment_csv.hpp).
void run_increments(const NavArgs& a) {
  std::vector<nav::IncrementRow> rows;
  try {
    rows = a.file == "-" ? nav::read_increment_csv(std::cin, "<stdin>")
                         : nav::read_increment_csv_file(a.file);
  } catch (const nav::CsvError& e) {
    bad_input(e.what());
  }
  if (rows.empty()) bad_input("'" + a.file + "' holds no samples");
  nav::OnlineNavigatorConfig cfg;
  // The arithmetic here is the contract of tests/tools/test_nav_increments.cpp (bit-identical).
  cfg.lat_rad = a.lat_deg.value_or(nav::kThesisLabLatitude_deg) * nav::kDegToRad;
  cfg.lon_rad = a.lon_deg.value_or(nav::kThesisLabLongitude_deg) * nav::kDegToRad;
  cfg.height_m = a.height_m.value_or(nav::kThesisLabHeight_m);
  cfg.declination_rad = a.declination_deg.value_or(nav::kThesisDeclination_deg) * nav::kDegToRad;
  cfg.alignment_s = a.alignment_s;
  if (a.azimuth_deg) cfg.initial_azimuth_rad = *a.azimuth_deg * nav::kDegToRad;
  cfg.rida_request_after_static_s = a.rida_request_after_s;
  cfg.rida_duration_s = a.rida_duration_s;
  if (a.rida_rate_dps) cfg.rida_rate_radps = *a.rida_rate_dps * nav::kDegToRad;
  nav::ImuPreset preset;
  try {
    preset = nav::imu_preset_by_name(a.imu);
  } catch (const std::invalid_argument& e) {
    bad_input(std::string("--imu: ") + e.what());
  }
  nav::apply_sensor_preset(cfg, preset);
  if (a.aiding == "rida+mag") {
    try {
      cfg.magnetometer = nav::site_magnetometer_aiding(
          cfg, preset, nav::magnetic_reference_from_string(a.mag_reference));
    } catch (const std::invalid_argument& e) {
      bad_input(std::string("--mag-reference: ") + e.what());
    }
  } else if (a.aiding != "rida") {
    bad_input("--aiding '" + a.aiding + "': with --format increments use rida or rida+mag");
  }
  std::optional<nav::OnlineNavigator> navigator;
  try {
    navigator.emplace(cfg);
  } catch (const std::invalid_argument& e) {
    bad_input(e.what());
  }

  std::ofstream file_out;
  std::ostream* out = a.json ? nullptr : &std::cout;
  if (!a.output.empty()) {
    file_out.open(a.output);
    if (!file_out) bad_input("cannot write --output '" + a.output + "'");
    out = &file_out;
  }
  if (out) *out << kNavCsvHeader;
  nlohmann::json requests = nlohmann::json::array();
  for (const nav::IncrementRow& row : rows) {
    const nav::OnlineStep step = navigator->push(row.sample);
    if (step.rotation) {
      requests.push_back({{"time_ns", step.rotation->time_ns},
                          {"stop", step.rotation->stop_index},
                          {"rate_dps", step.rotation->rate_radps * nav::kRadToDeg},
                          {"duration_s", step.rotation->duration_s}});
      if (!a.quiet) {
        std::fprintf(stderr, "ridanet nav: stop %zu: R-IDA rotation requested at %.3f s\n",
                     step.rotation->stop_index, static_cast<double>(step.rotation->time_ns) * 1e-9);
      }
    }
    if (out && step.accepted && navigator->aligned()) {
      const nav::OnlineOutput o = navigator->output();
      write_row(*out, static_cast<double>(o.time_ns) * 1e-9, nav::to_string(o.mode), o.attitude,
                o.vel_ned_mps, o.lat_rad, o.lon_rad, o.height_m, o.tilt_sigma_rad,
                o.gyro_bias_radps, o.gyro_scale_z);
    }
  }
  navigator->finish();
  const nav::OnlineCounters& c = navigator->counters();
  std::fprintf(stderr,
               "ridanet nav: %zu samples used, %zu refused, %zu gaps (%zu samples missing, %.3f s "
               "bridged), %zu stops, %zu rotations requested, %zu surveys, %zu updates (%zu gated "
               "out), %zu magnetometer surveys (%zu applied, %zu flagged)\n",
               c.samples, c.refused, c.gaps, c.missing_samples, c.gap_time_s, c.stops,
               c.rotations_requested, c.surveys, c.updates_accepted, c.updates_rejected,
               c.magnetic_surveys, c.magnetic_applied, c.magnetic_flagged);
  if (!navigator->aligned()) {
    std::fprintf(stderr,
                 "ridanet nav: error: no stop of %.1f s static was found to align on; lower "
                 "--alignment-s or check the record\n",
                 a.alignment_s);
    throw Exit{1};
  }
  if (a.json) {
    const nav::OnlineOutput o = navigator->output();
    nlohmann::json j;
    j["format"] = "increments";
    j["final"] = {{"time_ns", o.time_ns},
                  {"mode", std::string(nav::to_string(o.mode))},
                  {"roll_rad", o.attitude.roll_rad},
                  {"pitch_rad", o.attitude.pitch_rad},
                  {"azimuth_rad", o.attitude.azimuth_rad},
                  {"roll_sigma_rad", o.attitude_sigma_rad.x()},
                  {"pitch_sigma_rad", o.attitude_sigma_rad.y()},
                  {"azimuth_sigma_rad", o.attitude_sigma_rad.z()},
                  {"roll_deg", o.attitude.roll_rad * nav::kRadToDeg},
                  {"pitch_deg", o.attitude.pitch_rad * nav::kRadToDeg},
                  {"azimuth_deg", o.attitude.azimuth_rad * nav::kRadToDeg}};
    j["counters"] = {{"samples", c.samples},
                     {"refused", c.refused},
                     {"gaps", c.gaps},
                     {"missing_samples", c.missing_samples},
                     {"stops", c.stops},
                     {"rotations_requested", c.rotations_requested},
                     {"surveys", c.surveys},
                     {"updates_accepted", c.updates_accepted},
                     {"updates_rejected", c.updates_rejected},
                     {"magnetic_surveys", c.magnetic_surveys},
                     {"magnetic_applied", c.magnetic_applied},
                     {"magnetic_flagged", c.magnetic_flagged}};
    j["aiding"] = a.aiding;
    j["rotation_requests"] = requests;
    nlohmann::json surveys = nlohmann::json::array();
    for (const nav::OnlineSurvey& v : navigator->surveys()) {
      surveys.push_back(
          {{"stop", v.stop_index},
           {"start_ns", v.start_ns},
           {"end_ns", v.end_ns},
           {"md_m", std::isfinite(v.md_m) ? nlohmann::json(v.md_m) : nlohmann::json(nullptr)},
           {"inclination_deg", v.inclination_rad * nav::kRadToDeg},
           {"inclination_sigma_deg", v.inclination_sigma_rad * nav::kRadToDeg},
           {"azimuth_deg", v.azimuth_rad * nav::kRadToDeg},
           {"azimuth_sigma_deg", v.azimuth_sigma_rad * nav::kRadToDeg},
           {"rotated", v.rotated}});
      if (v.magnetic_taken) {
        const nav::MagneticSurveyResult& m = v.magnetic;
        surveys.back()["magnetometer"] = {
            {"applied", m.applied},
            {"quality_passed", m.quality.passed()},
            {"total_error_ut", m.quality.total_error_ut},
            {"total_tolerance_ut", m.quality.total_tolerance_ut},
            {"dip_error_deg", m.quality.dip_error_rad * nav::kRadToDeg},
            {"dip_tolerance_deg", m.quality.dip_tolerance_rad * nav::kRadToDeg},
            {"heading_innovation_deg", m.heading.innovation_rad * nav::kRadToDeg},
            {"heading_sigma_deg", m.heading.sigma_rad * nav::kRadToDeg},
            {"revolutions", m.revolutions}};
      }
    }
    j["stops"] = c.stops;
    j["surveys"] = surveys;
    std::cout << j.dump(2) << '\n';
  }
}

void run_replay(const NavArgs& a) {
  if (a.file.empty()) bad_input("give a record FILE to replay, or --monte-carlo");
  if (a.format == "increments") {
    run_increments(a);
    return;
  }
  nav::RecordOptions ro;
  if (a.format == "thesis") {
    ro.format = nav::RecordFormat::kThesis;
  } else if (a.format == "ridanet") {
    ro.format = nav::RecordFormat::kRidanet;
  } else if (a.format != "auto") {
    bad_input("--format '" + a.format + "': use auto, thesis, ridanet or increments");
  }
  ro.skip_bad_rows = a.skip_bad_rows;
  ro.thesis_accel_scale_mps2 = a.thesis_accel_scale;
  nav::ImuRecord rec;
  try {
    rec = a.file == "-" ? nav::read_imu_record(std::cin, "<stdin>", ro)
                        : nav::read_imu_record(a.file, ro);
  } catch (const nav::CsvError& e) {
    std::fprintf(
        stderr, "ridanet nav: error: %s%s\n", e.what(),
        e.line() > 0 ? " (fix the row, or pass --skip-bad-rows to skip and count it)" : "");
    throw Exit{2};
  }
  for (const auto& s : rec.skipped) {
    std::fprintf(stderr, "ridanet nav: skipped %s:%zu: %s\n", rec.source.c_str(), s.line,
                 s.reason.c_str());
  }

  nav::NavigatorConfig cfg;
  try {
    cfg.method = nav::aiding_method_from_string(a.method);
  } catch (const std::invalid_argument& e) {
    bad_input(std::string("--method: ") + e.what());
  }
  const nav::RecordMetadata& m = rec.metadata;
  auto pick = [](const std::optional<double>& cli, const std::optional<double>& file,
                 double fallback) { return cli ? *cli : (file ? *file : fallback); };
  cfg.lat_rad = pick(a.lat_deg, m.latitude_deg, nav::kThesisLabLatitude_deg) * nav::kDegToRad;
  cfg.lon_rad = pick(a.lon_deg, m.longitude_deg, nav::kThesisLabLongitude_deg) * nav::kDegToRad;
  cfg.height_m = pick(a.height_m, m.height_m, nav::kThesisLabHeight_m);
  cfg.declination_rad =
      pick(a.declination_deg, m.declination_deg, nav::kThesisDeclination_deg) * nav::kDegToRad;
  cfg.alignment_s = a.alignment_s;
  cfg.update_interval_s = a.update_interval_s;
  if (a.azimuth_deg) cfg.initial_azimuth_rad = *a.azimuth_deg * nav::kDegToRad;
  for (const auto& o : a.outages) cfg.outages.push_back(parse_outage(o));
  nav::ImuPreset preset;
  try {
    preset = nav::imu_preset_by_name(a.imu);
  } catch (const std::invalid_argument& e) {
    bad_input(std::string("--imu: ") + e.what());
  }
  const double rate = m.sample_rate_hz.value_or(preset.sample_rate_hz);
  const nav::ImuErrorParams params = nav::imu_error_params(preset);
  cfg.noise = nav::filter_noise_for(params, 1.0 / rate);
  cfg.sigma0 = nav::initial_sigma_for(params, cfg.sigma0.azimuth_rad);
  // The alignment's heading budget is in uT: a ridanet record's unit. The thesis' magnetometer
  // columns are in arbitrary units, so there the heading keeps sigma0's independent 2 deg.
  cfg.alignment_heading_budget = rec.format == nav::RecordFormat::kRidanet;
  cfg.alignment_magnetometer.noise_ut =
      preset.mag_noise_ut > 0.0 ? preset.mag_noise_ut : nav::adis16488a_preset().mag_noise_ut;

  // R-IDA needs the encoder: from the record's column, or the commanded constant rate.
  bool have_encoder = false;
  for (const auto& e : rec.encoder_angle_rad) have_encoder = have_encoder || e.has_value();
  if (cfg.method == nav::AidingMethod::kRida && !have_encoder && !a.rida_rate_dps) {
    bad_input(
        "--method rida needs the encoder angle: the record has no encoder_angle_rad column; "
        "give the commanded table rate with --rida-rate-dps (thesis: 281.25) and --rida-start-s");
  }

  std::ofstream file_out;
  std::ostream* out = &std::cout;
  if (!a.output.empty()) {
    file_out.open(a.output);
    if (!file_out) bad_input("cannot write --output '" + a.output + "'");
    out = &file_out;
  }
  *out << kNavCsvHeader;
  nav::Navigator navigator(cfg);
  navigator.on_epoch = [out](const nav::NavOutput& o) {
    write_row(*out, o.time_s, nav::to_string(o.mode), o.attitude, o.vel_ned_mps, o.lat_rad,
              o.lon_rad, o.height_m, o.attitude_sigma_rad, o.gyro_bias_radps, o.gyro_scale_z);
  };
  try {
    for (std::size_t i = 0; i < rec.samples.size(); ++i) {
      std::optional<double> enc = rec.encoder_angle_rad[i];
      if (!enc && a.rida_rate_dps) {
        const double t = rec.samples[i].time_s - a.rida_start_s;
        enc = t > 0.0 ? *a.rida_rate_dps * nav::kDegToRad * t : 0.0;
      }
      navigator.push(rec.samples[i], enc);
    }
  } catch (const std::invalid_argument& e) {
    bad_input(e.what());
  }
  const nav::NavigatorCounters& c = navigator.counters();
  if (!navigator.aligned()) {
    bad_input(
        fmt::format("the record ({:.1f} s) is shorter than the alignment window ({:.1f} s); "
                    "lower --alignment-s",
                    rec.samples.back().time_s - rec.samples.front().time_s, a.alignment_s));
  }
  std::fprintf(stderr,
               "ridanet nav: %zu samples used, %zu rows skipped, %zu samples refused, %zu gaps "
               "(%.3f s bridged), %zu updates (%zu gated out)\n",
               c.samples_used, rec.skipped.size(), c.samples_refused, c.gaps, c.gap_time_s,
               c.updates_accepted, c.updates_rejected);
}

}  // namespace

void add_nav_command(CLI::App& app) {
  auto args = std::make_shared<NavArgs>();
  auto* cmd = app.add_subcommand(
      "nav",
      "Replay an IMU record through alignment, mechanization and the R-IDA/ZUPT Kalman filter "
      "(CSV of nav states to stdout), or run the thesis Monte Carlo (--monte-carlo)");
  cmd->add_option("file", args->file,
                  "Record to replay: the thesis' 9-column text (gyro deg/s, accel g, mag; "
                  "150 Hz) or a ridanet record ('-' = stdin)");
  cmd->add_option("--format", args->format,
                  "auto | thesis | ridanet | increments (delivered-increment CSV: online "
                  "navigator, stops found in the data)")
      ->capture_default_str();
  cmd->add_option("--method", args->method, "Aiding: rida | zupt | none")->capture_default_str();
  cmd->add_option("--imu", args->imu,
                  "Noise model / Monte Carlo unit: memsense | adis16488a | stim300")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Write the CSV here instead of stdout");
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows,
                "Skip (and count, on stderr) malformed rows instead of stopping");
  cmd->add_option("--lat-deg", args->lat_deg, "Latitude (default: record, else thesis lab)");
  cmd->add_option("--lon-deg", args->lon_deg, "Longitude (default: record, else thesis lab)");
  cmd->add_option("--height-m", args->height_m, "Height (default: record, else thesis lab)");
  cmd->add_option("--declination-deg", args->declination_deg,
                  "Magnetic declination, east + (default: record, else 14.7666)");
  cmd->add_option("--alignment-s", args->alignment_s, "Static coarse-alignment window")
      ->capture_default_str();
  cmd->add_option("--azimuth-deg", args->azimuth_deg,
                  "Initial true azimuth instead of the magnetometer heading (Monte Carlo: the "
                  "table's true azimuth, default the thesis' 70)");
  cmd->add_option("--outage", args->outages,
                  "Reference outage START:END (s), prediction only; repeatable");
  cmd->add_option("--rida-rate-dps", args->rida_rate_dps,
                  "Commanded table rate for R-IDA when the record has no encoder column (Monte "
                  "Carlo: the table's signed rate, default the thesis' 281.25; - spins the other "
                  "way)");
  cmd->add_option("--rida-start-s", args->rida_start_s, "When that rotation starts")
      ->capture_default_str();
  cmd->add_option("--thesis-accel-scale", args->thesis_accel_scale,
                  "m/s^2 per unit of the thesis file's accelerometer columns (they are in g)")
      ->capture_default_str();
  cmd->add_option("--update-interval-s", args->update_interval_s,
                  "Covariance prediction / measurement epoch")
      ->capture_default_str();
  cmd->add_flag("--monte-carlo", args->monte_carlo, "Run the thesis Monte Carlo experiment");
  cmd->add_option("--runs", args->runs, "Monte Carlo runs")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Monte Carlo seed")->capture_default_str();
  cmd->add_option("--rida-request-after-s", args->rida_request_after_s,
                  "increments: request the R-IDA rotation after a stop has been static this long")
      ->capture_default_str();
  cmd->add_option("--rida-duration-s", args->rida_duration_s,
                  "increments: duration of the requested rotation")
      ->capture_default_str();
  cmd->add_flag("--json", args->json,
                "Monte Carlo / increments: print JSON (increments: final attitude and sigma, "
                "stops, rotation requests, surveys)");
  cmd->add_flag("--quiet", args->quiet, "No progress on stderr");
  cmd->add_option("--aiding", args->aiding,
                  "Monte Carlo: rida | zupt | rida+mag (which method the primary keys describe; "
                  "rida+mag adds the magnetometer survey to R-IDA); increments: rida | rida+mag")
      ->capture_default_str();
  cmd->add_option("--mag-reference", args->mag_reference,
                  "rida+mag (Monte Carlo, increments): reference field model wmm | ifr")
      ->capture_default_str();
  cmd->add_option("--stop-s", args->stop_s,
                  "Monte Carlo: duration of the stop after the 120 s alignment (R-IDA rotation "
                  "or ZUPT rest)")
      ->capture_default_str();
  cmd->add_flag("--estimated-linearization", args->estimated_linearization,
                "Monte Carlo: linearize about the estimated specific force (the earlier, "
                "inconsistent filter) instead of the known one at rest");
  cmd->add_flag(
      "--current-attitude-jacobian", args->current_attitude_jacobian,
      "Monte Carlo: evaluate C_nb in the filter's Jacobians at the current estimate "
      "(the filter before first-estimate Jacobians) instead of the stop's first estimate");
  cmd->add_flag("--still-stop", args->still_stop,
                "Monte Carlo: a perfectly still stop (exact ZUPTs) instead of the residual motion "
                "the ZUPT sigma stands for");
  cmd->add_option("--table-roll-deg", args->table_roll_deg,
                  "Monte Carlo: roll of the table's base (0 = the thesis' level table)")
      ->capture_default_str();
  cmd->add_option("--table-pitch-deg", args->table_pitch_deg,
                  "Monte Carlo: pitch of the table's base (0 = the thesis' level table)")
      ->capture_default_str();
  cmd->add_flag("--scale-from-prior", args->scale_from_prior,
                "Monte Carlo: where the preset gives no gyro scale spread, draw the unit's scale "
                "from the filter's 1 % prior instead of 0");
  cmd->add_flag("--track-reference-tilt", args->track_reference_tilt,
                "Monte Carlo: the filter carries the encoder reference's tilt error as two states");
  cmd->add_option("--encoder-reading", args->encoder_reading,
                  "Monte Carlo: R-IDA encoder reading, truncating (the thesis encoder) or white "
                  "(diagnostic: true angle + uniform one-count error per sample)")
      ->capture_default_str();
  cmd->add_option("--table-position-error", args->table_position_error,
                  "Monte Carlo: the table shaft's position error, none or stepper (each unit's "
                  "motor off its commanded angle within the catalogue's +/-0.05 deg)")
      ->capture_default_str();
  cmd->callback([args] {
    if (!(args->update_interval_s > 0.0)) bad_input("--update-interval-s must be > 0");
    if (args->monte_carlo) {
      if (!args->file.empty()) bad_input("--monte-carlo takes no FILE");
      run_monte_carlo(*args);
    } else {
      run_replay(*args);
    }
  });
}

}  // namespace ridanet::cli
