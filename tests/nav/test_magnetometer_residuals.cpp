// The simulated magnetometer's residuals (nav/magnetometer_residuals.hpp) at the ISCWSA MWD
// model's 1 sigma for a calibrated tool, written out here from Williamson, SPE 67616 (2000),
// Table 2: bias MBZ 70 nT, scale factor MSXY/MSZ 0.0016, axial interference AMIL 220 nT; and
// the assumed 2 uT raw x/y hard iron. 4000 draws: each sample sigma within 5 % (the 99.9 %
// band of a sample standard deviation of 4000 normal draws is about ±3.7 %).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "nav/magnetometer_residuals.hpp"

namespace ridanet::nav {
namespace {

double sample_sigma(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

TEST(MagnetometerResiduals, DrawsTheIscwsaSigmasOfACalibratedTool) {
  constexpr int kDraws = 4000;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n;
  std::vector<double> hx, hz, sxx, szz, sxy, axial;
  for (int k = 0; k < kDraws; ++k) {
    MagnetometerParams p;
    p.noise_ut = 0.5;
    draw_magnetometer_residuals(p, SurveySensorSigma{}, kRawHardIron_ut, rng, n);
    EXPECT_EQ(p.noise_ut, 0.5) << "the noise is the preset's, not drawn";
    ASSERT_EQ(p.soft_iron(0, 1), p.soft_iron(1, 0));
    ASSERT_EQ(p.soft_iron(1, 2), p.soft_iron(2, 1));
    hx.push_back(p.hard_iron_ut.x());
    hz.push_back(p.hard_iron_ut.z());
    sxx.push_back(p.soft_iron(0, 0) - 1.0);
    szz.push_back(p.soft_iron(2, 2) - 1.0);
    sxy.push_back(p.soft_iron(0, 1));
    axial.push_back(p.axial_interference_ut);
  }
  EXPECT_NEAR(sample_sigma(hz), 0.070, 0.05 * 0.070);
  EXPECT_NEAR(sample_sigma(axial), 0.220, 0.05 * 0.220);
  EXPECT_NEAR(sample_sigma(sxx), 0.0016, 0.05 * 0.0016);
  EXPECT_NEAR(sample_sigma(szz), 0.0016, 0.05 * 0.0016);
  EXPECT_NEAR(sample_sigma(sxy), 0.0016, 0.05 * 0.0016);
  EXPECT_NEAR(sample_sigma(hx), 2.0, 0.05 * 2.0);
}

}  // namespace
}  // namespace ridanet::nav
