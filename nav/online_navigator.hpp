// The surface navigator's engine: delivered increment samples (nav/increment_integrator.hpp's
// convention) in, one at a time; attitude, azimuth, stops, R-IDA requests and surveys out.
// Clock-free and deterministic: the same sample sequence gives bit-identical outputs.
//
// Stops are found in the data, not configured. A sample is "quiet" when
//   | |f| - g | < force tolerance                               (nothing but gravity), and
//   static:   |w| < static rate tolerance                          (Earth rate + bias + noise), or
//   spinning: encoder rate |r| >= min_spin_rate, |w_z - r| < spin tolerance and |w_xy| < static
//             rate tolerance  (the capsule turns about its axis, the housing does not: what the
//             drill string's rotation while drilling is not -- there the encoder stands still)
// with the increments' mean rate w and mean force f (a mean over the interval, so the spin's
// start and stop inside an interval match the encoder's difference exactly). A stop starts once
// `stop_confirm_s` of consecutive quiet samples were seen, and is dated from the start of the
// first of them (lost samples inside that run are tolerated up to stop_confirm_s / 2 in one
// gap); it ends at the first of `stop_end_samples` consecutive non-quiet ones.
//
// What runs on each sample:
//   aligning    nothing navigated yet: the first stop's first `alignment_s` of static samples
//               are averaged (coarse alignment: levelling + magnetometer or given azimuth)
//   zupt        in a stop, static: zero-velocity update
//   rida        in a stop, spinning: zero-velocity + encoder-referenced spin-axis update
//               (the housing reference is set when the stop is confirmed, or at alignment);
//               with a magnetometer configured, once per stop after `survey_s` of steady
//               spin: the magnetometer survey and heading update of the offline Navigator
//               (nav/magnetic_heading_update.hpp), each interval's mean reading de-rotated
//               with the encoder (RotationSurvey::add_interval)
//   navigating  outside stops: prediction only
//   outage      the sample that closes a gap in the sequence (time_ns - interval_ns later than
//               the previous sample's time_ns): the gap is bridged by prediction only, with the
//               mean of the neighbours' rates and of their forces in n (in a stop the spin-axis
//               turn from the encoder's count) and extra process noise for what the lost
//               samples could have held; the sample's own measurements are then used
// Once a stop has been static for `rida_request_after_static_s` (and the navigator is aligned),
// push() returns one rotation request per stop (thesis §3.1.5: 281.25 °/s for 2 min); the
// caller turns it into a signed motor command. When a stop ends (or at finish()) a survey record
// is emitted: inclination and azimuth of the hole (body z) with their 1 sigma from the filter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/alignment_covariance.hpp"
#include "nav/attitude.hpp"
#include "nav/coarse_alignment.hpp"
#include "nav/error_state_filter.hpp"
#include "nav/hole_direction.hpp"
#include "nav/imu_measurement.hpp"
#include "nav/magnetic_heading_update.hpp"
#include "nav/mechanization.hpp"
#include "nav/rida_table.hpp"
#include "nav/rida_update.hpp"
#include "nav/stop_linearization.hpp"

