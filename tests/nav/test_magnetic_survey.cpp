// Magnetometer model, reference field and the rotation survey with its field-quality check.
// Published field value: WMM2020 test values (NOAA NCEI, WMM2020testvalues.pdf / README of
// WMM2020COF): 2020.0, 14 N 143 E, D 0.12 deg, I 13.08 deg, X 34916.8 nT, Y 70.2 nT,
// Z 8114.9 nT, F 35847.5 nT.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "nav/attitude.hpp"
#include "nav/magnetic_reference.hpp"
#include "nav/magnetic_survey.hpp"
#include "nav/magnetometer_model.hpp"

using namespace ridanet::nav;

namespace {
constexpr double kDeg = kDegToRad;
const Eigen::Vector3d kWmmXyz_ut(34.9168, 0.0702, 8.1149);
constexpr double kWmmF_ut = 35.8475, kWmmD_deg = 0.12, kWmmI_deg = 13.08;

MagneticReference wmm_test_reference(MagneticReferenceModel model, double total_scale = 1.0) {
  MagneticReference r;
  r.field = {kWmmF_ut * total_scale, kWmmI_deg * kDeg, kWmmD_deg * kDeg};
  r.sigma = reference_sigma(model, std::hypot(kWmmXyz_ut.x(), kWmmXyz_ut.y()));
  return r;
}

struct SpinResult {
  RotationSurvey survey;
  Eigen::Matrix3d c_nh;
};

// A level capsule at azimuth 70 deg spun about body z for `turns`, field from the WMM test
// point, with hard iron, symmetric soft iron and axial interference.
SpinResult spin(double turns, const MagnetometerParams& params) {
  const Eigen::Matrix3d c_nh =
      Eigen::AngleAxisd(70.0 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  MagnetometerModel mag(params, kWmmXyz_ut, 5);
  SpinResult r;
  r.c_nh = c_nh;
  const int n = static_cast<int>(turns * 150.0 * 1.28);
  for (int k = 0; k <= n; ++k) {
    const double theta = 2.0 * kPi * k / (150.0 * 1.28);
    const Eigen::Matrix3d c_nb =
        c_nh * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    r.survey.add(mag.measure(c_nb), theta);
  }
  return r;
}
}  // namespace

TEST(MagneticReference, FieldFromElementsMatchesTheWmmTestValue) {
  const Eigen::Vector3d b =
      field_ned_from_declination_inclination(kWmmF_ut, kWmmD_deg * kDeg, kWmmI_deg * kDeg);
  // D and I are printed to 0.01 deg: X, Z to ~1 nT, Y to ~5 nT.
  EXPECT_NEAR(b.x(), kWmmXyz_ut.x(), 0.002);
  EXPECT_NEAR(b.y(), kWmmXyz_ut.y(), 0.006);
  EXPECT_NEAR(b.z(), kWmmXyz_ut.z(), 0.006);
  const FieldElements e = field_elements(kWmmXyz_ut);
  EXPECT_NEAR(e.total_ut, kWmmF_ut, 0.0002);
  EXPECT_NEAR(e.dip_rad / kDeg, kWmmI_deg, 0.005);
  EXPECT_NEAR(e.declination_rad / kDeg, kWmmD_deg, 0.005);
}

TEST(MagneticReference, WmmDeclinationSigmaGrowsWhereTheHorizontalFieldIsWeak) {
  const auto strong = reference_sigma(MagneticReferenceModel::kWmm, 35.0);
  const auto weak = reference_sigma(MagneticReferenceModel::kWmm, 5.0);
  EXPECT_GT(weak.declination_rad, 2.0 * strong.declination_rad);
  EXPECT_LT(reference_sigma(MagneticReferenceModel::kIfr, 35.0).declination_rad,
            strong.declination_rad);
  EXPECT_THROW(magnetic_reference_from_string("igrf"), std::invalid_argument);
}

TEST(MagneticSurvey, RotationCancelsHardIronAndRecoversTheField) {
  MagnetometerParams p;
  p.hard_iron_ut = Eigen::Vector3d(4.0, -3.0, 0.0);  // 5 uT in x/y: cancels under rotation
  p.soft_iron << 1.01, 0.004, 0.0, 0.004, 0.99, 0.0, 0.0, 0.0, 1.0;  // symmetric, mean scale 1
  p.noise_ut = 0.045;
  const SpinResult r = spin(20.5, p);
  EXPECT_GE(r.survey.revolutions(), 20.0);
  const Eigen::Vector3d b = r.c_nh * r.survey.mean_housing_field_ut();
  EXPECT_LT((b - kWmmXyz_ut).norm(), 0.02) << b.transpose();
  // Without rotation the hard iron stays: a single reading is 5 uT off.
  MagnetometerModel still(p, kWmmXyz_ut, 5);
  EXPECT_GT((r.c_nh * still.measure(r.c_nh) - kWmmXyz_ut).norm(), 4.0);
  // Heading from the survey: true INS attitude -> innovation ~ 0 (declination of the field).
  const MagneticReference ref = wmm_test_reference(MagneticReferenceModel::kWmm);
  const SurveyHeading h =
      survey_heading(r.survey.mean_housing_field_ut(), r.c_nh, ref, SurveySensorSigma{},
                     r.survey.samples(), Eigen::Vector3d::UnitZ());
  EXPECT_LT(std::abs(h.innovation_rad) / kDeg, 0.02);
  EXPECT_NEAR(h.h_attitude.z(), 1.0, 1e-12);
  EXPECT_NEAR(h.h_attitude.x(), -std::tan(kWmmI_deg * kDeg) * std::cos(kWmmD_deg * kDeg), 1e-12);
}

TEST(MagneticSurvey, QualityCheckRejectsAOnePercentWrongTotalField) {
  MagnetometerParams p;
  p.hard_iron_ut = Eigen::Vector3d(4.0, -3.0, 0.05);
  p.noise_ut = 0.045;
  const SpinResult r = spin(20.5, p);
  SurveySensorSigma sensor;
  sensor.axial_ut = 0.0;  // a survey tool clear of the drill string (non-magnetic collars)
  sensor.noise_ut = p.noise_ut;
  const double tilt = 0.01 * kDeg;
  const SurveyQuality good = check_survey_quality(r.survey.mean_housing_field_ut(), r.c_nh,
                                                  wmm_test_reference(MagneticReferenceModel::kIfr),
                                                  sensor, r.survey.samples(), tilt, 3.0);
  EXPECT_TRUE(good.passed()) << good.total_error_ut << " vs " << good.total_tolerance_ut;
  const SurveyQuality bad =
      check_survey_quality(r.survey.mean_housing_field_ut(), r.c_nh,
                           wmm_test_reference(MagneticReferenceModel::kIfr, 1.01), sensor,
                           r.survey.samples(), tilt, 3.0);
  EXPECT_FALSE(bad.total_ok) << bad.total_error_ut << " vs " << bad.total_tolerance_ut;
  EXPECT_FALSE(bad.passed());
  EXPECT_NEAR(bad.total_error_ut, -0.01 * kWmmF_ut, 0.06);
}

TEST(MagnetometerModel, AxialInterferenceActsAlongTheToolAxis) {
  MagnetometerParams p;
  p.axial_interference_ut = 0.22;  // ISCWSA AMIL 220 nT
  MagnetometerModel m(p, kWmmXyz_ut, 1);
  const Eigen::Vector3d b = m.measure(Eigen::Matrix3d::Identity());
  EXPECT_NEAR(b.z() - kWmmXyz_ut.z(), 0.22, 1e-12);
  EXPECT_NEAR(b.x(), kWmmXyz_ut.x(), 1e-12);
}
