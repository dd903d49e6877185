// A closed-loop connection stop for tests: capsule_sensor at 150 Hz in a tilted hole, the drill
// string turning at 60 rpm (the encoder, capsule vs housing, stands still), slowing to a stop,
// the online navigator on the 5 Hz increments requesting the R-IDA rotation, a motor that runs
// it after a downlink latency (encoder = motor angle, 5000 counts/rev), drilling again.
// Optionally a fraction of the delivered samples is dropped (radio loss).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "nav/capsule_sensor.hpp"
#include "nav/encoder_model.hpp"
#include "nav/hole_direction.hpp"
#include "nav/increment_integrator.hpp"
#include "nav/magnetic_reference.hpp"
#include "nav/magnetic_survey.hpp"
#include "nav/monte_carlo.hpp"
#include "nav/online_navigator.hpp"

namespace ridanet::nav::test {

struct Scenario {
  ImuPreset preset = memsense_preset();
  bool sensor_errors = true;
  std::uint64_t seed = 1;
  double lat_rad = 51.0794278 * std::numbers::pi / 180.0;
  double height_m = 1106.6;
  double inclination_rad = 30.0 * std::numbers::pi / 180.0;
  double azimuth_rad = 70.0 * std::numbers::pi / 180.0;
  double toolface_rad = 0.4;
  double drill_rate_radps = 2.0 * std::numbers::pi;    // 60 rpm
  double drill_accel_radps2 = 2.0 * std::numbers::pi;  // 1 s to stop / start
  double drill_s = 20.3;                               // drilling before the stop starts slowing
  double motor_latency_s = 0.5;                        // request -> motor start
  double motor_accel_radps2 = 50.0;
  double static_after_rotation_s = 5.0;
  double drill_after_s = 10.0;
  double drop_fraction = 0.0;  // of the delivered samples, at random
  std::uint64_t drop_seed = 99;
  int samples_per_output = 30;  // 5 Hz
  // The field the capsule's magnetometer reads (unset: scenario_field()).
  std::optional<Eigen::Vector3d> field_ned_ut;
  // Draw the magnetometer's errors and the navigator's declination error from the sources the
  // navigator's alignment budget claims (ISCWSA MWD residuals, WMM declination sigma): the
  // capsule's magnetometer otherwise has noise only and the navigator the true declination.
  bool magnetometer_errors = false;
  OnlineNavigatorConfig nav;  // lat/height/decl/noise filled in by make_config()
};

struct ScenarioRun {
  std::vector<OnlineSample> delivered;
  std::vector<OnlineOutput> outputs;  // after each delivered sample
  std::vector<OnlineMode> modes;
  std::vector<RotationRequest> requests;
  std::vector<OnlineSurvey> surveys;
  OnlineCounters counters;
  double true_stop_start_s = 0.0;
  double spin_start_s = -1.0;
  std::vector<Eigen::Quaterniond> truth;  // at each delivered sample
  bool saw_rida = false;
  // Truth at the delivered sample with this time (the survey's end_ns).
  Eigen::Quaterniond truth_at(std::uint64_t time_ns) const {
    for (std::size_t i = 0; i < delivered.size(); ++i) {
      if (delivered[i].time_ns == time_ns) return truth[i];
    }
    return Eigen::Quaterniond(0, 0, 0, 0);
  }
};

inline MagnetometerConfig scenario_field() {
  MagnetometerConfig m;
  // Lab-like field: 56 µT, declination 14.7666° E (thesis §3.1.4), inclination 73°.
  const double d = 14.7666 * std::numbers::pi / 180.0, i = 73.0 * std::numbers::pi / 180.0;
  m.field_ned_ut = field_ned_from_declination_inclination(56.0, d, i);
  return m;
}

// The scenario's magnetometer errors (Scenario::magnetometer_errors), one draw per seed.
struct MagnetometerDraw {
  Eigen::Vector3d hard_iron_ut = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();  // soft iron I + diag(scale)
  double axial_ut = 0.0;
  double declination_error_rad = 0.0;  // navigator's reference minus the field's
};

inline MagnetometerDraw magnetometer_draw(const Scenario& sc) {
  MagnetometerDraw d;
  if (!sc.magnetometer_errors) return d;
  std::mt19937_64 rng(sc.seed * 0x9E3779B97F4A7C15ULL + 0x3A6);
  std::normal_distribution<double> n;
  const SurveySensorSigma s;
  for (int k = 0; k < 3; ++k) d.hard_iron_ut(k) = s.bias_ut * n(rng);
  for (int k = 0; k < 3; ++k) d.scale(k) = s.scale * n(rng);
  d.axial_ut = s.axial_ut * n(rng);
  const FieldElements f = field_elements(sc.field_ned_ut.value_or(scenario_field().field_ned_ut));
  d.declination_error_rad =
      reference_sigma(MagneticReferenceModel::kWmm, f.total_ut * std::cos(f.dip_rad))
          .declination_rad *
      n(rng);
  return d;
}

inline OnlineNavigatorConfig make_config(const Scenario& sc) {
  OnlineNavigatorConfig c = sc.nav;
  c.lat_rad = sc.lat_rad;
  c.height_m = sc.height_m;
  c.declination_rad =
      14.7666 * std::numbers::pi / 180.0 + magnetometer_draw(sc).declination_error_rad;
  const ImuErrorParams e = imu_error_params(sc.preset);
  c.noise = filter_noise_for(e, 1.0 / 150.0);
  c.sigma0 = initial_sigma_for(e, 2.0 * std::numbers::pi / 180.0);
  // What the scenario's magnetometer has: noise only, unless magnetometer_errors.
  c.alignment_magnetometer.noise_ut = sc.sensor_errors ? sc.preset.mag_noise_ut : 0.0;
  if (!sc.magnetometer_errors) {
    c.alignment_magnetometer.bias_ut = 0.0;
    c.alignment_magnetometer.scale = 0.0;
    c.alignment_magnetometer.axial_ut = 0.0;
    c.alignment_declination_sigma_rad = 0.0;
  }
  return c;
}

inline ScenarioRun run_scenario(const Scenario& sc) {
  CapsuleSensorConfig cc;
  cc.preset = sc.preset;
  cc.sensor_errors = sc.sensor_errors;
  cc.latitude_rad = sc.lat_rad;
  cc.height_m = sc.height_m;
  cc.base_dcm_nb =
      dcm_nb_from_inclination_azimuth_toolface(sc.inclination_rad, sc.azimuth_rad, sc.toolface_rad);
  cc.magnetometer = scenario_field();
  if (sc.field_ned_ut) cc.magnetometer->field_ned_ut = *sc.field_ned_ut;
  if (sc.sensor_errors) {
    cc.magnetometer->params.noise_ut = sc.preset.mag_noise_ut;
    cc.magnetometer->params.lsb_ut = sc.preset.mag_lsb_ut;
  }
  if (sc.magnetometer_errors) {
    const MagnetometerDraw d = magnetometer_draw(sc);
    cc.magnetometer->params.hard_iron_ut = d.hard_iron_ut;
    cc.magnetometer->params.soft_iron = (Eigen::Vector3d::Ones() + d.scale).asDiagonal();
    cc.magnetometer->params.axial_interference_ut = d.axial_ut;
  }
  cc.seed = sc.seed;
  CapsuleSensor sensor(cc);
  IncrementIntegrator integ(sc.samples_per_output);
  OnlineNavigator nav(make_config(sc));
  const EncoderModel encoder;
  std::mt19937_64 drop_rng(sc.drop_seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);

  ScenarioRun run;
  const double a_d = sc.drill_accel_radps2, r_d = sc.drill_rate_radps;
  const double t_slow = sc.drill_s;
  run.true_stop_start_s = t_slow + r_d / a_d;
  std::optional<double> t_spin;    // motor start
  std::optional<double> t_resume;  // drilling starts again
  const double a_m = sc.motor_accel_radps2;
  double rate_m = 0.0, dur_m = 0.0;
  // Without a request the run ends once the stop would have been long enough for one.
  double t_end = run.true_stop_start_s + sc.nav.rida_request_after_static_s + 30.0;
  // Drill-string angle: cruise, decelerate, still, accelerate, cruise.
  auto drill = [&](double t) -> SpinSample {
    if (t < t_slow) return {r_d * t, r_d, 0.0};
    const double t_stop = t_slow + r_d / a_d;
    const double th_stop = r_d * t_slow + 0.5 * r_d * r_d / a_d;
    if (t < t_stop) {
      const double tau = t - t_slow;
      return {r_d * t_slow + r_d * tau - 0.5 * a_d * tau * tau, r_d - a_d * tau, -a_d};
    }
    if (!t_resume || t < *t_resume) return {th_stop, 0.0, 0.0};
    const double tau = t - *t_resume, tr = r_d / a_d;
    if (tau < tr) return {th_stop + 0.5 * a_d * tau * tau, a_d * tau, a_d};
    return {th_stop + 0.5 * a_d * tr * tr + r_d * (tau - tr), r_d, 0.0};
  };
  // Motor (capsule vs housing): trapezoid of rate_m lasting dur_m from t_spin.
  auto motor = [&](double t) -> SpinSample {
    if (!t_spin || t < *t_spin) return {0.0, 0.0, 0.0};
    const double sgn = rate_m < 0 ? -1.0 : 1.0, r = std::abs(rate_m), tr = r / a_m;
    const double tau = std::min(t - *t_spin, dur_m);
    double th, w, al;
    if (tau < tr) {
      th = 0.5 * a_m * tau * tau, w = a_m * tau, al = a_m;
    } else if (tau < dur_m - tr) {
      th = 0.5 * a_m * tr * tr + r * (tau - tr), w = r, al = 0.0;
    } else {
      const double rem = dur_m - tau;
      th = r * (dur_m - tr) - 0.5 * a_m * rem * rem, w = a_m * rem, al = -a_m;
    }
    if (t - *t_spin >= dur_m) w = 0.0, al = 0.0;
    return {sgn * th, sgn * w, sgn * al};
  };

  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) / 150.0;
    if (t > t_end) break;
    const SpinSample d = drill(t), m = motor(t);
    const CapsuleSensorSample s = sensor.sample(
        t,
        {d.angle_rad + m.angle_rad, d.rate_radps + m.rate_radps, d.accel_radps2 + m.accel_radps2});
    const auto out =
        integ.push(static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * 1e9 / 150.0)),
                   s.measurement);
    if (!out) continue;
    OnlineSample os;
    os.time_ns = out->time_ns;
    os.interval_ns = out->interval_ns;
    os.gyro_radps = out->gyro_radps;
    os.accel_mps2 = out->accel_mps2;
    os.mag_ut = out->mag_ut;
    os.encoder_rad = encoder.angle_from_counts(encoder.counts(m.angle_rad));
    if (sc.drop_fraction > 0.0 && u01(drop_rng) < sc.drop_fraction) continue;
    run.delivered.push_back(os);
    run.truth.push_back(s.truth.q_nb);
    const OnlineStep st = nav.push(os);
    run.outputs.push_back(nav.output());
    run.modes.push_back(nav.mode());
    if (nav.mode() == OnlineMode::kRida) run.saw_rida = true;
    if (st.rotation && !t_spin) {
      run.requests.push_back(*st.rotation);
      t_spin = t + sc.motor_latency_s;
      run.spin_start_s = *t_spin;
      rate_m = st.rotation->rate_radps;
      dur_m = st.rotation->duration_s;
      t_resume = *t_spin + dur_m + sc.static_after_rotation_s;
      t_end = *t_resume + sc.drill_after_s;
    }
    if (st.survey) run.surveys.push_back(*st.survey);
  }
  if (auto v = nav.finish()) run.surveys.push_back(*v);
  run.counters = nav.counters();
  return run;
}

}  // namespace ridanet::nav::test