namespace ridanet::nav {

enum class OnlineMode { kAligning, kZupt, kRida, kOutage, kNavigating };
std::string_view to_string(OnlineMode m);

struct OnlineNavigatorConfig {
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double height_m = 0.0;
  double declination_rad = 0.0;  // east positive
  // Heading for the coarse alignment instead of the magnetometer's.
  std::optional<double> initial_azimuth_rad;
  double alignment_s = 60.0;  // static data averaged at the first stop
  // Stop detection. Tolerances <= 0 are derived from the noise and initial sigmas at the
  // samples' own interval T: force 6 sqrt(3) N_a / sqrt(T) + 3 sqrt(3) sigma_ba0 + 0.05 m/s^2;
  // static rate Omega + 6 sqrt(3) N_g / sqrt(T) + 3 sqrt(3) sigma_bg0 + 0.005 rad/s; spin the
  // static tolerance + 3 sigma_sz0 |r| + 2 encoder counts / T.
  double stop_confirm_s = 2.0;
  int stop_end_samples = 2;
  double force_tolerance_mps2 = 0.0;
  double static_rate_tolerance_radps = 0.0;
  double spin_rate_tolerance_radps = 0.0;
  double min_spin_rate_radps = 10.0 * kDegToRad;
  // R-IDA request (thesis §3.1.5).
  bool request_rotation = true;
  double rida_request_after_static_s = 120.0;
  double rida_rate_radps = kRidaRate_dps * kDegToRad;
  double rida_duration_s = 120.0;
  // Filter.
  double zupt_sigma_mps = 0.01;
  double encoder_sigma_rad = 2.0 * kPi / 5000.0 / 3.4641016151377544;  // 1 count / sqrt(12)
  double zupt_gate_nis = 21.108;                                       // chi-square 3 dof, 99.99 %
  double encoder_gate_nis = 15.137;                                    // 1 dof, 99.99 %
  // In a stop, linearize the filter about the rest specific force and the stop's first
  // attitude estimate (nav/stop_linearization.hpp, the same code as the offline Navigator's);
  // false: the estimated force and the current attitude (the filter before issue 12).
  bool linearize_at_rest = true;
  bool first_estimate_attitude = true;
  // Magnetometer heading during the R-IDA spin (unset: none). The increment's mag_ut is the
  // mean of the sensor's point readings over the interval, so de-rotating it needs how many
  // there were: the capsule's sensor rate (thesis §3.1: 150 Hz) times the interval.
  std::optional<MagnetometerAiding> magnetometer;
  double sensor_rate_hz = 150.0;
  // The coarse alignment's heading error budget (nav/alignment_covariance.hpp): the attitude
  // prior follows from the levelling tilt (correlated with the accelerometer bias), and when the
  // azimuth comes from the magnetometer, from its errors and the declination's -- here the
  // sensor residuals (ISCWSA MWD; noise_ut per sample, set from the preset) and the reference
  // model whose declination sigma applies at the measured horizontal field. With `magnetometer`
  // set, its sensor and reference sigmas are used (one budget for the alignment and the
  // survey). false: the levelling tilt prior and an independent sigma0.azimuth_rad (before).
  bool alignment_heading_budget = true;
  SurveySensorSigma alignment_magnetometer;
  MagneticReferenceModel alignment_reference = MagneticReferenceModel::kWmm;
  std::optional<double> alignment_declination_sigma_rad;  // overrides alignment_reference's
  // In the stop of the alignment the housing holds still, so the window's field, de-rotated
  // into the housing frame with the encoder, is still what the magnetometer would read: after
  // every update of that stop the heading is re-levelled -- the magnetic heading recomputed
  // with the filter's current tilt (nav/alignment_covariance.hpp: the prior's linear correlation
  // re-evaluated at the better estimate, as an iterated EKF re-linearizes; P unchanged). Without
  // it the Memsense's 5-15 deg initial heading errors leave a second-order residual the filter
  // does not claim. Needs alignment_heading_budget and a magnetometer heading.
  bool relevel_alignment_heading = true;
  FilterNoise noise;
  InitialSigma sigma0;
};

// One delivered sample (nav/increment_integrator.hpp convention).
struct OnlineSample {
  std::uint64_t time_ns = 0;                             // end of the interval
  std::uint64_t interval_ns = 0;                         // T
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // dtheta / T
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // dv / T
  Eigen::Vector3d mag_ut = Eigen::Vector3d::Zero();
  std::optional<double> encoder_rad;  // capsule angle vs housing at time_ns (cumulative)
};

struct RotationRequest {
  std::uint64_t time_ns = 0;  // the sample that triggered it
  std::size_t stop_index = 0;
  double rate_radps = 0.0;  // signed, + right-handed about body z
  double duration_s = 0.0;
};

struct OnlineSurvey {
  std::size_t stop_index = 0;  // 1 = the first stop
  std::uint64_t start_ns = 0;  // detected stop start
  std::uint64_t end_ns = 0;    // last quiet sample
  double md_m = 0.0;           // as set by set_measured_depth_m() (NaN: unknown)
  double inclination_rad = 0.0, azimuth_rad = 0.0;  // of body z (the hole)
  double inclination_sigma_rad = 0.0, azimuth_sigma_rad = 0.0;
  EulerAngles attitude;  // of body x at end_ns
  bool rotated = false;  // an R-IDA rotation was seen in this stop
  // The stop's magnetometer survey, if one was taken (applied or flagged); the attitude and
  // sigmas above are after its heading update. (A flag, not std::optional: GCC 12 warns of a
  // maybe-uninitialized payload when an optional inside an optional is copied.)
  bool magnetic_taken = false;
  MagneticSurveyResult magnetic;
};

struct OnlineOutput {
  std::uint64_t time_ns = 0;
  OnlineMode mode = OnlineMode::kAligning;
  bool aligned = false;
  bool in_stop = false;
  EulerAngles attitude;
  Eigen::Vector3d attitude_sigma_rad = Eigen::Vector3d::Zero();  // roll, pitch, azimuth
  Eigen::Vector3d tilt_sigma_rad = Eigen::Vector3d::Zero();      // eps N, E, D
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_sigma_mps = Eigen::Vector3d::Zero();
  double lat_rad = 0.0, lon_rad = 0.0, height_m = 0.0;
  // The turn-on bias estimates. A unit's short Gauss-Markov drifts (the Memsense's 5 s gyro and
  // 15 s accelerometer drifts) are estimated apart and compensated too, but are not in these:
  // they change within seconds and would make the published bias wander.
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  double gyro_scale_z = 0.0;
};

struct OnlineCounters {
  std::size_t samples = 0;          // used
  std::size_t refused = 0;          // non-finite, zero interval, time not increasing
  std::size_t gaps = 0;             // gaps in the sequence, bridged
  std::size_t missing_samples = 0;  // interval-sized holes in them
  double gap_time_s = 0.0;
  std::size_t stops = 0;
  std::size_t rotations_requested = 0;
  std::size_t surveys = 0;
  std::size_t updates_accepted = 0;
  std::size_t updates_rejected = 0;
  std::size_t magnetic_surveys = 0;  // taken
  std::size_t magnetic_applied = 0;  // passed the field-quality check and the gate
  std::size_t magnetic_flagged = 0;  // failed the field-quality check (MWD practice: not used)
};

struct OnlineStep {
  bool accepted = false;
  std::optional<RotationRequest> rotation;
  std::optional<OnlineSurvey> survey;
};

class OnlineNavigator {
 public:
  // Throws std::invalid_argument naming the field for a bad configuration.
  explicit OnlineNavigator(OnlineNavigatorConfig config);

