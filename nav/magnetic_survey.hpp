// Magnetometer survey taken while the capsule spins, with the MWD field-quality check.
//
// The capsule turns about body z inside a housing at rest; the encoder gives the angle theta of
// the sensor frame relative to the housing (C_hb = Rz(theta)). De-rotating each reading into
// the housing frame, m_h = Rz(theta) m_b, and averaging over whole revolutions keeps the
// Earth's field (constant in the housing) and cancels what turns with the sensor: the x/y hard
// iron, and the anisotropic x/y part of a symmetric soft-iron matrix (which averages to its
// isotropic mean, a scale that does not change heading). What does not cancel -- the spin-axis
// components of hard iron, the drill string's axial interference, the z scale -- changes |B|
// and dip, which is what the field-quality check looks at, as in MWD practice (a survey whose
// total field or dip disagrees with the reference beyond tolerance is flagged and not used).
//
// Heading measurement. With the INS's housing attitude C_nh_est = (I + [eps x]) C_nh_true the
// field it implies, b = C_nh_est m_h, has a horizontal direction atan2(b_E, b_N) that differs
// from the reference declination D by
//   y = eps_D - tan(I) (eps_N cos D + eps_E sin D) + (D_true - D_ref) + v,
// I the dip: the tilt error enters amplified by tan I (3.2 at the thesis lab). The declination
// error of the reference is common to every reading of a stop, so the survey makes ONE update
// per stop with R = sigma_D^2 + the sensor's share; repeating it would average down an error
// that does not average.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "nav/magnetic_reference.hpp"

namespace ridanet::nav {

// Sensor errors that do not cancel under rotation, 1 sigma (ISCWSA MWD error model, Williamson
// SPE 67616 (2000) Table 2: magnetometer bias MBXY/MBZ 70 nT, scale factor MSXY/MSZ 0.0016,
// axial drill-string interference AMIL 220 nT).
struct SurveySensorSigma {
  double bias_ut = 0.070;
  double scale = 0.0016;
  double axial_ut = 0.220;
  double noise_ut = 0.0;  // per-sample noise, averaged over the survey's samples
};

// Accumulates the housing-frame field over whole revolutions.
class RotationSurvey {
 public:
  void reset();
  void add(const Eigen::Vector3d& mag_b_ut, double encoder_angle_rad);
  // One increment sample's magnetometer reading (nav/increment_integrator.hpp): the mean of the
  // `sensor_samples` point readings in (start, end] while the capsule turned at a steady rate
  // from encoder angle theta_start to theta_end. At 281.25 deg/s and 5 Hz that is 56 deg: the
  // mean is Rz(-theta_c) K m_h, with the samples' centre angle theta_c = theta_start +
  // (N + 1) delta / 2 (delta = (theta_end - theta_start) / N, half a sample past the interval's
  // middle) and K = diag(k, k, 1), k = sin(N delta / 2) / (N sin(delta / 2)) (the Dirichlet
  // kernel of N equally spaced angles). De-rotating by the interval's middle instead would turn
  // the housing field by delta / 2 (0.94 deg at 150 Hz) in every interval alike: a heading
  // error that rotation does not average. Counts as N samples.
  void add_interval(const Eigen::Vector3d& mean_mag_b_ut, double theta_start_rad,
                    double theta_end_rad, std::size_t sensor_samples);
  double revolutions() const;  // whole revolutions completed
  std::size_t samples() const { return whole_count_; }
  // Mean housing-frame field over the whole revolutions; zero before the first one.
  Eigen::Vector3d mean_housing_field_ut() const;

 private:
  bool started_ = false;
  double start_angle_rad_ = 0.0;
  double next_boundary_rad_ = 0.0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  std::size_t count_ = 0;
  Eigen::Vector3d whole_sum_ = Eigen::Vector3d::Zero();
  std::size_t whole_count_ = 0;
  int whole_revs_ = 0;
};

struct SurveyQuality {
  FieldElements measured;       // |B| and dip (from the INS tilt) of the survey
  double total_error_ut = 0.0;  // measured - reference
  double dip_error_rad = 0.0;
  double total_tolerance_ut = 0.0;  // k sigma of what the error budget expects
  double dip_tolerance_rad = 0.0;
  bool total_ok = false;
  bool dip_ok = false;
  bool passed() const { return total_ok && dip_ok; }
};

struct SurveyHeading {
  double innovation_rad = 0.0;                           // atan2(b_E, b_N) - D_ref, wrapped
  Eigen::Vector3d h_attitude = Eigen::Vector3d::Zero();  // row on eps (N, E, D)
  double sigma_rad = 0.0;                                // measurement 1 sigma (reference + sensor)
};

// The field-quality check: |B| and dip of the survey against the reference, with tolerance
// k_sigma times the expected error (reference uncertainty, sensor bias/scale/axial/noise, and
// for dip the INS tilt sigma).
SurveyQuality check_survey_quality(const Eigen::Vector3d& mean_housing_field_ut,
                                   const Eigen::Matrix3d& c_nh_est, const MagneticReference& ref,
                                   const SurveySensorSigma& sensor, std::size_t samples,
                                   double tilt_sigma_rad, double k_sigma);

// The heading measurement of a survey (see the header comment). tool_axis_ned: the spin axis in
// NED, along which the axial interference acts.
SurveyHeading survey_heading(const Eigen::Vector3d& mean_housing_field_ut,
                             const Eigen::Matrix3d& c_nh_est, const MagneticReference& ref,
                             const SurveySensorSigma& sensor, std::size_t samples,
                             const Eigen::Vector3d& tool_axis_ned);

}  // namespace ridanet::nav
