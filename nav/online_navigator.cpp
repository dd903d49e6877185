#include "nav/online_navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "nav/alignment_covariance.hpp"
#include "nav/coarse_alignment.hpp"
#include "nav/earth.hpp"
#include "nav/error_state_feedback.hpp"
#include "nav/gauss_markov.hpp"
#include "nav/zupt_update.hpp"

namespace ridanet::nav {

namespace {

constexpr double kSqrt3 = 1.7320508075688772;
// Cross-axis rate while spinning, as a fraction of the spin rate: room for about 0.5° of
// misalignment of the spin axis to body z.
constexpr double kSpinCrossAxisFraction = 0.01;
// Largest sub-step of the spin inside one interval when the filter averages C_nb (0.1 rad).
constexpr double kFilterSubstep_rad = 0.1;

double ns_to_s(std::uint64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}

// Integral over [0, 1] of exp(s [a x]) ds: the mean of the body attitude over an interval that
// turns by a at a constant rate (Rodrigues' formula integrated term by term).
Eigen::Matrix3d mean_rotation(const Eigen::Vector3d& a) {
  const double phi = a.norm();
  const Eigen::Matrix3d k = skew(a);
  double c1, c2;
  if (phi < 1e-4) {  // series, exact to double precision there
    c1 = 0.5 - phi * phi / 24.0;
    c2 = 1.0 / 6.0 - phi * phi / 120.0;
  } else {
    c1 = (1.0 - std::cos(phi)) / (phi * phi);
    c2 = (phi - std::sin(phi)) / (phi * phi * phi);
  }
  return Eigen::Matrix3d::Identity() + c1 * k + c2 * k * k;
}

}  // namespace

std::string_view to_string(OnlineMode m) {
  switch (m) {
    case OnlineMode::kAligning:
      return "aligning";
    case OnlineMode::kZupt:
      return "zupt";
    case OnlineMode::kRida:
      return "rida";
    case OnlineMode::kOutage:
      return "outage";
    case OnlineMode::kNavigating:
      return "navigating";
  }
  return "?";
}

Eigen::Vector3d euler_sigma_rad(const Eigen::Quaterniond& q_nb, const Eigen::Matrix3d& p_att) {
  const Eigen::Matrix3d c = q_nb.toRotationMatrix();
  constexpr double h = 1e-6;
  Eigen::Matrix3d j;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
    const EulerAngles p = euler_from_dcm(quat_from_rotvec(e).toRotationMatrix() * c);
    const EulerAngles m = euler_from_dcm(quat_from_rotvec(-e).toRotationMatrix() * c);
    j(0, k) = wrap_pi(p.roll_rad - m.roll_rad) / (2 * h);
    j(1, k) = wrap_pi(p.pitch_rad - m.pitch_rad) / (2 * h);
    j(2, k) = wrap_pi(p.azimuth_rad - m.azimuth_rad) / (2 * h);
  }
  return (j * p_att * j.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
}

Eigen::Vector2d hole_direction_sigma_rad(const Eigen::Quaterniond& q_nb,
                                         const Eigen::Matrix3d& p_att) {
  const Eigen::Matrix3d c = q_nb.toRotationMatrix();
  constexpr double h = 1e-6;
  Eigen::Matrix<double, 2, 3> j;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
    const Eigen::Matrix3d p = quat_from_rotvec(e).toRotationMatrix() * c;
    const Eigen::Matrix3d m = quat_from_rotvec(-e).toRotationMatrix() * c;
    j(0, k) = (inclination_of_body_z(p) - inclination_of_body_z(m)) / (2 * h);
    j(1, k) = wrap_pi(azimuth_of_body_z(p) - azimuth_of_body_z(m)) / (2 * h);
  }
  return (j * p_att * j.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
}

OnlineNavigator::OnlineNavigator(OnlineNavigatorConfig config)
    : config_(std::move(config)),
      filter_(config_.sigma0, config_.noise),
      stop_lin_({.at_rest = config_.linearize_at_rest,
                 .first_estimate_attitude = config_.first_estimate_attitude,
                 .w_ie_ned_radps = earth_rate_ned_radps(config_.lat_rad)}),
      md_m_(std::numeric_limits<double>::quiet_NaN()) {
  auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) {
      throw std::invalid_argument(
          fmt::format("online_navigator: OnlineNavigatorConfig.{} {}", field, what));
    }
  };
  require(config_.alignment_s > 0.0, "alignment_s", "must be > 0");
  require(config_.stop_confirm_s > 0.0, "stop_confirm_s", "must be > 0");
  require(config_.stop_end_samples >= 1, "stop_end_samples", "must be >= 1");
  require(config_.rida_request_after_static_s >= 0.0, "rida_request_after_static_s",
          "must be >= 0");
  require(config_.rida_duration_s > 0.0, "rida_duration_s", "must be > 0");
  require(std::isfinite(config_.rida_rate_radps) && config_.rida_rate_radps != 0.0,
          "rida_rate_radps", "must be finite and non-zero");
  require(config_.zupt_sigma_mps > 0.0, "zupt_sigma_mps", "must be > 0");
  require(config_.encoder_sigma_rad > 0.0, "encoder_sigma_rad", "must be > 0");
}