  OnlineStep push(const OnlineSample& s);
  // End of data: closes an open stop (its survey) and returns it.
  std::optional<OnlineSurvey> finish();
  void set_measured_depth_m(double md_m) { md_m_ = md_m; }

  OnlineMode mode() const { return mode_; }
  bool aligned() const { return mech_.has_value(); }
  OnlineOutput output() const;
  const OnlineCounters& counters() const { return counters_; }
  const std::vector<OnlineSurvey>& surveys() const { return surveys_; }
  const ErrorStateFilter& filter() const { return filter_; }
  const OnlineNavigatorConfig& config() const { return config_; }
  // Detected start of the current (or last) stop; 0 before the first.
  std::uint64_t stop_start_ns() const { return stop_start_ns_; }
  // The last magnetometer survey taken (any stop).
  const std::optional<MagneticSurveyResult>& last_magnetic_survey() const { return last_mag_; }

 private:
  enum class Quiet { kNo, kStatic, kSpin };
  struct Tolerances {
    double force, rate, spin_base, spin_scale, spin_counts;
  };
  Tolerances tolerances(double interval_s) const;
  Quiet classify(const OnlineSample& s, std::optional<double> encoder_rate) const;
  // at_stop / rotating: StopLinearization::accumulate; encoder_start/end_rad: the capsule angle
  // at the interval's ends (nullopt: no encoder).
  void propagate(const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dvel, double dt,
                 bool at_stop, bool rotating, std::optional<double> encoder_start_rad,
                 std::optional<double> encoder_end_rad);
  void align(std::uint64_t time_ns);
  // The attitude prior of the coarse alignment ca (nav/alignment_covariance.hpp).
  AlignmentCovariance alignment_prior(const CoarseAlignment& ca) const;
  void establish_reference(const std::optional<double>& encoder_rad);
  void feed_back();
  // relevel_alignment_heading: turns the attitude (and the encoder reference) about the
  // vertical so that the alignment field points to the reference declination.
  void relevel_heading(std::optional<double> encoder_rad);
  // Adds this interval to the stop's rotation survey and takes the survey when it is due.
  void magnetometer_step(const OnlineSample& s, bool spinning, bool gap,
                         std::optional<double> encoder_rate);
  void reset_magnetometer_survey();
  OnlineSurvey snapshot(std::uint64_t time_ns) const;
  std::optional<OnlineSurvey> close_stop();

