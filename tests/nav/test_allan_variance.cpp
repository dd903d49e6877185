// Allan deviation against NIST SP 1065 (Riley 2008) Table 31, the "NBS14" 1000-point test
// sequence, and against a naive cluster-average implementation written here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "nav/allan_variance.hpp"
#include "nav/csv_reader.hpp"

namespace {

using ridanet::nav::allan_deviation;
using ridanet::nav::AllanMethod;
using ridanet::nav::AllanPoint;

// NIST SP 1065 sec. 12.3: n0 = 1234567890, n_{k+1} = 16807 n_k mod (2^31 - 1), x = n / (2^31 - 1);
// the 1000 points are n0 .. n999 (n0 included: without it the published values are not met).
std::vector<double> nbs14_1000() {
  constexpr std::uint64_t kMod = 2147483647ULL;
  std::uint64_t n = 1234567890ULL;
  std::vector<double> y;
  for (int k = 0; k < 1000; ++k) {
    y.push_back(static_cast<double>(n) / static_cast<double>(kMod));
    n = (16807ULL * n) % kMod;
  }
  return y;
}

TEST(AllanDeviation, Nbs14PublishedValues) {
  const auto y = nbs14_1000();
  const std::vector<std::size_t> m{1, 10, 100};
  const auto adev = allan_deviation(y, 1.0, m, AllanMethod::kNonOverlapping);
  const auto oadev = allan_deviation(y, 1.0, m, AllanMethod::kOverlapping);
  ASSERT_EQ(adev.size(), 3u);
  ASSERT_EQ(oadev.size(), 3u);
  // Published to 7 significant digits: relative tolerance 1e-6.
  const double want_adev[] = {2.922319e-1, 9.965736e-2, 3.897804e-2};
  const double want_oadev[] = {2.922319e-1, 9.159953e-2, 3.241343e-2};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(adev[i].adev, want_adev[i], 1e-6 * want_adev[i]) << "tau=" << m[i];
    EXPECT_NEAR(oadev[i].adev, want_oadev[i], 1e-6 * want_oadev[i]) << "tau=" << m[i];
    EXPECT_DOUBLE_EQ(adev[i].tau_s, static_cast<double>(m[i]));
  }
  EXPECT_EQ(adev[2].terms, 9u);     // 10 clusters of 100 -> 9 differences
  EXPECT_EQ(oadev[2].terms, 801u);  // N - 2m + 1
}

// Straight from the definition: average disjoint (or all) clusters, difference neighbours.
double naive_adev(const std::vector<double>& y, std::size_t m, bool overlapping) {
  double sum = 0.0;
  std::size_t terms = 0;
  const std::size_t stride = overlapping ? 1 : m;
  for (std::size_t j = 0; j + 2 * m <= y.size(); j += stride) {
    double a = 0.0, b = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      a += y[j + i];
      b += y[j + m + i];
    }
    const double d = (b - a) / static_cast<double>(m);
    sum += d * d;
    ++terms;
  }
  return std::sqrt(sum / (2.0 * static_cast<double>(terms)));
}

TEST(AllanDeviation, MatchesNaiveDefinitionOnBiasedNoise) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<double> y;
  for (int i = 0; i < 5000; ++i) y.push_back(1e3 + noise(rng));  // large offset: cancellation
  const std::vector<std::size_t> m{1, 3, 17, 250, 2500};
  for (const bool overlapping : {false, true}) {
    const auto got = allan_deviation(
        y, 0.01, m, overlapping ? AllanMethod::kOverlapping : AllanMethod::kNonOverlapping);
    ASSERT_EQ(got.size(), m.size());
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double want = naive_adev(y, m[i], overlapping);
      EXPECT_NEAR(got[i].adev, want, 1e-9 * want) << "m=" << m[i] << " ovl=" << overlapping;
    }
  }
}

TEST(AllanDeviation, ClusterSizesThatDoNotFitAreSkipped) {
  const std::vector<double> y(10, 1.0);
  const std::vector<std::size_t> m{0, 1, 5, 6};
  EXPECT_EQ(allan_deviation(y, 1.0, m).size(), 2u);
  EXPECT_THROW(allan_deviation(y, 0.0, m), std::invalid_argument);
}

