// The magnetometer heading update of a stop, shared by the offline Navigator and the
// OnlineNavigator (the navigator process): the stop's rotation survey (nav/magnetic_survey.hpp)
// is field-quality checked against the reference and, if it passes, makes ONE heading update
// (the reference declination error is common to the whole stop, so repeating it would average
// down an error that does not average).
#pragma once

#include <Eigen/Core>

#include "nav/error_state_filter.hpp"
#include "nav/magnetic_survey.hpp"

namespace ridanet::nav {

struct MagnetometerAiding {
  MagneticReference reference;
  SurveySensorSigma sensor;
  double survey_s = 60.0;    // rotation time averaged before the survey is taken
  double qc_sigmas = 3.0;    // field-quality tolerance, in sigmas of the expected error
  double gate_nis = 15.137;  // 99.99 %, 1 dof
};

struct MagneticSurveyResult {
  double time_s = 0.0;
  double revolutions = 0.0;
  Eigen::Vector3d housing_field_ut = Eigen::Vector3d::Zero();  // the survey's mean field
  Eigen::Matrix3d c_nh_est = Eigen::Matrix3d::Identity();      // the INS housing attitude it used
  SurveyQuality quality;
  SurveyHeading heading;
  bool attempted = false;  // passed the quality check, so the update was tried
  bool applied = false;    // ... and passed the innovation gate
};

// c_nb: the INS attitude now; encoder_rad: the capsule angle vs the housing now (C_hb =
// Rz(encoder)). Updates `filter` when the survey passes (the caller feeds the error state
// back when result.applied).
// update_heading false: the quality check only (nothing is attempted).
MagneticSurveyResult apply_magnetic_survey(ErrorStateFilter& filter, const Eigen::Matrix3d& c_nb,
                                           double encoder_rad, const RotationSurvey& survey,
                                           const MagnetometerAiding& aiding, double time_s,
                                           bool update_heading = true);

}  // namespace ridanet::nav