  OnlineNavigatorConfig config_;
  ErrorStateFilter filter_;
  StopLinearization stop_lin_;
  bool first_estimate_pending_ = false;  // take the stop's first estimate after this sample
  std::optional<Mechanizer> mech_;
  EncoderReference encoder_ref_;
  bool ref_pending_ = false;  // set the housing reference at the next sample with an encoder
  bool ref_valid_ = false;    // the reference belongs to the current stop
  bool have_prev_ = false;
  OnlineSample prev_;
  std::optional<double> last_encoder_;
  std::uint64_t last_encoder_ns_ = 0;
  OnlineMode mode_ = OnlineMode::kAligning;

  // Stop detection.
  struct Pending {
    OnlineSample sample;
    Quiet quiet;
  };
  std::vector<Pending> pending_;  // consecutive quiet samples before a stop is confirmed
  double pending_s_ = 0.0;
  bool in_stop_ = false;
  int non_quiet_run_ = 0;
  std::uint64_t stop_start_ns_ = 0;
  std::uint64_t static_since_ns_ = 0;  // stop start, for the rotation request
  bool requested_this_stop_ = false;
  bool rotated_this_stop_ = false;
  std::optional<OnlineSurvey> last_quiet_;  // state at the stop's last quiet sample

  std::vector<ImuMeasurement> alignment_;
  double alignment_time_s_ = 0.0;
  // The alignment window's mean field in the housing frame, while that stop lasts.
  std::optional<Eigen::Vector3d> alignment_field_h_ut_;

  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  double gyro_scale_z_ = 0.0;
  Eigen::Vector3d gyro_drift_ = Eigen::Vector3d::Zero();  // nominal Gauss-Markov drifts
  Eigen::Vector3d accel_drift_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_f_ned_ = Eigen::Vector3d::Zero();  // mean force of the last interval, n
  double md_m_;
  std::vector<OnlineSurvey> surveys_;
  OnlineCounters counters_;

  // Magnetometer survey of the current stop.
  RotationSurvey mag_survey_;
  double mag_survey_s_ = 0.0;
  bool mag_done_this_stop_ = false;
  std::optional<double> prev_spin_rate_;  // encoder rate of the previous interval, if spinning
  bool mag_taken_this_stop_ = false;
  MagneticSurveyResult mag_this_stop_;
  std::optional<MagneticSurveyResult> last_mag_;
};

// 1-sigma of (roll, pitch, azimuth) and of (inclination, azimuth) of body z, from the attitude
// block of P (eps N, E, D; C_est = (I + [eps x]) C_true) by central differences.
Eigen::Vector3d euler_sigma_rad(const Eigen::Quaterniond& q_nb, const Eigen::Matrix3d& p_att);
Eigen::Vector2d hole_direction_sigma_rad(const Eigen::Quaterniond& q_nb,
                                         const Eigen::Matrix3d& p_att);

}  // namespace ridanet::nav