// White rate noise of std sigma at period tau0 has ADEV = sigma / sqrt(m) exactly in
// expectation, so N = sigma sqrt(tau0) (IEEE 952 C.1). 200 000 samples: the -1/2 fit uses many
// points; 3 % tolerance covers the estimator's scatter (seeded).
TEST(AllanDeviation, RandomWalkFromWhiteNoise) {
  const double sigma = 0.05, tau0 = 0.01;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> y(200000);
  for (auto& v : y) v = noise(rng);
  const auto sizes = ridanet::nav::log_spaced_cluster_sizes(y.size(), 10);
  const auto curve = allan_deviation(y, tau0, sizes);
  const auto terms = ridanet::nav::read_noise_terms(curve);
  EXPECT_GT(terms.random_walk_points, 10u);
  EXPECT_NEAR(terms.random_walk, sigma * std::sqrt(tau0), 0.03 * sigma * std::sqrt(tau0));
}

// A hand-made curve: -1/2 slope with N = 0.002, a flat floor at 1e-4, then +1/2 slope. The
// floor must read as bias instability B = 1e-4 / 0.6643 and N must be read exactly.
TEST(AllanDeviation, NoiseTermsFromConstructedCurve) {
  std::vector<AllanPoint> curve;
  for (double tau = 0.01; tau < 1e4; tau *= 1.5) {
    const double white = 0.002 / std::sqrt(tau);
    const double rrw = 1e-4 * std::sqrt(tau / 2000.0);
    curve.push_back({0, tau, std::max({white, 1e-4, rrw}), 100});
  }
  const auto t = ridanet::nav::read_noise_terms(curve);
  EXPECT_NEAR(t.random_walk, 0.002, 1e-12);
  EXPECT_NEAR(t.min_adev, 1e-4, 1e-15);
  EXPECT_NEAR(t.bias_instability, 1e-4 / 0.6642824702, 1e-12);
  EXPECT_GE(t.tau_at_min_s, 400.0);
  EXPECT_LE(t.tau_at_min_s, 2000.0);
}

// Real data: the Xsens gyro during the record's first 50 s at rest (data/, raw counts,
// ~100 Hz). At short tau a MEMS gyro is white-noise dominated, so the random-walk coefficient
// read off the -1/2 line must agree with the one computed independently from the sample
// standard deviation, N = sigma sqrt(tau0) (IEEE 952 C.1), within 10 % (bias drift and
// quantisation make the two differ slightly).
TEST(AllanDeviation, XsensGyroAtRestRandomWalkMatchesSampleSigma) {
  ridanet::nav::CsvOptions o;
  o.format = ridanet::nav::TableFormat::kWhitespaceNoHeader;
  o.expected_columns = 4;
  const auto t = ridanet::nav::read_table_file(
      std::string(RIDANET_DATA_DIR) + "/xsens-static-positions/xsens_gyro.mat", o);
  const double tau0 = (t.rows[4999][0] - t.rows[0][0]) / 4999.0;
  for (std::size_t axis = 1; axis <= 3; ++axis) {
    std::vector<double> y;
    for (std::size_t i = 0; i < 5000; ++i) y.push_back(t.rows[i][axis]);
    double mean = 0.0;
    for (double v : y) mean += v;
    mean /= static_cast<double>(y.size());
    double ss = 0.0;
    for (double v : y) ss += (v - mean) * (v - mean);
    const double sigma = std::sqrt(ss / static_cast<double>(y.size() - 1));
    const auto curve = allan_deviation(y, tau0, ridanet::nav::log_spaced_cluster_sizes(y.size()));
    const auto terms = ridanet::nav::read_noise_terms(curve);
    std::printf(
        "axis %zu: sigma %.3f counts, N(Allan) %.4f, sigma*sqrt(tau0) %.4f counts*sqrt(s), "
        "min ADEV %.4f counts at tau %.2f s\n",
        axis, sigma, terms.random_walk, sigma * std::sqrt(tau0), terms.min_adev,
        terms.tau_at_min_s);
    EXPECT_GT(terms.random_walk_points, 3u) << axis;
    EXPECT_NEAR(terms.random_walk, sigma * std::sqrt(tau0), 0.1 * sigma * std::sqrt(tau0)) << axis;
  }
}

}  // namespace
