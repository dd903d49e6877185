// IMU simulator: R-IDA table truth + preset error model + magnetometer + vibration + encoder,
// one seed -> a reproducible sample stream (std::vector<ImuMeasurement>) with its truth.
//
// Sample k is taken at t_k = k / sample_rate_hz (k = 0 .. N-1, N = round(duration * rate)):
//   gyro  = errors( w_ib^b(t_k) + vibration )      accel = errors( f_ib^b(t_k) + vibration )
//   mag   = magnetometer( C_nb(t_k) )               encoder = counts( theta(t_k) )
// (with a table position error, RidaTableConfig::position_error, the error's share of the spin
// rate is its mean over [t_{k-1}, t_k]: RidaTable::truth_over_interval)
// The error model runs with dt = 1 / sample_rate_hz, so white-noise densities keep their
// meaning at any rate.
//
// thesis_experiment_config() builds the thesis' Monte Carlo sequence (§3.1.4-3.1.5): capsule at
// 70° azimuth in the Calgary lab, 2 min static then 2 min at 281.25 °/s about body z, 150 Hz.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "nav/encoder_model.hpp"
#include "nav/imu_error_model.hpp"
#include "nav/imu_measurement.hpp"
#include "nav/imu_preset.hpp"
#include "nav/magnetometer_model.hpp"
#include "nav/rida_table.hpp"
#include "nav/vibration_model.hpp"

namespace ridanet::nav {

struct MagnetometerConfig {
  Eigen::Vector3d field_ned_ut = Eigen::Vector3d::Zero();
  MagnetometerParams params;
};

struct ImuSimulationConfig {
  ImuPreset preset = memsense_preset();
  CalibrationState calibration = CalibrationState::kCalibrated;
  // When set, replaces the error parameters derived from the preset.
  std::optional<ImuErrorParams> errors;
  // false: perfect sensors (truth passed through unchanged, no noise, no quantisation).
  bool sensor_errors = true;
  double sample_rate_hz = 0.0;  // 0 = preset.sample_rate_hz
  double duration_s = 0.0;      // 0 = the profile's duration
  double temperature_c = 25.0;  // constant sensor temperature
  RidaTableConfig table;
  std::vector<ProfileSegment> profile;
  std::optional<MagnetometerConfig> magnetometer;  // unset: mag_ut = 0
  std::optional<VibrationParams> vibration;        // unset: no vibration
  int encoder_rate_window = 15;                    // samples (0.1 s at 150 Hz)
  double encoder_phase_rad = 0.0;
  std::uint64_t seed = 1;
};

// One simulated instant.
struct ImuSimulationStep {
  ImuMeasurement measurement;
  TableTruth truth;
  EncoderReading encoder;
};

struct ImuSimulation {
  std::vector<ImuMeasurement> measurements;
  std::vector<TableTruth> truth;
  std::vector<EncoderReading> encoder;
  RealisedTriadErrors gyro_errors;  // the constants this seed realised
  RealisedTriadErrors accel_errors;
  double sample_rate_hz = 0.0;
};

// Streaming form (the capsule service pulls one sample at a time).
class ImuSimulator {
 public:
  // Throws std::invalid_argument (what and which field) for a bad configuration.
  explicit ImuSimulator(const ImuSimulationConfig& config);

  std::size_t sample_count() const { return count_; }
  std::size_t next_index() const { return index_; }
  bool done() const { return index_ >= count_; }
  // The next sample; throws std::out_of_range when done().
  ImuSimulationStep next();

  double sample_rate_hz() const { return rate_hz_; }
  const RidaTable& table() const { return table_; }
  const ImuErrorModel& error_model() const { return errors_; }

 private:
  ImuSimulationConfig config_;
  double rate_hz_;
  std::size_t count_;
  std::size_t index_ = 0;
  RidaTable table_;
  ImuErrorModel errors_;
  std::optional<MagnetometerModel> mag_;
  std::optional<VibrationModel> vibration_;
  EncoderRateEstimator encoder_;
  double previous_angle_rad_ = 0.0;
};

// Runs a whole configuration.
ImuSimulation simulate(const ImuSimulationConfig& config);

// Thesis experiment constants (§3.1.4-3.1.5, App. C).
inline constexpr double kThesisLabLatitude_deg = 51.0794278;
inline constexpr double kThesisLabLongitude_deg = -114.132858;
inline constexpr double kThesisLabHeight_m = 1106.6;
inline constexpr double kThesisDeclination_deg = 14.7666;  // east, thesis §3.1.4
inline constexpr double kThesisAzimuth_deg = 70.0;
inline constexpr double kThesisStaticDuration_s = 120.0;
inline constexpr double kThesisRotationDuration_s = 120.0;
inline constexpr double kThesisSampleRate_hz = 150.0;

// The thesis sequence for `preset` (sampled at 150 Hz whatever the preset's native rate):
// level (or tilted by roll/pitch) at 70° azimuth, static 120 s then 120 s at +281.25 °/s about
// body z with instantaneous rate changes. The magnetometer sees the lab field: declination
// 14.7666° E (thesis), intensity and inclination of the IGRF-13 dipole at the lab, with the
// preset's noise and LSB.
ImuSimulationConfig thesis_experiment_config(const ImuPreset& preset, std::uint64_t seed,
                                             double roll_rad = 0.0, double pitch_rad = 0.0);

}  // namespace ridanet::nav
