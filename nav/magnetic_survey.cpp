#include "nav/magnetic_survey.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "nav/attitude.hpp"

namespace ridanet::nav {

void RotationSurvey::reset() {
  *this = RotationSurvey{};
}

void RotationSurvey::add(const Eigen::Vector3d& mag_b, double theta) {
  if (!started_) {
    started_ = true;
    start_angle_rad_ = theta;
    next_boundary_rad_ = 2.0 * kPi;
  }
  sum_ += Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) * mag_b;
  ++count_;
  // Snapshot at every whole revolution (either direction) since the start.
  if (std::abs(theta - start_angle_rad_) >= next_boundary_rad_) {
    whole_sum_ = sum_;
    whole_count_ = count_;
    ++whole_revs_;
    next_boundary_rad_ += 2.0 * kPi;
  }
}

void RotationSurvey::add_interval(const Eigen::Vector3d& mean_b, double theta_s, double theta_e,
                                  std::size_t n) {
  if (n == 0) return;
  if (!started_) {
    started_ = true;
    start_angle_rad_ = theta_s;
    next_boundary_rad_ = 2.0 * kPi;
  }
  const double nn = static_cast<double>(n);
  const double delta = (theta_e - theta_s) / nn;
  const double theta_c = theta_s + 0.5 * (nn + 1.0) * delta;
  const double k =
      std::abs(delta) < 1e-9 ? 1.0 : std::sin(0.5 * nn * delta) / (nn * std::sin(0.5 * delta));
  // k > 0 while |theta_e - theta_s| < 2 pi, i.e. below 1800 deg/s at 5 Hz.
  const Eigen::Vector3d unscaled(mean_b.x() / k, mean_b.y() / k, mean_b.z());
  sum_ += nn * (Eigen::AngleAxisd(theta_c, Eigen::Vector3d::UnitZ()) * unscaled);
  count_ += n;
  if (std::abs(theta_e - start_angle_rad_) >= next_boundary_rad_) {
    whole_sum_ = sum_;
    whole_count_ = count_;
    ++whole_revs_;
    next_boundary_rad_ += 2.0 * kPi;
  }
}

double RotationSurvey::revolutions() const {
  return whole_revs_;
}

Eigen::Vector3d RotationSurvey::mean_housing_field_ut() const {
  return whole_count_ > 0 ? Eigen::Vector3d(whole_sum_ / static_cast<double>(whole_count_))
                          : Eigen::Vector3d::Zero();
}

namespace {

// Expected 1-sigma error of a survey's field vector from the sensor, per axis.
double sensor_axis_sigma_ut(const SurveySensorSigma& s, double field_ut, std::size_t samples) {
  const double noise = samples > 0 ? s.noise_ut / std::sqrt(static_cast<double>(samples)) : 0.0;
  return std::sqrt(s.bias_ut * s.bias_ut + s.scale * field_ut * s.scale * field_ut + noise * noise);
}

}  // namespace

SurveyQuality check_survey_quality(const Eigen::Vector3d& m_h, const Eigen::Matrix3d& c_nh,
                                   const MagneticReference& ref, const SurveySensorSigma& sensor,
                                   std::size_t samples, double tilt_sigma, double k) {
  SurveyQuality q;
  q.measured = field_elements(c_nh * m_h);
  q.total_error_ut = q.measured.total_ut - ref.field.total_ut;
  q.dip_error_rad = q.measured.dip_rad - ref.field.dip_rad;
  const double f = ref.field.total_ut;
  const double axis = sensor_axis_sigma_ut(sensor, f, samples);
  // |B|: reference, the sensor along the field (one axis' worth), the axial interference.
  const double sigma_total = std::sqrt(ref.sigma.total_ut * ref.sigma.total_ut + axis * axis +
                                       sensor.axial_ut * sensor.axial_ut);
  // Dip: reference, INS tilt, and the sensor/axial error across the field over |B|.
  const double cross = std::hypot(axis, sensor.axial_ut) / f;
  const double sigma_dip =
      std::sqrt(ref.sigma.dip_rad * ref.sigma.dip_rad + tilt_sigma * tilt_sigma + cross * cross);
  q.total_tolerance_ut = k * sigma_total;
  q.dip_tolerance_rad = k * sigma_dip;
  q.total_ok = std::abs(q.total_error_ut) <= q.total_tolerance_ut;
  q.dip_ok = std::abs(q.dip_error_rad) <= q.dip_tolerance_rad;
  return q;
}

SurveyHeading survey_heading(const Eigen::Vector3d& m_h, const Eigen::Matrix3d& c_nh,
                             const MagneticReference& ref, const SurveySensorSigma& sensor,
                             std::size_t samples, const Eigen::Vector3d& tool_axis) {
  SurveyHeading out;
  const Eigen::Vector3d b = c_nh * m_h;
  out.innovation_rad = wrap_pi(std::atan2(b.y(), b.x()) - ref.field.declination_rad);
  const double d = ref.field.declination_rad;
  const double tan_i = std::tan(ref.field.dip_rad);
  out.h_attitude = Eigen::Vector3d(-tan_i * std::cos(d), -tan_i * std::sin(d), 1.0);
  // Sensor share: a field error e perpendicular to the horizontal field turns the heading by
  // e_perp / H. Per-axis sensor error, plus the axial interference projected on the horizontal
  // perpendicular (sin I_tool sin A_tool for a tool at inclination I and magnetic azimuth A).
  const double h = std::hypot(ref.field.total_ut * std::cos(ref.field.dip_rad), 0.0);
  const Eigen::Vector3d perp(-std::sin(d), std::cos(d), 0.0);
  const double axis = sensor_axis_sigma_ut(sensor, ref.field.total_ut, samples);
  const double axial = sensor.axial_ut * perp.dot(tool_axis);
  // The x/y bias and scale of a spinning sensor average out of the horizontal; what stays is
  // the z axis' share through the tool's tilt, bounded here by the full per-axis figure times
  // the horizontal part of the tool axis.
  const double tilt_share = axis * std::hypot(tool_axis.x(), tool_axis.y());
  const double noise =
      samples > 0 ? sensor.noise_ut / std::sqrt(static_cast<double>(samples)) : sensor.noise_ut;
  const double sensor_rad = std::sqrt(axial * axial + tilt_share * tilt_share + noise * noise) / h;
  out.sigma_rad =
      std::sqrt(ref.sigma.declination_rad * ref.sigma.declination_rad + sensor_rad * sensor_rad);
  return out;
}

}  // namespace ridanet::nav