OnlineNavigator::Tolerances OnlineNavigator::tolerances(double t) const {
  const FilterNoise& n = config_.noise;
  const InitialSigma& s0 = config_.sigma0;
  Tolerances tol{};
  tol.force = config_.force_tolerance_mps2 > 0.0
                  ? config_.force_tolerance_mps2
                  : 6.0 * kSqrt3 * n.accel_vrw_mps_per_sqrt_s / std::sqrt(t) +
                        3.0 * s0.accel_bias_mps2 + 0.05;
  tol.rate = config_.static_rate_tolerance_radps > 0.0
                 ? config_.static_rate_tolerance_radps
                 : earth::kRotationRate_radps +
                       6.0 * kSqrt3 * n.gyro_arw_rad_per_sqrt_s / std::sqrt(t) +
                       3.0 * kSqrt3 * s0.gyro_bias_radps + 0.005;
  if (config_.spin_rate_tolerance_radps > 0.0) {
    tol.spin_base = config_.spin_rate_tolerance_radps;
    tol.spin_scale = 0.0;
    tol.spin_counts = 0.0;
  } else {
    tol.spin_base = tol.rate;
    tol.spin_scale = 3.0 * s0.gyro_scale_z;
    tol.spin_counts = 2.0 * (2.0 * kPi / 5000.0) / t;
  }
  return tol;
}

OnlineNavigator::Quiet OnlineNavigator::classify(const OnlineSample& s,
                                                 std::optional<double> encoder_rate) const {
  const double t = ns_to_s(s.interval_ns);
  const Tolerances tol = tolerances(t);
  const double g = earth::normal_gravity_mps2(config_.lat_rad, config_.height_m);
  const Eigen::Vector3d w = s.gyro_radps - gyro_bias_;
  if (std::abs((s.accel_mps2 - accel_bias_).norm() - g) >= tol.force) return Quiet::kNo;
  if (w.norm() < tol.rate) return Quiet::kStatic;
  if (!encoder_rate || std::abs(*encoder_rate) < config_.min_spin_rate_radps) return Quiet::kNo;
  const double r = *encoder_rate;
  const double z_tol = tol.spin_base + tol.spin_scale * std::abs(r) + tol.spin_counts;
  const double xy_tol = tol.rate + kSpinCrossAxisFraction * std::abs(r);
  if (std::abs(w.z() - r) < z_tol && std::hypot(w.x(), w.y()) < xy_tol) return Quiet::kSpin;
  return Quiet::kNo;
}

