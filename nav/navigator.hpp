// The navigator: coarse alignment -> strapdown mechanization -> error-state Kalman filter, with
// the aiding chosen per method and per instant:
//   aligning   the first `alignment_s` of samples are averaged for levelling + heading
//   ZUPT       zero-velocity updates (tool at rest)                      method zupt or rida
//   R-IDA      ZUPT + encoder-referenced spin-axis update                method rida
//   outage     inside a configured outage interval: prediction only
//   free       method none: pure inertial, prediction only
// Samples arrive one at a time; covariance prediction and updates run every
// `update_interval_s` (the mechanization runs on every sample). Lost samples (a time step larger
// than 1.5 nominal intervals) are bridged by one step with the mean of the two neighbouring
// samples, with process noise added for what the missing samples could have held; samples whose
// time does not increase, or that hold non-finite values, are refused and counted.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "nav/attitude.hpp"
#include "nav/error_state_filter.hpp"
#include "nav/imu_measurement.hpp"
#include "nav/magnetic_heading_update.hpp"
#include "nav/mechanization.hpp"
#include "nav/rida_update.hpp"
#include "nav/stop_linearization.hpp"

namespace ridanet::nav {

enum class AidingMethod { kNone, kZupt, kRida };
enum class NavMode { kAligning, kZupt, kRida, kOutage, kFree };

std::string_view to_string(AidingMethod m);
std::string_view to_string(NavMode m);
// Throws std::invalid_argument listing the accepted names.
AidingMethod aiding_method_from_string(std::string_view s);

struct TimeInterval {
  double start_s = 0.0;
  double end_s = 0.0;
  bool contains(double t) const { return t >= start_s && t < end_s; }
};

// Magnetometer heading during an R-IDA stop: one survey per stop from the housing-frame field
// averaged over whole revolutions, field-quality checked, then one heading update
// (nav/magnetic_heading_update.hpp: MagnetometerAiding, MagneticSurveyResult).

struct NavigatorConfig {
  AidingMethod method = AidingMethod::kRida;
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double height_m = 0.0;
  double declination_rad = 0.0;  // east positive
  double alignment_s = 120.0;    // thesis: 2 min static coarse alignment
  // Heading for the coarse alignment when no magnetometer heading is wanted / available.
  std::optional<double> initial_azimuth_rad;
  // Whole initial attitude (skips levelling and heading), e.g. from a previous stop.
  std::optional<Eigen::Quaterniond> initial_q_nb;
  double update_interval_s = 0.1;  // covariance prediction + measurement epoch
  double nominal_dt_s = 0.0;       // 0: learnt from the alignment window
  double zupt_sigma_mps = 0.01;
  // Simulation only: the residual motion the ZUPT's sigma stands for. A simulated stop is
  // perfectly still, so each ZUPT would be exact while the filter assumes zupt_sigma_mps of
  // residual velocity; the velocity (and every state seen mainly through it) then looks
  // over-conservative by construction (posterior NEES ~ R / (P + R) < 1 for any R > 0). Called
  // at each ZUPT, it returns the tool's residual velocity (NED, m/s) that the "zero" misses.
  std::function<Eigen::Vector3d()> zupt_residual_velocity;
  // Carry the encoder reference's tilt error as filter states (EncoderReference, kReferenceTilt).
  // Off: the thesis' reference error about the spin axis alone (docs/nav-results.md, reftilt).
  bool track_reference_tilt = false;
  // Encoder quantisation, one count / sqrt(12) (nav/encoder_model.hpp: 5000 counts/rev).
  double encoder_sigma_rad = 2.0 * kPi / kEncoderCountsPerRev / 3.4641016151377544;
  // Chi-square gates at 99.99 % (Wilson-Hilferty-free exact table values: 3 dof 21.108,
  // 1 dof 15.137). <= 0 disables.
  double zupt_gate_nis = 21.108;
  double encoder_gate_nis = 15.137;
  std::vector<TimeInterval> outages;
  // At a stop (ZUPT / R-IDA, and reference outages inside it) the tool is known to be at rest:
  // linearize the filter's velocity-attitude coupling about f^n = -g^n rather than the
  // estimated specific force (see ErrorStateFilter::predict). false: the estimated one.
  bool linearize_at_rest = true;
  // At a stop, also evaluate the attitude in the Jacobians (C_nb in dv' = C_nb db_a and
  // eps' = C_nb db_g) at the first estimate of the stop: the housing attitude when the stop
  // began, turned by the encoder angle (without an encoder reading: the attitude at the start).
  // The housing is at rest, so its true attitude is constant; the estimated C_nb is not (each
  // feedback turns it), and a C_nb that changes with the corrections makes the vertical channel
  // (dv_D' = (C_nb db_a)_D, whose x/y coefficients are the current tilt estimate) separate tilt
  // from horizontal accelerometer bias -- a direction nothing at rest observes (first-estimate
  // Jacobians, Huang, Mourikis & Roumeliotis, IJRR 29(5) 2010). false: the current estimate.
  bool first_estimate_attitude = true;
  std::optional<MagnetometerAiding> magnetometer;  // unset: no magnetometer updates
  // When the coarse alignment's azimuth is the magnetometer's (no initial_azimuth_rad /
  // initial_q_nb): its error budget is the attitude prior (nav/alignment_covariance.hpp, as the
  // OnlineNavigator's; sigma0.azimuth_rad is then not used): the sensor residuals (ISCWSA MWD,
  // noise_ut per sample) and the declination sigma of alignment_reference at the measured
  // horizontal field, or of `magnetometer`'s reference when set. false: the levelling tilt prior
  // and an independent sigma0.azimuth_rad (before).
  bool alignment_heading_budget = true;
  SurveySensorSigma alignment_magnetometer;
  MagneticReferenceModel alignment_reference = MagneticReferenceModel::kWmm;
  std::optional<double> alignment_declination_sigma_rad;  // overrides alignment_reference's
  FilterNoise noise;
  InitialSigma sigma0;
  MechanizationOptions mechanization{.hold_height = true};
};

struct NavOutput {
  double time_s = 0.0;
  NavMode mode = NavMode::kAligning;
  EulerAngles attitude;
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  double lat_rad = 0.0, lon_rad = 0.0, height_m = 0.0;
  Eigen::Vector3d attitude_sigma_rad = Eigen::Vector3d::Zero();  // eps N, E, D
  Eigen::Vector3d vel_sigma_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  double gyro_scale_z = 0.0;
  // The nominal Gauss-Markov drift estimates (zero for a unit without drift states).
  Eigen::Vector3d gyro_drift_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_drift_mps2 = Eigen::Vector3d::Zero();
};

struct NavigatorCounters {
  std::size_t samples_used = 0;
  std::size_t samples_refused = 0;  // time not increasing or non-finite values
  std::size_t gaps = 0;             // bridged intervals
  double gap_time_s = 0.0;
  std::size_t updates_accepted = 0;
  std::size_t updates_rejected = 0;  // failed the innovation gate
};

class Navigator {
 public:
  explicit Navigator(NavigatorConfig config);

