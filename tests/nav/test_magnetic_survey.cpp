// Magnetometer model, reference field and the rotation survey with its field-quality check.
// Published field value: WMM2020 test values (NOAA NCEI, WMM2020testvalues.pdf / README of
// WMM2020COF): 2020.0, 14 N 143 E, D 0.12 deg, I 13.08 deg, X 34916.8 nT, Y 70.2 nT,
// Z 8114.9 nT, F 35847.5 nT.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "nav/attitude.hpp"
#include "nav/imu_simulator.hpp"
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
SpinResult spin(double turns, const MagnetometerParams& params,
                const Eigen::Vector3d& field_ned_ut = kWmmXyz_ut) {
  const Eigen::Matrix3d c_nh =
      Eigen::AngleAxisd(70.0 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  MagnetometerModel mag(params, field_ned_ut, 5);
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

// The field-quality check's |B| tolerance is 3 sigma of the expected error: the IFR1
// reference's 78 nT and the ISCWSA magnetometer bias (70 nT) and scale (0.0016 |B|). At the
// thesis lab's field (IGRF-13 dipole intensity, 53.0 uT) that is 0.41 uT and a 1 % error
// (0.53 uT) is rejected; at the WMM test point's weak 35.8 uT field it is 0.36 uT, 1.0 % of |B|, so
// there a 1 % error is at the tolerance and the check cannot be relied on to catch it.
TEST(MagneticSurvey, QualityCheckRejectsAOnePercentWrongTotalField) {
  MagnetometerParams p;
  p.hard_iron_ut = Eigen::Vector3d(4.0, -3.0, 0.05);
  p.noise_ut = 0.045;
  const Eigen::Vector3d lab =
      site_field_ned_ut(kThesisLabLatitude_deg * kDeg, kThesisLabLongitude_deg * kDeg,
                        kThesisLabHeight_m, kThesisDeclination_deg * kDeg);
  const SpinResult r = spin(20.5, p, lab);
  SurveySensorSigma sensor;
  sensor.axial_ut = 0.0;  // a survey tool clear of the drill string (non-magnetic collars)
  sensor.noise_ut = p.noise_ut;
  const double tilt = 0.01 * kDeg;
  const FieldElements f = field_elements(lab);
  auto reference = [&](double total_scale) {
    MagneticReference ref;
    ref.field = f;
    ref.field.total_ut *= total_scale;
    ref.sigma = reference_sigma(MagneticReferenceModel::kIfr, f.total_ut * std::cos(f.dip_rad));
    return ref;
  };
  const SurveyQuality good =
      check_survey_quality(r.survey.mean_housing_field_ut(), r.c_nh, reference(1.0), sensor,
                           r.survey.samples(), tilt, 3.0);
  EXPECT_TRUE(good.passed()) << good.total_error_ut << " vs " << good.total_tolerance_ut;
  const SurveyQuality bad =
      check_survey_quality(r.survey.mean_housing_field_ut(), r.c_nh, reference(1.01), sensor,
                           r.survey.samples(), tilt, 3.0);
  std::printf("lab |B| %.3f uT: 1 %% error %+.3f uT against a tolerance of %.3f uT\n", f.total_ut,
              bad.total_error_ut, bad.total_tolerance_ut);
  EXPECT_FALSE(bad.total_ok) << bad.total_error_ut << " vs " << bad.total_tolerance_ut;
  EXPECT_FALSE(bad.passed());
  EXPECT_NEAR(bad.total_error_ut, -0.01 * f.total_ut, 0.06);
  // The weak field of the WMM test point: the tolerance reaches 1 % of |B|.
  const SurveyQuality weak = check_survey_quality(r.survey.mean_housing_field_ut(), r.c_nh,
                                                  wmm_test_reference(MagneticReferenceModel::kIfr),
                                                  sensor, r.survey.samples(), tilt, 3.0);
  EXPECT_GT(weak.total_tolerance_ut, 0.0099 * kWmmF_ut);
}

TEST(MagnetometerModel, AxialInterferenceActsAlongTheToolAxis) {
  MagnetometerParams p;
  p.axial_interference_ut = 0.22;  // ISCWSA AMIL 220 nT
  MagnetometerModel m(p, kWmmXyz_ut, 1);
  const Eigen::Vector3d b = m.measure(Eigen::Matrix3d::Identity());
  EXPECT_NEAR(b.z() - kWmmXyz_ut.z(), 0.22, 1e-12);
  EXPECT_NEAR(b.x(), kWmmXyz_ut.x(), 1e-12);
}

// The increment form: each 5 Hz sample carries the mean of 30 point readings over a 56 deg arc
// (281.25 deg/s, 150 Hz). De-rotated by RotationSurvey::add_interval, whole revolutions give the
// housing field back, as the per-sample survey does; the brute-force means are computed here.
TEST(MagneticSurvey, IntervalMeansOverA56DegreeArcRecoverTheHousingField) {
  const Eigen::Vector3d m_h(12.0, -7.0, 40.0);  // housing frame, uT
  const Eigen::Vector3d hard(3.0, -2.0, 0.0);   // turns with the sensor
  constexpr int kN = 30;                        // sensor samples per interval
  const double delta = 281.25 * kDeg / 150.0;   // per sensor sample
  RotationSurvey per_interval, per_sample, naive;
  double theta = 0.3;
  for (int interval = 0; interval < 64 * 32 / 5 + 3; ++interval) {  // 64 revolutions
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const double theta_s = theta;
    for (int k = 1; k <= kN; ++k) {
      theta = theta_s + k * delta;
      const Eigen::Vector3d b = Eigen::AngleAxisd(-theta, Eigen::Vector3d::UnitZ()) * m_h + hard;
      sum += b;
      per_sample.add(b, theta);
    }
    const Eigen::Vector3d mean = sum / kN;
    per_interval.add_interval(mean, theta_s, theta, kN);
    // De-rotated by the interval's middle angle, without the arc's attenuation.
    naive.add(mean, 0.5 * (theta_s + theta));
  }
  ASSERT_GE(per_interval.revolutions(), 63.0);
  const Eigen::Vector3d got = per_interval.mean_housing_field_ut();
  const Eigen::Vector3d ref = per_sample.mean_housing_field_ut();
  // Left: the hard iron over the part of a revolution past the last whole one of each survey.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(got(i), m_h(i), 0.02) << i;
    EXPECT_NEAR(ref(i), m_h(i), 0.02) << i;
  }
  const double heading = std::atan2(m_h.y(), m_h.x());
  EXPECT_NEAR(std::atan2(got.y(), got.x()), heading, 2e-3);
  // The middle of the interval is half a sample before the samples' centre: the naive survey
  // turns the field by delta / 2 (0.94 deg) and shrinks it by the arc's sinc.
  const Eigen::Vector3d bad = naive.mean_housing_field_ut();
  EXPECT_NEAR(wrap_pi(std::atan2(bad.y(), bad.x()) - heading), -0.5 * delta, 2e-3);
  EXPECT_LT(std::hypot(bad.x(), bad.y()), 0.97 * std::hypot(m_h.x(), m_h.y()));
}