void OnlineNavigator::propagate(const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dvel,
                                double dt, bool at_stop, bool rotating,
                                std::optional<double> encoder_start_rad,
                                std::optional<double> encoder_end_rad) {
  // The filter's window averages C_nb: over a 56° interval the start attitude is not the mean,
  // so the interval is split along its own rotation.
  const Eigen::Matrix3d c0 = mech_->state().q_nb.toRotationMatrix();
  const Eigen::Vector3d f_n = c0 * dvel / dt;
  last_f_ned_ = f_n;
  const int m = std::max(1, static_cast<int>(std::ceil(dtheta.norm() / kFilterSubstep_rad)));
  for (int j = 0; j < m; ++j) {
    const double frac = (j + 0.5) / m;
    const Eigen::Matrix3d cj = c0 * quat_from_rotvec(frac * dtheta).toRotationMatrix();
    std::optional<double> encoder_j;
    if (encoder_start_rad && encoder_end_rad) {
      encoder_j = *encoder_start_rad + frac * (*encoder_end_rad - *encoder_start_rad);
    } else if (encoder_end_rad) {
      encoder_j = encoder_end_rad;
    }
    stop_lin_.accumulate(filter_, at_stop, rotating, cj, encoder_j, f_n, dtheta.z() / dt, dt / m);
  }
  mech_->update(dtheta, dvel, dt);
}

void OnlineNavigator::align(std::uint64_t time_ns) {
  const CoarseAlignment ca =
      coarse_align(alignment_, config_.declination_rad, config_.initial_azimuth_rad);
  NavState s0;
  s0.time_s = ns_to_s(time_ns);
  s0.q_nb = quat_from_euler(ca.attitude);
  s0.lat_rad = config_.lat_rad;
  s0.lon_rad = config_.lon_rad;
  s0.height_m = config_.height_m;
  mech_.emplace(s0, MechanizationOptions{.hold_height = true, .compensated_increments = true});
  // Levelling leaves the tilt correlated with the accelerometer bias, and the magnetic heading
  // inherits that tilt amplified by tan(dip): the prior is the alignment's own error budget.
  // The stop's first estimate is the aligned attitude.
  if (config_.alignment_heading_budget) {
    set_alignment_covariance(filter_, alignment_prior(ca));
  } else {
    level_tilt_covariance(filter_, s0.q_nb.toRotationMatrix(),
                          earth::normal_gravity_mps2(config_.lat_rad, config_.height_m),
                          config_.noise.accel_vrw_mps_per_sqrt_s, alignment_time_s_);
  }
  stop_lin_.begin(s0.q_nb.toRotationMatrix(), last_encoder_.value_or(0.0));
  first_estimate_pending_ = false;
  alignment_field_h_ut_.reset();
  if (config_.alignment_heading_budget && config_.relevel_alignment_heading &&
      !config_.initial_azimuth_rad) {
    alignment_field_h_ut_ =
        Eigen::AngleAxisd(last_encoder_.value_or(0.0), Eigen::Vector3d::UnitZ()) * ca.mean_mag_ut;
  }
  alignment_.clear();
  alignment_.shrink_to_fit();
  ref_pending_ = true;
}

AlignmentCovariance OnlineNavigator::alignment_prior(const CoarseAlignment& ca) const {
  AlignmentErrorSources src;
  src.accel_noise_mps2 = alignment_accel_noise_mps2(config_.noise, alignment_time_s_);
  if (config_.initial_azimuth_rad) {
    src.given_azimuth_sigma_rad = config_.sigma0.azimuth_rad;
  } else if (config_.magnetometer) {
    src.magnetometer = config_.magnetometer->sensor;
    src.declination_sigma_rad = config_.magnetometer->reference.sigma.declination_rad;
  } else {
    src.magnetometer = config_.alignment_magnetometer;
    const Eigen::Vector3d b_n = quat_from_euler(ca.attitude).toRotationMatrix() * ca.mean_mag_ut;
    src.declination_sigma_rad =
        config_.alignment_declination_sigma_rad
            ? *config_.alignment_declination_sigma_rad
            : reference_sigma(config_.alignment_reference, std::hypot(b_n.x(), b_n.y()))
                  .declination_rad;
  }
  // Re-levelling takes the levelling map's second-order term out of the heading error as the
  // spin makes the tilt known; then its heading share is not claimed (about 2 % of the
  // Memsense's initial heading variance in the 30 deg hole: the linear term dominates; in a stop
  // without spin it stays in the error unclaimed). Its tilt share is claimed: small as it is
  // (0.03 deg, ADIS16488A), without it the prior ties tilt to bias more tightly than levelling
  // does, and a ZUPT-only stop's tilt NEES goes from 1.3 to 3.8-4.3.
  src.heading_second_order = !(config_.relevel_alignment_heading && !config_.initial_azimuth_rad);
  src.magnetometer_samples = static_cast<std::size_t>(
      std::max<long long>(1, std::llround(alignment_time_s_ * config_.sensor_rate_hz)));
  const AlignmentJacobians j = alignment_jacobians(
      ca.mean_accel_mps2, ca.mean_mag_ut, config_.declination_rad, config_.initial_azimuth_rad);
  return alignment_covariance(j, ca.mean_mag_ut, filter_.p().block<3, 3>(kAccelBias, kAccelBias),
                              src);
}

