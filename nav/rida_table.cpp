#include "nav/rida_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "nav/earth.hpp"

namespace ridanet::nav {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

[[noreturn]] void bad_segment(std::size_t index, const char* field, const std::string& what) {
  throw std::invalid_argument(
      fmt::format("rida_table: profile segment {} ({}): {}; fix the profile", index, field, what));
}

}  // namespace

ProfileSegment ProfileSegment::hold(double duration_s) {
  ProfileSegment s;
  s.kind = Kind::kHold;
  s.duration_s = duration_s;
  return s;
}

ProfileSegment ProfileSegment::run(double rate_radps, double duration_s) {
  ProfileSegment s;
  s.kind = Kind::kRun;
  s.rate_radps = rate_radps;
  s.duration_s = duration_s;
  return s;
}

ProfileSegment ProfileSegment::move(std::int64_t microsteps, double max_rate_radps) {
  ProfileSegment s;
  s.kind = Kind::kMove;
  s.microsteps = microsteps;
  s.rate_radps = std::abs(max_rate_radps);
  return s;
}

std::vector<ProfileSegment> reciprocating_profile(std::int64_t microsteps_per_swing,
                                                  double max_rate_radps, int cycles,
                                                  double dwell_s) {
  std::vector<ProfileSegment> out;
  for (int c = 0; c < cycles; ++c) {
    out.push_back(ProfileSegment::move(microsteps_per_swing, max_rate_radps));
    if (dwell_s > 0.0) out.push_back(ProfileSegment::hold(dwell_s));
    out.push_back(ProfileSegment::move(-microsteps_per_swing, max_rate_radps));
    if (dwell_s > 0.0) out.push_back(ProfileSegment::hold(dwell_s));
  }
  return out;
}