  // encoder_angle_rad: capsule angle relative to the housing about body z, if known now.
  // Returns false when the sample was refused.
  bool push(const ImuMeasurement& m, std::optional<double> encoder_angle_rad = std::nullopt);

  bool aligned() const { return mech_.has_value(); }
  // Called at every filter epoch (and once at the end of alignment).
  std::function<void(const NavOutput&)> on_epoch;

  NavOutput output() const;
  const NavigatorCounters& counters() const { return counters_; }
  const ErrorStateFilter& filter() const { return filter_; }
  const NavState& state() const;
  const NavigatorConfig& config() const { return config_; }
  const EncoderReference& encoder_reference() const { return encoder_ref_; }
  // The last magnetometer survey of this stop, if one was taken.
  const std::optional<MagneticSurveyResult>& last_survey() const { return last_survey_; }

 private:
  void finish_alignment();
  void epoch(double t, std::optional<double> encoder_angle_rad);
  void feed_back();
  void take_survey(double t);
  NavMode mode_at(double t) const;

  NavigatorConfig config_;
  ErrorStateFilter filter_;
  std::optional<Mechanizer> mech_;
  EncoderReference encoder_ref_;
  std::vector<ImuMeasurement> alignment_;
  std::optional<double> last_encoder_;
  ImuMeasurement prev_{};
  bool have_prev_ = false;
  double nominal_dt_s_ = 0.0;
  double last_epoch_s_ = 0.0;
  NavMode mode_ = NavMode::kAligning;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  double gyro_scale_z_ = 0.0;
  Eigen::Vector3d gyro_drift_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_drift_ = Eigen::Vector3d::Zero();
  NavigatorCounters counters_;
  // The filter's linearization point at the stop (shared with OnlineNavigator).
  StopLinearization stop_lin_;
  double spin_rate_ref_radps_ = 0.0;  // spin rate the gyro-bias prior refers to (at rest)
  double cross_axis_variance_added_ = 0.0;
  RotationSurvey survey_;
  double survey_time_s_ = 0.0;
  bool survey_done_ = false;
  std::optional<MagneticSurveyResult> last_survey_;
};

}  // namespace ridanet::nav
