#include "nav/imu_simulator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace ridanet::nav {

namespace {

double checked_rate(const ImuSimulationConfig& c) {
  const double rate = c.sample_rate_hz > 0.0 ? c.sample_rate_hz : c.preset.sample_rate_hz;
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    throw std::invalid_argument(fmt::format(
        "imu_simulator: no sample rate: set ImuSimulationConfig.sample_rate_hz or the preset's "
        "('{}') sample_rate_hz > 0",
        c.preset.name));
  }
  return rate;
}

ImuErrorParams error_params(const ImuSimulationConfig& c) {
  if (!c.sensor_errors) return ImuErrorParams{};  // all zero: perfect sensors
  return c.errors ? *c.errors : imu_error_params(c.preset, c.calibration);
}

}  // namespace

ImuSimulator::ImuSimulator(const ImuSimulationConfig& config)
    : config_(config),
      rate_hz_(checked_rate(config)),
      count_(0),
      table_(config.table, config.profile),
      errors_(error_params(config), config.seed),
      encoder_(EncoderModel(kEncoderCountsPerRev, config.encoder_phase_rad),
               config.encoder_rate_window) {
  const double duration = config.duration_s > 0.0 ? config.duration_s : table_.duration_s();
  if (!(duration > 0.0)) {
    throw std::invalid_argument(
        "imu_simulator: nothing to simulate: the profile is empty and duration_s is 0");
  }
  count_ = static_cast<std::size_t>(std::llround(duration * rate_hz_));
  if (config.magnetometer) {
    mag_.emplace(config.magnetometer->params, config.magnetometer->field_ned_ut, config.seed);
  }
  if (config.vibration) vibration_.emplace(*config.vibration, config.seed);
}

ImuSimulationStep ImuSimulator::next() {
  if (done()) {
    throw std::out_of_range(fmt::format("imu_simulator: all {} samples already produced", count_));
  }
  const double dt = 1.0 / rate_hz_;
  const double t = static_cast<double>(index_) * dt;
  ImuSimulationStep step;
  // The sample averages over its interval (rida_table.hpp: what a sampled rate sensor reports
  // of the stepper's position-error ripple); identical to truth(t) without a position error.
  step.truth = table_.truth_over_interval(t, dt);

  Eigen::Vector3d gyro = step.truth.gyro_radps;
  Eigen::Vector3d accel = step.truth.accel_mps2;
  if (vibration_) {
    const VibrationOutput v = vibration_->sample(previous_angle_rad_, step.truth.angle_rad);
    gyro += v.gyro_radps;
    accel += v.accel_mps2;
  }
  previous_angle_rad_ = step.truth.angle_rad;

  step.measurement.time_s = t;
  if (config_.sensor_errors) {
    const ImuErrorOutput out = errors_.apply(gyro, accel, dt, config_.temperature_c);
    step.measurement.gyro_radps = out.gyro_radps;
    step.measurement.accel_mps2 = out.accel_mps2;
  } else {
    step.measurement.gyro_radps = gyro;
    step.measurement.accel_mps2 = accel;
  }
  if (mag_) step.measurement.mag_ut = mag_->measure(step.truth.dcm_nb);
  step.encoder = encoder_.update(t, step.truth.angle_rad);
  ++index_;
  return step;
}

ImuSimulation simulate(const ImuSimulationConfig& config) {
  ImuSimulator sim(config);
  ImuSimulation out;
  out.sample_rate_hz = sim.sample_rate_hz();
  out.measurements.reserve(sim.sample_count());
  out.truth.reserve(sim.sample_count());
  out.encoder.reserve(sim.sample_count());
  while (!sim.done()) {
    ImuSimulationStep s = sim.next();
    out.measurements.push_back(s.measurement);
    out.truth.push_back(s.truth);
    out.encoder.push_back(s.encoder);
  }
  out.gyro_errors = sim.error_model().gyro_errors();
  out.accel_errors = sim.error_model().accel_errors();
  return out;
}

ImuSimulationConfig thesis_experiment_config(const ImuPreset& preset, std::uint64_t seed,
                                             double roll_rad, double pitch_rad) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  ImuSimulationConfig c;
  c.preset = preset;
  c.seed = seed;
  c.sample_rate_hz = kThesisSampleRate_hz;
  c.table.latitude_rad = kThesisLabLatitude_deg * kDeg;
  c.table.height_m = kThesisLabHeight_m;
  c.table.roll_rad = roll_rad;
  c.table.pitch_rad = pitch_rad;
  c.table.azimuth_rad = kThesisAzimuth_deg * kDeg;
  c.table.rotation_axis_b = Eigen::Vector3d::UnitZ();
  c.profile = {ProfileSegment::hold(kThesisStaticDuration_s),
               ProfileSegment::run(kRidaRate_dps * kDeg, kThesisRotationDuration_s)};

  MagnetometerConfig mag;
  mag.field_ned_ut = site_field_ned_ut(c.table.latitude_rad, kThesisLabLongitude_deg * kDeg,
                                       kThesisLabHeight_m, kThesisDeclination_deg * kDeg);
  mag.params.noise_ut = preset.mag_noise_ut;
  mag.params.lsb_ut = preset.mag_lsb_ut;
  c.magnetometer = mag;
  return c;
}

}  // namespace ridanet::nav