Eigen::Matrix3d dcm_nb_from_roll_pitch_azimuth(double roll_rad, double pitch_rad,
                                               double azimuth_rad) {
  return (Eigen::AngleAxisd(azimuth_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

RidaTable::RidaTable(const RidaTableConfig& config, std::vector<ProfileSegment> profile)
    : config_(config) {
  microstep_rad_ =
      config.microstep_rad > 0.0 ? config.microstep_rad : kStepperMicrostep_deg * kDegToRad;
  if (!(config.rotation_axis_b.norm() > 0.0)) {
    throw std::invalid_argument("rida_table: RidaTableConfig.rotation_axis_b must be non-zero");
  }
  if (!(config.max_accel_radps2 >= 0.0)) {
    throw std::invalid_argument("rida_table: RidaTableConfig.max_accel_radps2 must be >= 0");
  }
  frame_ = make_spin_frame(
      dcm_nb_from_roll_pitch_azimuth(config.roll_rad, config.pitch_rad, config.azimuth_rad),
      config.rotation_axis_b, config.latitude_rad, config.height_m, config.lever_arm_b_m);

  const double a = config.max_accel_radps2;
  double t = 0.0;
  double angle = 0.0;
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const ProfileSegment& p = profile[i];
    Segment s;
    s.start_s = t;
    s.start_angle_rad = angle;
    s.accel_radps2 = a;
    double total_angle = 0.0;
    switch (p.kind) {
      case ProfileSegment::Kind::kHold:
        if (!(p.duration_s >= 0.0)) bad_segment(i, "hold", "duration_s must be >= 0");
        s.end_s = t + p.duration_s;
        break;
      case ProfileSegment::Kind::kRun: {
        if (!(p.duration_s >= 0.0)) bad_segment(i, "run", "duration_s must be >= 0");
        if (!std::isfinite(p.rate_radps)) bad_segment(i, "run", "rate_radps must be finite");
        s.rate_radps = p.rate_radps;
        s.ramp_s = a > 0.0 ? std::abs(p.rate_radps) / a : 0.0;
        if (2.0 * s.ramp_s > p.duration_s) {
          bad_segment(i, "run",
                      fmt::format("ramps take {:.3f} s at the acceleration limit but the run lasts "
                                  "{:.3f} s; lengthen it or raise max_accel_radps2",
                                  2.0 * s.ramp_s, p.duration_s));
        }
        s.end_s = t + p.duration_s;
        total_angle = s.rate_radps * (p.duration_s - s.ramp_s);
        break;
      }
      case ProfileSegment::Kind::kMove: {
        if (!(p.rate_radps > 0.0) || !std::isfinite(p.rate_radps)) {
          bad_segment(i, "move", "needs a finite max rate > 0");
        }
        total_angle = static_cast<double>(p.microsteps) * microstep_rad_;
        const double dist = std::abs(total_angle);
        const double sign = total_angle < 0.0 ? -1.0 : 1.0;
        double peak = p.rate_radps;
        double duration = 0.0;
        if (a <= 0.0) {
          duration = dist / peak;
        } else if (dist >= peak * peak / a) {
          s.ramp_s = peak / a;
          duration = dist / peak + s.ramp_s;
        } else {  // triangular: never reaches the max rate
          peak = std::sqrt(dist * a);
          s.ramp_s = peak / a;
          duration = 2.0 * s.ramp_s;
        }
        s.rate_radps = sign * peak;
        s.end_s = t + duration;
        break;
      }
    }
    segments_.push_back(s);
    t = s.end_s;
    angle += total_angle;
  }
}

RidaTable::Kinematics RidaTable::kinematics(double time_s) const {
  if (segments_.empty() || time_s <= segments_.front().start_s) return {0.0, 0.0, 0.0};
  // Last segment starting at or before time_s.
  std::size_t lo = 0;
  std::size_t hi = segments_.size();
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    if (segments_[mid].start_s <= time_s) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const Segment& s = segments_[lo];
  const double d = s.end_s - s.start_s;
  const double r = s.rate_radps;
  const double total = r * (d - s.ramp_s);
  const double tau = std::min(time_s - s.start_s, d);
  const double alpha = (r < 0.0 ? -1.0 : 1.0) * s.accel_radps2;
  if (r == 0.0) return {s.start_angle_rad, 0.0, 0.0};
  if (tau < s.ramp_s) return {s.start_angle_rad + 0.5 * alpha * tau * tau, alpha * tau, alpha};
  if (tau <= d - s.ramp_s) return {s.start_angle_rad + r * (tau - 0.5 * s.ramp_s), r, 0.0};
  const double rem = d - tau;
  if (time_s >= s.end_s) return {s.start_angle_rad + total, 0.0, 0.0};
  return {s.start_angle_rad + total - 0.5 * alpha * rem * rem, alpha * rem, -alpha};
}

double RidaTable::angle_rad(double time_s) const {
  const Kinematics k = kinematics(time_s);
  return k.angle + config_.position_error.error_rad(k.angle);
}
double RidaTable::rate_radps(double time_s) const {
  const Kinematics k = kinematics(time_s);
  return k.rate * (1.0 + config_.position_error.at(k.angle).slope);
}
double RidaTable::commanded_angle_rad(double time_s) const {
  return kinematics(time_s).angle;
}

std::int64_t RidaTable::microstep_count(double time_s) const {
  return std::llround(kinematics(time_s).angle / microstep_rad_);
}

SpinFrame make_spin_frame(const Eigen::Matrix3d& dcm_nb0, const Eigen::Vector3d& axis_b,
                          double latitude_rad, double height_m,
                          const Eigen::Vector3d& lever_arm_b_m) {
  SpinFrame f;
  f.dcm_nb0 = dcm_nb0;
  f.axis_b = axis_b.normalized();
  f.earth_rate_n = earth::kRotationRate_radps *
                   Eigen::Vector3d(std::cos(latitude_rad), 0.0, -std::sin(latitude_rad));
  f.gravity_mps2 = earth::normal_gravity_mps2(latitude_rad, height_m);
  f.lever_arm_b_m = lever_arm_b_m;
  return f;
}

TableTruth spin_truth(const SpinFrame& f, double time_s, double angle_rad, double rate_radps,
                      double accel_radps2) {
  TableTruth out;
  out.time_s = time_s;
  out.angle_rad = angle_rad;
  out.rate_radps = rate_radps;
  out.accel_radps2 = accel_radps2;
  out.dcm_nb = f.dcm_nb0 * Eigen::AngleAxisd(angle_rad, f.axis_b).toRotationMatrix();
  out.q_nb = Eigen::Quaterniond(out.dcm_nb).normalized();
  const Eigen::Matrix3d c_bn = out.dcm_nb.transpose();
  const Eigen::Vector3d w_ie_b = c_bn * f.earth_rate_n;
  const Eigen::Vector3d w_nb_b = rate_radps * f.axis_b;
  out.gyro_radps = w_ie_b + w_nb_b;
  out.accel_mps2 = c_bn * Eigen::Vector3d(0.0, 0.0, -f.gravity_mps2);
  const Eigen::Vector3d& r = f.lever_arm_b_m;
  if (r.squaredNorm() > 0.0) {
    const Eigen::Vector3d v_b = w_nb_b.cross(r);  // velocity of the sensor relative to n
    out.accel_mps2 +=
        (accel_radps2 * f.axis_b).cross(r) + w_nb_b.cross(v_b) + 2.0 * w_ie_b.cross(v_b);
  }
  return out;
}

TableTruth RidaTable::truth(double time_s) const {
  const Kinematics k = kinematics(time_s);
  TableTruth out;
  if (config_.position_error.empty()) {
    out = spin_truth(frame_, time_s, k.angle, k.rate, k.accel);
  } else {
    const StepperPositionError::Value e = config_.position_error.at(k.angle);
    out = spin_truth(frame_, time_s, k.angle + e.error_rad, k.rate * (1.0 + e.slope),
                     k.accel * (1.0 + e.slope) + k.rate * k.rate * e.curvature);
  }
  out.microstep_count = std::llround(k.angle / microstep_rad_);
  return out;
}

TableTruth RidaTable::truth_over_interval(double time_s, double interval_s) const {
  if (config_.position_error.empty()) return truth(time_s);
  if (!(interval_s > 0.0)) {
    throw std::invalid_argument("rida_table: truth_over_interval needs interval_s > 0");
  }
  const Kinematics k = kinematics(time_s);
  const double e_now = config_.position_error.error_rad(k.angle);
  const double e_before = config_.position_error.error_rad(kinematics(time_s - interval_s).angle);
  TableTruth out = spin_truth(frame_, time_s, k.angle + e_now,
                              k.rate + (e_now - e_before) / interval_s, k.accel);
  out.microstep_count = std::llround(k.angle / microstep_rad_);
  return out;
}

}  // namespace ridanet::nav