void OnlineNavigator::establish_reference(const std::optional<double>& encoder_rad) {
  if (!mech_ || !encoder_rad) return;
  encoder_ref_.establish(filter_, mech_->state().q_nb, *encoder_rad, config_.encoder_sigma_rad);
  ref_pending_ = false;
  ref_valid_ = true;
}

void OnlineNavigator::feed_back() {
  feed_back_error_state(filter_, mech_->mutable_state(),
                        {accel_bias_, gyro_bias_, gyro_scale_z_, accel_drift_, gyro_drift_},
                        encoder_ref_);
}

void OnlineNavigator::relevel_heading(std::optional<double> encoder_rad) {
  if (!alignment_field_h_ut_) return;
  NavState& st = mech_->mutable_state();
  const Eigen::Matrix3d c_nh =
      st.q_nb.toRotationMatrix() *
      Eigen::AngleAxisd(encoder_rad.value_or(last_encoder_.value_or(0.0)), Eigen::Vector3d::UnitZ())
          .toRotationMatrix()
          .transpose();
  const Eigen::Vector3d b_n = c_nh * *alignment_field_h_ut_;
  // Heading of the field in the estimated frame minus the reference's: eps_D - tan(I) (...)
  // (nav/magnetic_survey.hpp), zero right after the alignment.
  const double y = wrap_pi(std::atan2(b_n.y(), b_n.x()) - config_.declination_rad);
  const Eigen::Vector3d turn(0.0, 0.0, y);
  st.q_nb = (quat_from_rotvec(-turn) * st.q_nb).normalized();
  if (encoder_ref_.established()) encoder_ref_.correct(encoder_ref_.spin_axis_ned().dot(turn));
}

OnlineSurvey OnlineNavigator::snapshot(std::uint64_t time_ns) const {
  OnlineSurvey v;
  const Eigen::Quaterniond& q = mech_->state().q_nb;
  const Eigen::Matrix3d c = q.toRotationMatrix();
  const Eigen::Matrix3d p_att = filter_.p().block<3, 3>(kAttitude, kAttitude);
  const Eigen::Vector2d sig = hole_direction_sigma_rad(q, p_att);
  v.end_ns = time_ns;
  v.inclination_rad = inclination_of_body_z(c);
  v.azimuth_rad = azimuth_of_body_z(c);
  v.inclination_sigma_rad = sig(0);
  v.azimuth_sigma_rad = sig(1);
  v.attitude = euler_from_quat(q);
  return v;
}

void OnlineNavigator::reset_magnetometer_survey() {
  mag_survey_.reset();  // a survey averages one uninterrupted stretch of rotation
  mag_survey_s_ = 0.0;
  prev_spin_rate_.reset();
}

