// Minimum curvature against the ISCWSA standard well paths (published positions, rounded to
// 0.01 m: a correct implementation is within 0.006 m at every station) and against closed-form
// circular arcs computed here independently.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "nav/csv_reader.hpp"
#include "nav/survey.hpp"

namespace {

using ridanet::nav::minimum_curvature;
using ridanet::nav::SurveyStation;

constexpr double kDeg = std::numbers::pi / 180.0;

class IscwsaWell : public ::testing::TestWithParam<std::string> {};

TEST_P(IscwsaWell, EveryStationWithin6mm) {
  const std::string path =
      std::string(RIDANET_DATA_DIR) + "/iscwsa-wellpaths/" + GetParam() + ".csv";
  const auto table = ridanet::nav::read_table_file(path);
  const auto md = table.column("md_m"), inc = table.column("inc_deg"),
             azi = table.column("azi_deg"), tvd = table.column("tvd_m"),
             north = table.column("north_m"), east = table.column("east_m");
  ASSERT_GT(table.rows.size(), 50u) << path;
  std::vector<SurveyStation> stations;
  for (const auto& r : table.rows) stations.push_back({r[md], r[inc] * kDeg, r[azi] * kDeg});
  const auto& first = table.rows.front();
  const auto points = minimum_curvature(stations, {first[tvd], first[north], first[east]});
  ASSERT_EQ(points.size(), table.rows.size());
  constexpr double kTol_m = 0.006;  // data/README.md: published values rounded to 0.01 m
  double worst_m = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& r = table.rows[i];
    EXPECT_NEAR(points[i].tvd_m, r[tvd], kTol_m) << table.where(i);
    EXPECT_NEAR(points[i].north_m, r[north], kTol_m) << table.where(i);
    EXPECT_NEAR(points[i].east_m, r[east], kTol_m) << table.where(i);
    worst_m =
        std::max({worst_m, std::abs(points[i].tvd_m - r[tvd]),
                  std::abs(points[i].north_m - r[north]), std::abs(points[i].east_m - r[east])});
  }
  std::printf("%s: worst station error %.6f m\n", GetParam().c_str(), worst_m);
}

INSTANTIATE_TEST_SUITE_P(AllSix, IscwsaWell,
                         ::testing::Values("reference", "01", "02", "03", "04", "05"));

// A build from vertical at constant curvature is exactly a circular arc: minimum curvature
// must reproduce TVD = R sin(theta), horizontal = R (1 - cos(theta)) with no approximation.
TEST(MinimumCurvature, ConstantBuildIsExactCircle) {
  const double build_radpm = 3.0 * kDeg / 30.0;  // 3 deg/30 m
  const double radius_m = 1.0 / build_radpm;
  const double azi = 47.0 * kDeg;
  std::vector<SurveyStation> stations;
  for (int k = 0; k <= 30; ++k) {
    const double md = 30.0 * k;
    stations.push_back({md, md * build_radpm, azi});
  }
  const auto points = minimum_curvature(stations, {});
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double theta = stations[k].inc_rad;
    const double horiz = radius_m * (1.0 - std::cos(theta));
    EXPECT_NEAR(points[k].tvd_m, radius_m * std::sin(theta), 1e-9);
    EXPECT_NEAR(points[k].north_m, horiz * std::cos(azi), 1e-9);
    EXPECT_NEAR(points[k].east_m, horiz * std::sin(azi), 1e-9);
    if (k > 0) {
      EXPECT_NEAR(points[k].dogleg_severity_radpm, build_radpm, 1e-12);
    }
  }
}

// A pure turn at constant inclination: dogleg from the spherical law of cosines (the textbook
// arccos form, evaluated here independently), fine for a 10-degree turn.
TEST(MinimumCurvature, DoglegMatchesArccosFormForLargeAngles) {
  const SurveyStation a{100.0, 30.0 * kDeg, 10.0 * kDeg}, b{130.0, 33.0 * kDeg, 20.0 * kDeg};
  const double arccos_form =
      std::acos(std::cos(b.inc_rad - a.inc_rad) - std::sin(a.inc_rad) * std::sin(b.inc_rad) *
                                                      (1.0 - std::cos(b.azi_rad - a.azi_rad)));
  EXPECT_NEAR(ridanet::nav::dogleg_rad(a, b), arccos_form, 1e-12);
}

// Small doglegs: the series branch and the closed form agree where both are accurate, and a
// straight hole has RF exactly 1.
TEST(MinimumCurvature, RatioFactorSmallDoglegLimit) {
  EXPECT_DOUBLE_EQ(ridanet::nav::ratio_factor(0.0), 1.0);
  for (double b : {2e-4, 1e-3, 1e-2}) {
    EXPECT_NEAR(ridanet::nav::ratio_factor(b), 2.0 / b * std::tan(0.5 * b), 1e-12) << b;
  }
  // Below the switch the series must equal the closed form (tan has no cancellation at b > 0).
  for (double b : {1e-8, 1e-6, 0.99999e-4}) {
    EXPECT_NEAR(ridanet::nav::ratio_factor(b), 2.0 / b * std::tan(0.5 * b), 1e-15) << b;
  }
  // A straight inclined section: displacement = course length along the tangent.
  const std::vector<SurveyStation> s{{0.0, 60.0 * kDeg, 90.0 * kDeg},
                                     {30.0, 60.0 * kDeg, 90.0 * kDeg}};
  const auto p = minimum_curvature(s, {});
  EXPECT_NEAR(p[1].east_m, 30.0 * std::sin(60.0 * kDeg), 1e-12);
  EXPECT_NEAR(p[1].tvd_m, 30.0 * std::cos(60.0 * kDeg), 1e-12);
  EXPECT_NEAR(p[1].north_m, 0.0, 1e-12);
}

TEST(MinimumCurvature, RejectsBadStations) {
  const std::vector<SurveyStation> backwards{{100.0, 0.1, 0.0}, {90.0, 0.1, 0.0}};
  EXPECT_THROW(minimum_curvature(backwards, {}), std::invalid_argument);
  const std::vector<SurveyStation> inc{{0.0, 0.0, 0.0}, {30.0, 3.5, 0.0}};
  EXPECT_THROW(minimum_curvature(inc, {}), std::invalid_argument);
}

}  // namespace
