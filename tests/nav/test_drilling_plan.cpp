// The drilling schedule along the ISCWSA reference well: depths and phase times from the stand
// length, ROP and compression written out here; the transported frame's hole axis against the
// well path's own interpolation (point_at_md, a separate closed form); the truth's angular rate
// and specific force against numerical derivatives of that frame and of point_at_md's
// positions; at a stop, exactly the Earth rate and normal gravity at the capsule's depth.
#include "nav/drilling_plan.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "nav/earth.hpp"
#include "nav/hole_direction.hpp"

namespace ridanet::nav {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

WellPath reference_well() {
  return read_well_path(std::string(RIDANET_DATA_DIR) + "/iscwsa-wellpaths/reference.csv");
}

DrillingPlanParams build_section() {
  DrillingPlanParams p;
  p.start_md_m = 1200.0;  // in the reference well's 2 deg / 30 m build, azimuth 180
  p.stands = 3;
  p.rop_m_per_h = 30.0;
  p.time_compression = 60.0;
  p.first_stop_s = 40.0;
  p.connection_s = 30.0;
  p.string = drilling_vibration("mild");
  p.string.ramp_s = 2.0;
  p.lat_rad = 47.0 * kDeg;
  p.height_m = 300.0;
  return p;
}

TEST(DrillingPlan, DepthsAndPhasesFollowTheStandLengthRopAndCompression) {
  const DrillingPlan plan(reference_well(), build_section());
  // 3 joints of 9.14 m; 27.42 m at 30 m/h is 3290.4 s, / 60 = 54.84 s of model time.
  EXPECT_DOUBLE_EQ(plan.stand_length_m(), 27.42);
  EXPECT_NEAR(plan.drill_s(), 54.84, 1e-9);
  EXPECT_NEAR(plan.duration_s(), 40.0 + 3 * (54.84 + 30.0), 1e-9);
  EXPECT_NEAR(plan.td_md_m(), 1200.0 + 3 * 27.42, 1e-9);
  EXPECT_EQ(plan.point_at(10.0).phase, DrillingPhase::kStop);
  EXPECT_DOUBLE_EQ(plan.md_at(39.9), 1200.0);
  const auto mid = plan.point_at(40.0 + 54.84 / 2);
  EXPECT_EQ(mid.phase, DrillingPhase::kDrilling);
  EXPECT_EQ(mid.stand, 1);
  EXPECT_NEAR(mid.md_m, 1200.0 + 27.42 / 2, 1e-9);
  EXPECT_NEAR(mid.md_rate_mps, 2.0 * 27.42 / 54.84, 1e-9);  // peak of 1 - cos
  const auto conn2 = plan.point_at(plan.connection_start_s(2) + 1.0);
  EXPECT_EQ(conn2.phase, DrillingPhase::kStop);
  EXPECT_EQ(conn2.stand, 2);
  EXPECT_NEAR(conn2.md_m, 1200.0 + 2 * 27.42, 1e-9);
  EXPECT_NEAR(plan.md_at(plan.duration_s() - 0.1), plan.td_md_m(), 1e-9);
}

TEST(DrillingPlan, TransportedFrameFollowsTheWellPathsTangent) {
  const WellPath w = reference_well();
  const DrillingPlan plan(w, build_section());
  for (double md = 1200.0; md <= plan.td_md_m(); md += 3.7) {
    const SurveyPoint p = w.at_md(md);
    const Eigen::Vector3d t(std::sin(p.station.inc_rad) * std::cos(p.station.azi_rad),
                            std::sin(p.station.inc_rad) * std::sin(p.station.azi_rad),
                            std::cos(p.station.inc_rad));
    EXPECT_LT((plan.dcm_base_at_md(md).col(2) - t).norm(), 1e-12) << "md " << md;
  }
  // The file's own figures at a station: md 1260 m, inc 17.33 deg, azimuth 180.
  const Eigen::Matrix3d c = plan.dcm_base_at_md(1260.0);
  EXPECT_NEAR(inclination_of_body_z(c) / kDeg, 17.33, 1e-9);
  EXPECT_NEAR(azimuth_of_body_z(c) / kDeg, 180.0, 1e-9);
}

TEST(DrillingPlan, TruthMatchesNumericalDerivativesOfThePath) {
  const WellPath w = reference_well();
  const DrillingPlan plan(w, build_section());
  const double h = 1e-4;
  for (double t : {45.0, 60.0, 67.4, 80.0, plan.drill_start_s(2) + 20.0}) {
    const TableTruth tr = plan.truth(t, 0.3, 0.0, 0.0);
    const DrillingKinematics k = plan.kinematics_at(t);
    // Angular rate: d/dt C_nb from neighbouring instants, Earth and transport rate added
    // (Titterton & Weston eq. 3.72: w_en = [v_E / (R_N + h), -v_N / (R_M + h),
    // -v_E tan(lat) / (R_N + h)]).
    const Eigen::Matrix3d c0 = plan.truth(t - h, 0.3, 0.0, 0.0).dcm_nb;
    const Eigen::Matrix3d c1 = plan.truth(t + h, 0.3, 0.0, 0.0).dcm_nb;
    const Eigen::AngleAxisd d(c0.transpose() * c1);  // body rotation over 2h
    const Eigen::Vector3d w_nb_b = d.axis() * d.angle() / (2.0 * h);
    const double rn = earth::transverse_radius_m(k.lat_rad) + k.height_m;
    const double rm = earth::meridian_radius_m(k.lat_rad) + k.height_m;
    const Eigen::Vector3d& v = k.vel_ned_mps;
    const Eigen::Vector3d w_in_n(
        earth::kRotationRate_radps * std::cos(k.lat_rad) + v.y() / rn, -v.x() / rm,
        -earth::kRotationRate_radps * std::sin(k.lat_rad) - v.y() * std::tan(k.lat_rad) / rn);
    const Eigen::Vector3d rate_error = tr.gyro_radps - w_nb_b - tr.dcm_nb.transpose() * w_in_n;
    // Central-difference error h^2 / 6 x the stick-slip's third derivative (~12 rad/s^3).
    EXPECT_LT(rate_error.norm(), 1e-7) << "t " << t;
    // Specific force: second difference of point_at_md's positions.
    const auto pos = [&](double s) {
      const SurveyPoint p = w.at_md(plan.md_at(s));
      return Eigen::Vector3d(p.north_m, p.east_m, p.tvd_m);
    };
    const double hp = 1e-2;
    const Eigen::Vector3d a_n = (pos(t + hp) - 2.0 * pos(t) + pos(t - hp)) / (hp * hp);
    const Eigen::Vector3d v_n = (pos(t + hp) - pos(t - hp)) / (2.0 * hp);
    EXPECT_LT((k.vel_ned_mps - v_n).norm(), 1e-4) << "t " << t;
    EXPECT_LT((k.accel_ned_mps2 - a_n).norm(), 1e-3) << "t " << t;
  }
}

TEST(DrillingPlan, AtAConnectionTheCapsuleReadsEarthRateAndGravityAtItsDepth) {
  const DrillingPlan plan(reference_well(), build_section());
  const double t = plan.connection_start_s(3) + 5.0;
  const DrillingKinematics k = plan.kinematics_at(t);
  const TableTruth tr = plan.truth(t, 0.0, 0.0, 0.0);
  EXPECT_NEAR(tr.gyro_radps.norm(), earth::kRotationRate_radps, 1e-15);
  // Height drops by the TVD drilled: md 1200 -> 1282.26 m on the build (published TVD at
  // md 1200: 1198.20 m; at 1260 and 1290: 1256.05 and 1284.53 m, so about 1277.2 m at TD).
  EXPECT_NEAR(300.0 - k.height_m, 79.0, 0.3);
  EXPECT_NEAR(tr.accel_mps2.norm(), earth::normal_gravity_mps2(k.lat_rad, k.height_m), 1e-12);
  // Body z is the hole: specific force along it is -g cos(inclination).
  EXPECT_NEAR(tr.accel_mps2.z(), -tr.accel_mps2.norm() * std::cos(k.path.station.inc_rad), 1e-9);
  // The string has turned the tool face and stopped.
  EXPECT_EQ(k.string.rate_radps, 0.0);
  EXPECT_GT(k.string.angle_rad, 3 * 2 * std::numbers::pi);
}

TEST(DrillingPlan, RefusesAPlanPastTheEndOfThePathNamingTheField) {
  auto p = build_section();
  p.stands = 100;  // 2742 m from md 1200: past TD 2940 m
  try {
    DrillingPlan plan(reference_well(), p);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stands"), std::string::npos) << e.what();
  }
  p = build_section();
  p.time_compression = 100000.0;  // 0.03 s of drilling: shorter than the string's ramps
  EXPECT_THROW(DrillingPlan(reference_well(), p), std::invalid_argument);
}

}  // namespace
}  // namespace ridanet::nav