void OnlineNavigator::magnetometer_step(const OnlineSample& s, bool spinning, bool gap,
                                        std::optional<double> encoder_rate) {
  if (!config_.magnetometer || mag_done_this_stop_) return;
  if (!spinning || !s.encoder_rad || !encoder_rate) {
    reset_magnetometer_survey();
    return;
  }
  const double t = ns_to_s(s.interval_ns);
  // add_interval assumes a steady rate over the interval: the one that holds a start ramp, or
  // follows a gap (whose lost intervals leave a hole in the revolutions), is left out; a few
  // intervals left out of ~50 revolutions leave a fraction of a percent of the x/y hard iron.
  // Steady: the rate agrees with the previous interval's to 1 % plus two encoder counts (the
  // encoder's quantisation of both rates).
  const double r = *encoder_rate;
  const double count_rad = config_.encoder_sigma_rad * std::sqrt(12.0);
  const bool steady = !gap && prev_.encoder_rad && prev_spin_rate_ &&
                      std::abs(r - *prev_spin_rate_) <= 0.01 * std::abs(r) + 2.0 * count_rad / t;
  prev_spin_rate_ = r;
  if (!steady) return;
  const auto n = static_cast<std::size_t>(std::max<long long>(
      1, std::llround(static_cast<double>(s.interval_ns) * 1e-9 * config_.sensor_rate_hz)));
  mag_survey_.add_interval(s.mag_ut, *prev_.encoder_rad, *s.encoder_rad, n);
  mag_survey_s_ += t;
  const MagnetometerAiding& ma = *config_.magnetometer;
  if (mag_survey_s_ < ma.survey_s - 1e-9 || mag_survey_.revolutions() < 1.0) return;
  mag_done_this_stop_ = true;
  // In the stop of the alignment the heading already is this field's (the alignment window's,
  // re-levelled): the survey reads it again with the same reference declination, whose error
  // (WMM: 0.43 deg at the lab) dominates both. A second update would count that error twice
  // (Monte Carlo of the 30 deg hole, ADIS16488A, 48 runs x 3 seed sets: heading NEES 1.6-2.4,
  // sigma 0.42 deg against 0.61 deg without it, the same error). There the survey is checked,
  // not applied; in later stops it is the heading update.
  const bool update_heading = !alignment_field_h_ut_;
  const MagneticSurveyResult res =
      apply_magnetic_survey(filter_, mech_->state().q_nb.toRotationMatrix(), *s.encoder_rad,
                            mag_survey_, ma, ns_to_s(s.time_ns), update_heading);
  ++counters_.magnetic_surveys;
  if (!res.quality.passed()) ++counters_.magnetic_flagged;
  if (res.attempted) {
    if (res.applied) {
      ++counters_.updates_accepted;
      ++counters_.magnetic_applied;
      feed_back();
    } else {
      ++counters_.updates_rejected;
    }
  }
  mag_this_stop_ = res;
  mag_taken_this_stop_ = true;
  last_mag_ = res;
}

std::optional<OnlineSurvey> OnlineNavigator::close_stop() {
  in_stop_ = false;
  reset_magnetometer_survey();
  mag_done_this_stop_ = false;
  const bool magnetic_taken = mag_taken_this_stop_;
  mag_taken_this_stop_ = false;
  non_quiet_run_ = 0;
  ref_valid_ = false;  // the housing moves with the string from here on
  alignment_field_h_ut_.reset();
  ref_pending_ = false;
  stop_lin_.end();
  first_estimate_pending_ = false;
  if (!mech_) alignment_.clear();
  if (!last_quiet_) return std::nullopt;
  OnlineSurvey v = *last_quiet_;
  last_quiet_.reset();
  v.stop_index = counters_.stops;
  v.start_ns = stop_start_ns_;
  v.md_m = md_m_;
  v.rotated = rotated_this_stop_;
  v.magnetic_taken = magnetic_taken;
  if (magnetic_taken) v.magnetic = mag_this_stop_;
  surveys_.push_back(v);
  ++counters_.surveys;
  return v;
}

std::optional<OnlineSurvey> OnlineNavigator::finish() {
  if (!in_stop_) return std::nullopt;
  return close_stop();
}

