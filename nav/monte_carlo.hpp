// The thesis' Monte Carlo experiment (section 3.1.4-3.1.5, Fig. 3.7-3.8): the capsule at 70 deg
// azimuth in the Calgary lab, 2 min static (coarse alignment) then 2 min at 281.25 deg/s (R-IDA)
// -- or 2 more minutes at rest (ZUPT) -- with the reference measurements lost for 15 s at
// 120-135 s, 30 runs, 2 deg initial azimuth sigma. Each run draws one sensor realisation and one
// initial heading error and flies both methods on them (a paired comparison).
//
// The initial azimuth error stands in for the thesis' magnetometer/WMM heading error: the
// simulated magnetometer has no hard/soft iron, so its heading would be nearly perfect; the
// coarse alignment is therefore given true azimuth + N(0, sigma^2).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "nav/consistency.hpp"
#include "nav/error_state_filter.hpp"
#include "nav/imu_error_model.hpp"
#include "nav/imu_preset.hpp"
#include "nav/magnetic_reference.hpp"
#include "nav/navigator.hpp"
#include "nav/rida_table.hpp"

namespace ridanet::nav {

// The filter's noise model for a simulated unit's error parameters at sample interval dt.
// Gauss-Markov drifts shorter than a stop (tau < 20 s: the Memsense's 5 s gyro and 15 s
// accelerometer drifts) become the filter's drift states with the unit's sigma and tau (they
// were folded into the white noise before, which no single density does right at the aiding's
// 0.1-10 s); longer ones become a bias random walk q = 2 sigma^2 / tau (their short-term
// effect over a stop). Quantisation adds lsb^2 / 12 per sample.
// A long drift that is the whole of an axis' bias becomes a Gauss-Markov bias state
// (FilterNoise::gyro_gauss_markov_axes); spins: the stop will rotate about body z, so the x/y
// gyro misalignment turns into a constant bias (M w_z) and those axes stay constant + walk.
FilterNoise filter_noise_for(const ImuErrorParams& e, double dt_s, bool spins = true);
// Initial sigma: the unit's own turn-on bias / drift / scale spread where its error model has
// one, thesis Table 2.1 where it has none (the filter should start as certain as the sensor is,
// neither more nor much less).
InitialSigma initial_sigma_for(const ImuErrorParams& e, double azimuth_sigma_rad);

struct MonteCarloConfig {
  ImuPreset preset = memsense_preset();
  int runs = 30;
  std::uint64_t seed = 1;
  double azimuth_deg = 70.0;
  // Roll and pitch of the table's base (the housing at rest), deg: 0 / 0 is the thesis' level
  // lab table. On a level table the tilt the filter linearizes about (the levelled estimate) is
  // made of estimation error alone, so couplings through it that are first order in an inclined
  // hole are second order there (docs/nav-results.md, "navcons" pass); a tilted base tests the
  // filter where its coefficients carry the real inclination.
  double table_roll_deg = 0.0;
  double table_pitch_deg = 0.0;
  double initial_azimuth_sigma_deg = 2.0;
  double static_s = 120.0;
  double rotate_s = 120.0;
  // The table's R-IDA rate, signed: + turns the body about +z (thesis: 281.25 deg/s); the
  // capsule's motor can turn either way.
  double rida_rate_dps = kRidaRate_dps;
  TimeInterval outage{120.0, 135.0};
  double update_interval_s = 0.1;
  // Linearize the filter about the known specific force at rest (the consistency fix); false
  // reproduces the earlier, inconsistent filter for comparison.
  bool linearize_at_rest = true;
  // ... and the attitude in the Jacobians at the stop's first estimate (NavigatorConfig).
  bool first_estimate_attitude = true;
  double zupt_sigma_mps = 0.01;  // NavigatorConfig::zupt_sigma_mps
  // Draw the residual motion each ZUPT's sigma stands for (NavigatorConfig::
  // zupt_residual_velocity, white, N(0, zupt_sigma^2) per axis and epoch): the measurement
  // noise the filter's ZUPT model assumes, so that the Monte Carlo tests the filter against the
  // model it claims. false: a perfectly still stop (exact ZUPTs).
  bool zupt_residual_motion = true;
  // Draw the simulated unit's gyro scale factors from the filter's prior where the preset gives
  // no scale spread (initial_sigma_for then falls back to the 1 % of thesis Table 3.4's order).
  // With the preset's 0 the spin-axis scale state at a ZUPT stop (never excited) scores NEES 0:
  // its prior is never tested. With truth drawn from the 1 % prior the ZUPT state is in band,
  // but R-IDA breaks: the thesis' 15 s reference outage at the start of the rotation leaves
  // 1 % x 4.9 rad/s x 15 s = 0.74 rad of spin-axis angle unobserved, beyond the small-angle
  // error state (docs/nav-results.md). Off by default until a calibrated residual with a source
  // replaces the 1 % for both sides.
  bool scale_from_prior = false;
  // The filter carries the encoder reference's tilt error (NavigatorConfig::
  // track_reference_tilt). Off by default (docs/nav-results.md, branch reftilt).
  bool track_reference_tilt = false;
  // The R-IDA stop's encoder reading. kTruncating: the thesis encoder (nav/encoder_model.hpp,
  // 5000 counts/rev, floor), whose error under the constant spin repeats every 8 epochs and
  // has no power at the spin frequency. kWhite (a diagnostic, not a sensor): the true angle
  // plus an independent uniform error of one count per sample, the white error of the same
  // variance (count^2 / 12) that the filter's R assumes.
  enum class EncoderReading { kTruncating, kWhite };
  EncoderReading encoder_reading = EncoderReading::kTruncating;
  // The table's shaft position error (nav/stepper_position_error.hpp). kNone: the shaft is at
  // the commanded angle. kStepper: each unit's motor has its own error, drawn from its own seed
  // stream (the other draws stay paired), within the catalogue's stop position accuracy; the
  // encoder and the IMU both turn with the true shaft.
  enum class TablePositionError { kNone, kStepper };
  TablePositionError table_position_error = TablePositionError::kNone;
  // R-IDA + magnetometer survey (ZUPT stays gyro-only: at rest the hard iron cannot be told
  // from the field). The true field is the lab field of thesis_experiment_config; the
  // navigator's reference is the truth plus an error drawn from the model's uncertainty.
  bool magnetometer_heading = false;
  MagneticReferenceModel mag_reference = MagneticReferenceModel::kWmm;
  // Runs (the first ones) that also feed the thesis' filter replica (nav/thesis_replica.hpp);
  // the thesis used 30. 0: none.
  int thesis_metric_runs = 30;
  // Called after each run with (runs done, runs total).
  std::function<void(int, int)> progress;
};

struct MethodSummary {
  std::vector<double> azimuth_error_deg;  // estimate - truth at the end, per run
  std::vector<double> azimuth_sigma_deg;  // filter 1 sigma at the end, per run
  double mean_abs_error_deg = 0.0;        // the thesis' "mean value" of the azimuth error
  double rms_error_deg = 0.0;
  double std_error_deg = 0.0;      // sample standard deviation over runs
  double mean_sigma_deg = 0.0;     // mean filter 1 sigma
  double mean_nees_azimuth = 0.0;  // mean of (error / sigma)^2, ~1 when consistent
  // Every state's mean e_i^2 / P_ii against truth (biases: the effective error the sensor
  // realised, see monte_carlo.cpp), and the pooled mean NEES.
  PerStateNees nees;
  // The same at the stop's first filter epoch (one update interval after the alignment, the
  // spin-up's cross-axis variance added): the realised errors against the prior. A state the
  // stop observes weakly (ADIS16488A R-IDA x/y gyro bias: its end error is 0.63 x its start
  // error) ends with about the NEES it started with, so a sample whose draws run wide or
  // narrow shows here first (docs/nav-results.md, branch spinsign).
  PerStateNees nees_start;
  // Mean over the replica runs of the thesis filter's own azimuth state at the end (its metric).
  double thesis_metric_deg = 0.0;
  std::vector<double> thesis_metric_runs_deg;
};

// Gyrocompassing bound (Cramer-Rao, white rate noise only) on the azimuth after a stop of T s
// with nothing but the Earth rate to see azimuth by: sigma >= N / (W cos L sqrt(T)). N is the
// filter's effective angle random walk (rad/sqrt(s); effective_arw_rad_per_sqrt_s).
double gyrocompass_azimuth_bound_rad(double arw_rad_per_sqrt_s, double latitude_rad, double stop_s);
// The effective angle random walk over a stop: the white density and, where the filter has
// gyro drift states, the drift's long-term density^2 2 sigma^2 tau.
double effective_arw_rad_per_sqrt_s(const FilterNoise& noise);
// The bound combined with a Gaussian prior: (1/prior^2 + 1/bound^2)^-1/2.
double combine_with_prior_rad(double bound_rad, double prior_rad);

struct MonteCarloResult {
  std::string imu;
  int runs = 0;
  std::uint64_t seed = 0;
  MethodSummary rida;
  MethodSummary zupt;
  double gyro_arw_rad_per_sqrt_s = 0.0;  // the filter's effective ARW
  double azimuth_bound_deg = 0.0;        // gyrocompass bound for this preset and stop
  double azimuth_bound_with_prior_deg = 0.0;
  NeesBand nees_band;  // 95 % band of a per-state mean NEES for `runs`
  // Magnetometer survey (rida+mag): how many were used, and the heading error budget (1 sigma).
  int mag_surveys = 0;
  int mag_surveys_applied = 0;
  int mag_surveys_failed_qc = 0;
  double mag_declination_sigma_deg = 0.0;  // the reference model's
  double mag_heading_sigma_deg = 0.0;      // mean measurement sigma (reference + sensor)
  double mag_tilt_share_deg = 0.0;         // mean tan(I) x tilt sigma at the survey
};

// Throws std::invalid_argument for runs < 1 or a bad simulation configuration.
MonteCarloResult run_thesis_monte_carlo(const MonteCarloConfig& config);

}  // namespace ridanet::nav
