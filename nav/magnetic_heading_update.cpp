#include "nav/magnetic_heading_update.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "nav/state_index.hpp"

namespace ridanet::nav {

MagneticSurveyResult apply_magnetic_survey(ErrorStateFilter& filter, const Eigen::Matrix3d& c_nb,
                                           double encoder_rad, const RotationSurvey& survey,
                                           const MagnetometerAiding& ma, double time_s,
                                           bool update_heading) {
  const Eigen::Matrix3d c_nh =
      c_nb *
      Eigen::AngleAxisd(encoder_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose();
  const Eigen::Vector3d m_h = survey.mean_housing_field_ut();
  const StateMatrix& p = filter.p();
  const double tilt_sigma =
      std::sqrt(std::max(0.0, 0.5 * (p(kAttitude, kAttitude) + p(kAttitude + 1, kAttitude + 1))));
  MagneticSurveyResult r;
  r.time_s = time_s;
  r.revolutions = survey.revolutions();
  r.housing_field_ut = m_h;
  r.c_nh_est = c_nh;
  r.quality = check_survey_quality(m_h, c_nh, ma.reference, ma.sensor, survey.samples(), tilt_sigma,
                                   ma.qc_sigmas);
  r.heading = survey_heading(m_h, c_nh, ma.reference, ma.sensor, survey.samples(), c_nb.col(2));
  if (!r.quality.passed() || !update_heading) return r;
  Eigen::Matrix<double, 1, kStateCount> h = Eigen::Matrix<double, 1, kStateCount>::Zero();
  h.block<1, 3>(0, kAttitude) = r.heading.h_attitude.transpose();
  Eigen::Matrix<double, 1, 1> y, rr;
  y(0) = r.heading.innovation_rad;
  rr(0, 0) = r.heading.sigma_rad * r.heading.sigma_rad;
  r.attempted = true;
  r.applied = filter.update<1>(y, h, rr, ma.gate_nis).accepted;
  return r;
}

}  // namespace ridanet::nav