OnlineStep OnlineNavigator::push(const OnlineSample& s) {
  OnlineStep step;
  const bool finite = s.gyro_radps.allFinite() && s.accel_mps2.allFinite() &&
                      s.mag_ut.allFinite() && (!s.encoder_rad || std::isfinite(*s.encoder_rad));
  if (!finite || s.interval_ns == 0 || (have_prev_ && s.time_ns <= prev_.time_ns) ||
      s.interval_ns > s.time_ns) {
    ++counters_.refused;
    return step;
  }
  step.accepted = true;
  ++counters_.samples;
  const double t = ns_to_s(s.interval_ns);

  std::optional<double> encoder_rate;
  double encoder_span_s = 0.0;
  if (s.encoder_rad && last_encoder_) {
    encoder_span_s = ns_to_s(s.time_ns - last_encoder_ns_);
    encoder_rate = (*s.encoder_rad - *last_encoder_) / encoder_span_s;
  }
  if (s.encoder_rad) {
    last_encoder_ = s.encoder_rad;
    last_encoder_ns_ = s.time_ns;
  }
  // Gap: this interval starts later than the previous one ended (by more than half of it).
  double gap_s = 0.0;
  if (have_prev_ && s.time_ns - s.interval_ns > prev_.time_ns) {
    gap_s = ns_to_s(s.time_ns - s.interval_ns - prev_.time_ns);
  }
  const bool gap = gap_s > 0.5 * t;
  if (gap) {
    ++counters_.gaps;
    counters_.missing_samples += static_cast<std::size_t>(std::llround(gap_s / t));
    counters_.gap_time_s += gap_s;
  }
  const Quiet quiet = classify(s, encoder_rate);

  // --- stop detection ------------------------------------------------------------------------
  bool confirmed_now = false;
  if (quiet != Quiet::kNo) {
    non_quiet_run_ = 0;
    if (!in_stop_) {
      if (gap && gap_s > 0.5 * config_.stop_confirm_s) {  // too much unseen to date a stop
        pending_.clear();
        pending_s_ = 0.0;
      }
      pending_.push_back({s, quiet});
      pending_s_ += t;
      if (pending_s_ >= config_.stop_confirm_s - 1e-9) {
        in_stop_ = true;
        confirmed_now = true;
        stop_start_ns_ = pending_.front().sample.time_ns - pending_.front().sample.interval_ns;
        ++counters_.stops;
        requested_this_stop_ = false;
        rotated_this_stop_ = false;
        ref_pending_ = mech_.has_value();
        first_estimate_pending_ = mech_.has_value();
        if (!mech_) {
          alignment_.clear();
          alignment_time_s_ = 0.0;
          for (const Pending& p : pending_) {
            if (p.quiet != Quiet::kStatic) continue;
            alignment_.push_back({ns_to_s(p.sample.time_ns), p.sample.gyro_radps,
                                  p.sample.accel_mps2, p.sample.mag_ut});
            alignment_time_s_ += ns_to_s(p.sample.interval_ns);
          }
        }
        pending_.clear();
        pending_s_ = 0.0;
      }
    }
  } else {
    pending_.clear();
    pending_s_ = 0.0;
    if (in_stop_ && ++non_quiet_run_ >= config_.stop_end_samples) step.survey = close_stop();
  }

  // --- before alignment: collect the first stop's static samples ------------------------------
  if (!mech_) {
    mode_ = OnlineMode::kAligning;
    if (in_stop_ && !confirmed_now) {
      // Lost samples do not bias a static mean: the window only has to be static.
      if (quiet == Quiet::kStatic) {
        alignment_.push_back({ns_to_s(s.time_ns), s.gyro_radps, s.accel_mps2, s.mag_ut});
        alignment_time_s_ += t;
      } else if (quiet == Quiet::kSpin) {
        alignment_.clear();
        alignment_time_s_ = 0.0;
      }
    }
    if (in_stop_ && !alignment_.empty() && alignment_time_s_ >= config_.alignment_s - 1e-9) {
      align(s.time_ns);
      establish_reference(s.encoder_rad);
      last_quiet_ = snapshot(s.time_ns);
    }
    have_prev_ = true;
    prev_ = s;
    return step;
  }

  // --- navigate ------------------------------------------------------------------------------
  // Sensor-error compensation of the increments: biases act in the turning body, so their
  // effect over the interval is the mean attitude times the bias (mean_rotation).
  auto corrected = [this](const OnlineSample& x, double dt) {
    const Eigen::Vector3d dtheta_m = x.gyro_radps * dt;
    const Eigen::Matrix3d mean_c = mean_rotation(dtheta_m);
    Eigen::Vector3d dtheta = rotvec_from_quat(
        quat_from_rotvec(-mean_c * (gyro_bias_ + gyro_drift_) * dt) * quat_from_rotvec(dtheta_m));
    dtheta.z() /= (1.0 + gyro_scale_z_);
    const Eigen::Vector3d dvel = x.accel_mps2 * dt - mean_c * (accel_bias_ + accel_drift_) * dt;
    return std::make_pair(dtheta, dvel);
  };
  // The tool is at rest in a stop: the filter is linearized there (nav/stop_linearization.hpp).
  const bool stopped = in_stop_ && quiet != Quiet::kNo;
  const bool spinning = quiet == Quiet::kSpin;
  const std::optional<double> encoder_prev = prev_.encoder_rad;
  std::optional<double> encoder_gap_end = s.encoder_rad;
  if (gap && encoder_prev && s.encoder_rad) {
    encoder_gap_end = *encoder_prev + (*s.encoder_rad - *encoder_prev) * gap_s / (gap_s + t);
  }
  if (gap && have_prev_) {
    // Bridge with the mean of the two neighbours' rates and forces. What the lost samples held
    // instead is unknown: a change of motion between the neighbours at an unknown instant
    // (uniform: variance (d x gap)^2 / 12 along the change, in n) and the neighbours' own noise
    // (N^2 / 2T per axis). The lost interval's own sensor noise is in Q through the window.
    OnlineSample mid = s;
    mid.gyro_radps = 0.5 * (s.gyro_radps + prev_.gyro_radps);
    mid.accel_mps2 = 0.5 * (s.accel_mps2 + prev_.accel_mps2);
    const Eigen::Matrix3d c_nb = mech_->state().q_nb.toRotationMatrix();
    Eigen::Vector3d dw_b = s.gyro_radps - prev_.gyro_radps;
    if (in_stop_ && encoder_rate && encoder_span_s > 0.0) {
      // In a stop the housing holds still, so the encoder counted the spin the lost samples
      // would have shown: the turn about body z over the gap is the encoder's turn over gap and
      // this interval less this interval's own (gyro minus bias and Earth rate), a 56°-per-
      // interval guess replaced by a measurement. The change of motion then only matters
      // across the spin axis.
      const double earth_z = (c_nb.transpose() * earth_rate_ned_radps(config_.lat_rad)).z();
      const double own_z = (s.gyro_radps.z() - gyro_bias_.z() - earth_z) * t;
      const double gap_z = *encoder_rate * encoder_span_s - own_z;
      mid.gyro_radps.z() = gap_z / gap_s + gyro_bias_.z() + earth_z;
      dw_b.z() = 0.0;
    }
    const Eigen::Vector3d dw_n = c_nb * dw_b * gap_s;
    // The neighbours' forces are resolved in different body frames (56° apart at the R-IDA
    // rate): average them in n instead, then resolve in the body at the gap's start.
    const Eigen::Vector3d dtheta = corrected(mid, gap_s).first;
    const Eigen::Matrix3d c_end = c_nb * quat_from_rotvec(dtheta).toRotationMatrix();
    const Eigen::Vector3d f_n_now = c_end * (s.accel_mps2 - accel_bias_);
    const Eigen::Vector3d dvel = c_nb.transpose() * (0.5 * (last_f_ned_ + f_n_now)) * gap_s;
    const Eigen::Vector3d df_n = (f_n_now - last_f_ned_) * gap_s;
    propagate(dtheta, dvel, gap_s, stopped, spinning, encoder_prev, encoder_gap_end);
    const double ng2 =
        config_.noise.gyro_arw_rad_per_sqrt_s * config_.noise.gyro_arw_rad_per_sqrt_s;
    const double na2 =
        config_.noise.accel_vrw_mps_per_sqrt_s * config_.noise.accel_vrw_mps_per_sqrt_s;
    StateMatrix& p = filter_.mutable_p();
    p.block<3, 3>(kAttitude, kAttitude) +=
        dw_n * dw_n.transpose() / 12.0 +
        Eigen::Matrix3d::Identity() * (ng2 / (2.0 * t) * gap_s * gap_s);
    p.block<3, 3>(kVelocity, kVelocity) +=
        df_n * df_n.transpose() / 12.0 +
        Eigen::Matrix3d::Identity() * (na2 / (2.0 * t) * gap_s * gap_s);
  }
  {
    const auto [dtheta, dvel] = corrected(s, t);
    propagate(dtheta, dvel, t, stopped, spinning, gap ? encoder_gap_end : encoder_prev,
              s.encoder_rad);
  }
  // The drift estimates decay as the drifts do on average (the filter's drift-state model).
  const double drift_dt = t + (gap && have_prev_ ? gap_s : 0.0);
  gyro_drift_ *= gauss_markov_transition(drift_dt, config_.noise.gyro_drift_tau_s);
  accel_drift_ *= gauss_markov_transition(drift_dt, config_.noise.accel_drift_tau_s);
  decay_gauss_markov_gyro_bias(gyro_bias_, config_.noise, drift_dt);
  const NavState& st = mech_->state();
  stop_lin_.predict(filter_, stopped, st);
  if (gap) {
    mode_ = OnlineMode::kOutage;
  } else if (stopped) {
    mode_ = quiet == Quiet::kSpin ? OnlineMode::kRida : OnlineMode::kZupt;
  } else {
    mode_ = OnlineMode::kNavigating;
  }
  if (in_stop_ && ref_pending_) establish_reference(s.encoder_rad);
  if (in_stop_ && first_estimate_pending_) {
    stop_lin_.begin(st.q_nb.toRotationMatrix(), last_encoder_.value_or(0.0));
    first_estimate_pending_ = false;
  }
  bool any = false;
  auto count = [&](const UpdateResult& r) {
    if (r.accepted) {
      ++counters_.updates_accepted;
      any = true;
    } else {
      ++counters_.updates_rejected;
    }
  };
  if (stopped) {
    count(apply_zupt(filter_, st.vel_ned_mps, config_.zupt_sigma_mps, config_.zupt_gate_nis));
  }
  if (stopped && quiet == Quiet::kSpin && s.encoder_rad && ref_valid_) {
    count(encoder_ref_.update(filter_, st.q_nb, *s.encoder_rad, config_.encoder_sigma_rad,
                              config_.encoder_gate_nis));
    rotated_this_stop_ = true;
  }
  if (any) feed_back();
  if (in_stop_) magnetometer_step(s, stopped && spinning, gap, encoder_rate);
  // Only while spinning: the spin separates tilt from accelerometer bias, so the tilt the
  // heading is re-levelled with is the better estimate. In a static stop it is not (ZUPTs see
  // tilt and bias only together): re-levelling there ties the heading to a tilt estimate the
  // filter has not separated (ADIS16488A ZUPT-only stop: tilt NEES 4.1, heading 0.07).
  if (any && stopped && spinning) relevel_heading(s.encoder_rad);
  if (stopped) last_quiet_ = snapshot(s.time_ns);

  if (stopped && quiet == Quiet::kStatic && config_.request_rotation && !requested_this_stop_ &&
      ns_to_s(s.time_ns - stop_start_ns_) >= config_.rida_request_after_static_s - 1e-9) {
    requested_this_stop_ = true;
    ++counters_.rotations_requested;
    step.rotation = RotationRequest{s.time_ns, counters_.stops, config_.rida_rate_radps,
                                    config_.rida_duration_s};
  }
  have_prev_ = true;
  prev_ = s;
  return step;
}

