#include "nav/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "nav/alignment_covariance.hpp"
#include "nav/coarse_alignment.hpp"
#include "nav/error_state_feedback.hpp"
#include "nav/gauss_markov.hpp"
#include "nav/zupt_update.hpp"

namespace ridanet::nav {

std::string_view to_string(AidingMethod m) {
  switch (m) {
    case AidingMethod::kNone:
      return "none";
    case AidingMethod::kZupt:
      return "zupt";
    case AidingMethod::kRida:
      return "rida";
  }
  return "?";
}

std::string_view to_string(NavMode m) {
  switch (m) {
    case NavMode::kAligning:
      return "aligning";
    case NavMode::kZupt:
      return "zupt";
    case NavMode::kRida:
      return "rida";
    case NavMode::kOutage:
      return "outage";
    case NavMode::kFree:
      return "free";
  }
  return "?";
}

AidingMethod aiding_method_from_string(std::string_view s) {
  if (s == "none") return AidingMethod::kNone;
  if (s == "zupt") return AidingMethod::kZupt;
  if (s == "rida") return AidingMethod::kRida;
  throw std::invalid_argument("unknown aiding method '" + std::string(s) +
                              "'; use one of: rida, zupt, none");
}

Navigator::Navigator(NavigatorConfig config)
    : config_(std::move(config)),
      filter_(config_.sigma0, config_.noise),
      encoder_ref_(config_.track_reference_tilt),
      stop_lin_({.at_rest = config_.linearize_at_rest,
                 .first_estimate_attitude = config_.first_estimate_attitude,
                 .w_ie_ned_radps = earth_rate_ned_radps(config_.lat_rad)}) {
  if (!(config_.update_interval_s > 0.0)) {
    throw std::invalid_argument("NavigatorConfig.update_interval_s must be > 0");
  }
  if (!(config_.alignment_s >= 0.0)) {
    throw std::invalid_argument("NavigatorConfig.alignment_s must be >= 0");
  }
}

const NavState& Navigator::state() const {
  if (!mech_) throw std::logic_error("Navigator::state(): not aligned yet");
  return mech_->state();
}

NavMode Navigator::mode_at(double t) const {
  if (!mech_) return NavMode::kAligning;
  if (config_.method == AidingMethod::kNone) return NavMode::kFree;
  for (const auto& o : config_.outages) {
    if (o.contains(t)) return NavMode::kOutage;
  }
  return config_.method == AidingMethod::kRida ? NavMode::kRida : NavMode::kZupt;
}

bool Navigator::push(const ImuMeasurement& m, std::optional<double> encoder_angle_rad) {
  const bool finite = std::isfinite(m.time_s) && m.gyro_radps.allFinite() &&
                      m.accel_mps2.allFinite() && m.mag_ut.allFinite() &&
                      (!encoder_angle_rad || std::isfinite(*encoder_angle_rad));
  if (!finite || (have_prev_ && !(m.time_s > prev_.time_s))) {
    ++counters_.samples_refused;
    return false;
  }
  ++counters_.samples_used;
  if (encoder_angle_rad) last_encoder_ = encoder_angle_rad;

  if (!mech_) {
    alignment_.push_back(m);
    if (have_prev_ && nominal_dt_s_ <= 0.0 && config_.nominal_dt_s <= 0.0) {
      // Learn the nominal interval from the alignment window (smallest step seen).
      nominal_dt_s_ = m.time_s - prev_.time_s;
    } else if (have_prev_ && config_.nominal_dt_s <= 0.0) {
      nominal_dt_s_ = std::min(nominal_dt_s_, m.time_s - prev_.time_s);
    }
    prev_ = m;
    have_prev_ = true;
    if (m.time_s - alignment_.front().time_s >= config_.alignment_s) finish_alignment();
    return true;
  }

  const double dt = m.time_s - prev_.time_s;
  // Learn the nominal interval when the alignment window did not show one.
  if (config_.nominal_dt_s <= 0.0 && (nominal_dt_s_ <= 0.0 || dt < nominal_dt_s_)) {
    nominal_dt_s_ = dt;
  }
  const bool gap = nominal_dt_s_ > 0.0 && dt > 1.5 * nominal_dt_s_;
  // Point samples of rate and specific force: trapezoidal increments over the interval. Where
  // the rate changed between two samples (a motor start, or across lost samples) the instant of
  // the change is unknown: the angle is uncertain by up to |dw| dt / 2, uniformly, i.e. a
  // variance of (|dw| dt)^2 / 12 -- added as process noise so that the encoder can correct it.
  const Eigen::Vector3d gyro_mean = 0.5 * (m.gyro_radps + prev_.gyro_radps);
  const Eigen::Vector3d accel_mean = 0.5 * (m.accel_mps2 + prev_.accel_mps2);
  Eigen::Vector3d gyro = gyro_mean;
  Eigen::Vector3d accel = accel_mean;
  // Differences within 4 sigma of the white noise of two samples (per axis, 3 axes) are noise,
  // already in Q, not a change of motion.
  const double w_noise = 4.0 * std::sqrt(6.0 / dt) * config_.noise.gyro_arw_rad_per_sqrt_s;
  const double f_noise = 4.0 * std::sqrt(6.0 / dt) * config_.noise.accel_vrw_mps_per_sqrt_s;
  const double dw_radps = (m.gyro_radps - prev_.gyro_radps).norm();
  const double df_mps2 = (m.accel_mps2 - prev_.accel_mps2).norm();
  // The uncertainty lies along the change itself (a spin-rate change: about the spin axis, not
  // on the tilt axes): C (dw dw^T) C^T dt^2 / 12 in the n frame.
  const Eigen::Matrix3d c_nb_prev = mech_->state().q_nb.toRotationMatrix();
  if (dw_radps > w_noise) {
    const Eigen::Vector3d dw_n = c_nb_prev * (m.gyro_radps - prev_.gyro_radps) * dt;
    filter_.add_process_noise(kAttitude, Eigen::Matrix3d(dw_n * dw_n.transpose() / 12.0));
  }
  // The x/y gyros see the spin rate through their misalignment M: their effective bias is
  // b + M w_z, a jump of M (w_z - w_ref) fully correlated over a start ramp. The variance added
  // so far is kept equal to sigma_M^2 (w_z - w_ref)^2, whatever the ramp's sample count.
  if (config_.noise.gyro_cross_axis_sigma_rad > 0.0) {
    const double dwz = std::abs(m.gyro_radps.z() - spin_rate_ref_radps_);
    const double target = std::pow(config_.noise.gyro_cross_axis_sigma_rad * dwz, 2);
    if (dwz > w_noise && target > cross_axis_variance_added_) {
      for (int k = 0; k < 2; ++k) {
        filter_.add_process_noise(kGyroBias + k, target - cross_axis_variance_added_);
      }
      cross_axis_variance_added_ = target;
    }
  }
  if (df_mps2 > f_noise) {
    const Eigen::Vector3d df_n = c_nb_prev * (m.accel_mps2 - prev_.accel_mps2) * dt;
    filter_.add_process_noise(kVelocity, Eigen::Matrix3d(df_n * df_n.transpose() / 12.0));
  }
  if (gap) {
    ++counters_.gaps;
    counters_.gap_time_s += dt - nominal_dt_s_;
    mech_->reset_history();
  }
  // Compensate with the current sensor-error estimates (spin-axis scale on z).
  gyro -= gyro_bias_ + gyro_drift_;
  gyro.z() /= (1.0 + gyro_scale_z_);
  accel -= accel_bias_ + accel_drift_;
  // The drift estimates decay as the drifts do on average (e^(-dt/tau)), which is what the
  // filter's drift states assume of the nominal (error = truth - estimate stays Gauss-Markov).
  gyro_drift_ *= gauss_markov_transition(dt, config_.noise.gyro_drift_tau_s);
  accel_drift_ *= gauss_markov_transition(dt, config_.noise.accel_drift_tau_s);
  // Likewise a gyro bias the filter models as a Gauss-Markov drift (gyro_gauss_markov_axes):
  // its error state evolves as -x / tau only if the estimate decays with the drift.
  decay_gauss_markov_gyro_bias(gyro_bias_, config_.noise, dt);

  const Eigen::Matrix3d c_nb = mech_->state().q_nb.toRotationMatrix();
  // At a stop (every mode but free inertial) the tool is at rest. Under R-IDA the rotation makes
  // the tilt observable and the encoder the spin-axis angle, so the gyro couplings stay at the
  // current estimate; without rotation nothing observes the attitude's drift (the ADIS16488A's
  // 0.2 deg/s spin-axis bias turns the estimate by 24 deg in 2 min), so they stay at the first.
  stop_lin_.accumulate(filter_, mode_at(m.time_s) != NavMode::kFree,
                       config_.method == AidingMethod::kRida, c_nb, encoder_angle_rad, c_nb * accel,
                       gyro.z(), dt);
  mech_->update(gyro * dt, accel * dt, dt);
  prev_ = m;
  if (config_.magnetometer && !survey_done_ && encoder_angle_rad) {
    if (mode_at(m.time_s) == NavMode::kRida) {
      survey_.add(m.mag_ut, *encoder_angle_rad);
      survey_time_s_ += dt;
    } else {
      survey_.reset();  // a survey averages one uninterrupted stretch of rotation
      survey_time_s_ = 0.0;
    }
  }

  if (m.time_s - last_epoch_s_ >= config_.update_interval_s - 1e-9) {
    epoch(m.time_s, encoder_angle_rad);
  }
  return true;
}

void Navigator::finish_alignment() {
  const CoarseAlignment ca =
      coarse_align(alignment_, config_.declination_rad,
                   config_.initial_q_nb ? std::optional<double>(0.0) : config_.initial_azimuth_rad);
  if (config_.nominal_dt_s > 0.0) nominal_dt_s_ = config_.nominal_dt_s;
  NavState s0;
  s0.time_s = alignment_.back().time_s;
  s0.q_nb =
      config_.initial_q_nb ? config_.initial_q_nb->normalized() : quat_from_euler(ca.attitude);
  s0.lat_rad = config_.lat_rad;
  s0.lon_rad = config_.lon_rad;
  s0.height_m = config_.height_m;
  mech_.emplace(s0, config_.mechanization);
  stop_lin_.begin(s0.q_nb.toRotationMatrix(), last_encoder_.value_or(0.0));
  const double window_s = static_cast<double>(ca.samples_used) * nominal_dt_s_;
  if (!config_.initial_q_nb && !config_.initial_azimuth_rad && config_.alignment_heading_budget) {
    // The magnetic heading inherits the levelling tilt times tan(dip): the alignment's own
    // error budget (the OnlineNavigator's; no re-levelling here, so its second-order term too).
    AlignmentErrorSources src;
    src.accel_noise_mps2 = alignment_accel_noise_mps2(config_.noise, window_s);
    src.magnetometer_samples = ca.samples_used;
    if (config_.magnetometer) {
      src.magnetometer = config_.magnetometer->sensor;
      src.declination_sigma_rad = config_.magnetometer->reference.sigma.declination_rad;
    } else {
      src.magnetometer = config_.alignment_magnetometer;
      const Eigen::Vector3d b_n = s0.q_nb.toRotationMatrix() * ca.mean_mag_ut;
      src.declination_sigma_rad =
          config_.alignment_declination_sigma_rad
              ? *config_.alignment_declination_sigma_rad
              : reference_sigma(config_.alignment_reference, std::hypot(b_n.x(), b_n.y()))
                    .declination_rad;
    }
    const AlignmentJacobians j = alignment_jacobians(ca.mean_accel_mps2, ca.mean_mag_ut,
                                                     config_.declination_rad, std::nullopt);
    set_alignment_covariance(
        filter_, alignment_covariance(j, ca.mean_mag_ut,
                                      filter_.p().block<3, 3>(kAccelBias, kAccelBias), src));
  } else if (!config_.initial_q_nb) {
    level_tilt_covariance(filter_, s0.q_nb.toRotationMatrix(),
                          gravity_ned_mps2(config_.lat_rad, config_.height_m).z(),
                          config_.noise.accel_vrw_mps_per_sqrt_s, window_s);
  }
  alignment_.clear();
  alignment_.shrink_to_fit();
  last_epoch_s_ = s0.time_s;
  if (config_.method == AidingMethod::kRida) {
    // The encoder counts from here on are the reference (zero if no reading yet).
    encoder_ref_.establish(filter_, s0.q_nb, last_encoder_.value_or(0.0),
                           config_.encoder_sigma_rad);
  }
  mode_ = mode_at(s0.time_s);
  if (on_epoch) on_epoch(output());
}

void Navigator::epoch(double t, std::optional<double> encoder_angle_rad) {
  mode_ = mode_at(t);
  stop_lin_.predict(filter_, mode_ != NavMode::kFree, mech_->state());
  last_epoch_s_ = t;
  bool any = false;
  auto count = [&](const UpdateResult& r) {
    if (r.accepted) {
      ++counters_.updates_accepted;
      any = true;
    } else {
      ++counters_.updates_rejected;
    }
  };
  if (mode_ == NavMode::kZupt || mode_ == NavMode::kRida) {
    const Eigen::Vector3d residual =
        config_.zupt_residual_velocity ? config_.zupt_residual_velocity() : Eigen::Vector3d::Zero();
    count(apply_zupt(filter_, mech_->state().vel_ned_mps - residual, config_.zupt_sigma_mps,
                     config_.zupt_gate_nis));
  }
  if (mode_ == NavMode::kRida && encoder_angle_rad && encoder_ref_.established()) {
    count(encoder_ref_.update(filter_, mech_->state().q_nb, *encoder_angle_rad,
                              config_.encoder_sigma_rad, config_.encoder_gate_nis));
  }
  if (any) feed_back();
  if (config_.magnetometer && !survey_done_ && mode_ == NavMode::kRida &&
      survey_time_s_ >= config_.magnetometer->survey_s && survey_.revolutions() >= 1.0) {
    take_survey(t);
  }
  if (on_epoch) on_epoch(output());
}

void Navigator::take_survey(double t) {
  survey_done_ = true;
  const MagneticSurveyResult r =
      apply_magnetic_survey(filter_, mech_->state().q_nb.toRotationMatrix(),
                            last_encoder_.value_or(0.0), survey_, *config_.magnetometer, t);
  if (r.attempted) {
    if (r.applied) {
      ++counters_.updates_accepted;
      feed_back();
    } else {
      ++counters_.updates_rejected;
    }
  }
  last_survey_ = r;
}

void Navigator::feed_back() {
  feed_back_error_state(filter_, mech_->mutable_state(),
                        {accel_bias_, gyro_bias_, gyro_scale_z_, accel_drift_, gyro_drift_},
                        encoder_ref_);
}

NavOutput Navigator::output() const {
  NavOutput o;
  o.mode = mode_;
  if (!mech_) return o;
  const NavState& s = mech_->state();
  o.time_s = s.time_s;
  o.attitude = euler_from_quat(s.q_nb);
  o.vel_ned_mps = s.vel_ned_mps;
  o.lat_rad = s.lat_rad;
  o.lon_rad = s.lon_rad;
  o.height_m = s.height_m;
  const StateMatrix& p = filter_.p();
  for (int k = 0; k < 3; ++k) {
    o.attitude_sigma_rad(k) = std::sqrt(std::max(0.0, p(kAttitude + k, kAttitude + k)));
    o.vel_sigma_mps(k) = std::sqrt(std::max(0.0, p(kVelocity + k, kVelocity + k)));
  }
  o.gyro_bias_radps = gyro_bias_;
  o.accel_bias_mps2 = accel_bias_;
  o.gyro_scale_z = gyro_scale_z_;
  o.gyro_drift_radps = gyro_drift_;
  o.accel_drift_mps2 = accel_drift_;
  return o;
}

}  // namespace ridanet::nav