OnlineOutput OnlineNavigator::output() const {
  OnlineOutput o;
  o.mode = mode_;
  o.in_stop = in_stop_;
  o.time_ns = have_prev_ ? prev_.time_ns : 0;
  o.gyro_bias_radps = gyro_bias_;
  o.accel_bias_mps2 = accel_bias_;
  o.gyro_scale_z = gyro_scale_z_;
  if (!mech_) return o;
  o.aligned = true;
  const NavState& s = mech_->state();
  o.q_nb = s.q_nb;
  o.attitude = euler_from_quat(s.q_nb);
  o.vel_ned_mps = s.vel_ned_mps;
  o.lat_rad = s.lat_rad;
  o.lon_rad = s.lon_rad;
  o.height_m = s.height_m;
  const StateMatrix& p = filter_.p();
  o.attitude_sigma_rad = euler_sigma_rad(s.q_nb, p.block<3, 3>(kAttitude, kAttitude));
  for (int k = 0; k < 3; ++k) {
    o.tilt_sigma_rad(k) = std::sqrt(std::max(0.0, p(kAttitude + k, kAttitude + k)));
    o.vel_sigma_mps(k) = std::sqrt(std::max(0.0, p(kVelocity + k, kVelocity + k)));
  }
  return o;
}

}  // namespace ridanet::nav
