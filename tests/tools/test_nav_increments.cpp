// `ridanet nav FILE --format increments`: a simulated connection stop (tests/nav/
// downhole_scenario.hpp) is written as the delivered-increment CSV; the CLI must replay it to
// exactly the final azimuth of an online navigator run here over the same samples with the same
// configuration (the CLI's arithmetic: degrees * kDegToRad, thesis-lab defaults), and the CSV
// must round-trip every double bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "nav/attitude.hpp"
#include "nav/imu_simulator.hpp"
#include "nav/increment_csv.hpp"
#include "nav/magnetometer_model.hpp"
#include "nav/monte_carlo.hpp"
#include "nav/online_navigator.hpp"
#include "nav/online_navigator_preset.hpp"
#include "tests/nav/downhole_scenario.hpp"
#include "tests/support/cli_run.hpp"

namespace ridanet::nav {
namespace {

TEST(NavIncrements, CsvRoundTripsAndTheCliMatchesTheOnlineNavigator) {
  test::Scenario sc;
  sc.preset = adis16488a_preset();
  sc.nav.alignment_s = 30.0;
  sc.nav.rida_request_after_static_s = 40.0;
  sc.nav.rida_duration_s = 60.0;
  sc.drop_fraction = 0.05;  // a few gaps, as a radio delivers
  const test::ScenarioRun run = test::run_scenario(sc);
  ASSERT_EQ(run.requests.size(), 1u);

  const std::string path = ::testing::TempDir() + "delivered_increments.csv";
  {
    std::ofstream f(path);
    write_increment_csv_header(f);
    for (std::size_t i = 0; i < run.delivered.size(); ++i) {
      write_increment_csv_row(f, i + 1, run.delivered[i]);
    }
  }
  const std::vector<IncrementRow> rows = read_increment_csv_file(path);
  ASSERT_EQ(rows.size(), run.delivered.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const OnlineSample& a = rows[i].sample;
    const OnlineSample& b = run.delivered[i];
    ASSERT_EQ(rows[i].seq, i + 1);
    ASSERT_EQ(a.time_ns, b.time_ns);
    ASSERT_EQ(a.interval_ns, b.interval_ns);
    ASSERT_EQ(std::memcmp(a.gyro_radps.data(), b.gyro_radps.data(), 24), 0) << i;
    ASSERT_EQ(std::memcmp(a.accel_mps2.data(), b.accel_mps2.data(), 24), 0) << i;
    ASSERT_EQ(std::memcmp(a.mag_ut.data(), b.mag_ut.data(), 24), 0) << i;
    ASSERT_EQ(a.encoder_rad.has_value(), b.encoder_rad.has_value());
    if (a.encoder_rad) {
      ASSERT_EQ(std::memcmp(&*a.encoder_rad, &*b.encoder_rad, 8), 0) << i;
    }
  }

  // The online navigator with the CLI's configuration for these flags.
  const double lat_deg = 51.0794278, height_m = 1106.6, decl_deg = 14.7666;
  OnlineNavigatorConfig cfg;
  cfg.lat_rad = lat_deg * kDegToRad;
  cfg.lon_rad = kThesisLabLongitude_deg * kDegToRad;
  cfg.height_m = height_m;
  cfg.declination_rad = decl_deg * kDegToRad;
  cfg.alignment_s = 30.0;
  cfg.rida_request_after_static_s = 40.0;
  cfg.rida_duration_s = 60.0;
  apply_sensor_preset(cfg, adis16488a_preset());
  OnlineNavigator nav(cfg);
  for (const OnlineSample& s : run.delivered) nav.push(s);
  nav.finish();
  const OnlineOutput o = nav.output();

  const test_support::CliRun r = test_support::run_ridanet(
      "nav " + path +
      " --format increments --json --quiet --imu adis16488a --lat-deg 51.0794278 --height-m "
      "1106.6 --declination-deg 14.7666 --alignment-s 30 --rida-request-after-s 40 "
      "--rida-duration-s 60");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["final"]["azimuth_rad"].get<double>(), o.attitude.azimuth_rad);
  EXPECT_EQ(j["final"]["roll_rad"].get<double>(), o.attitude.roll_rad);
  EXPECT_EQ(j["final"]["pitch_rad"].get<double>(), o.attitude.pitch_rad);
  EXPECT_EQ(j["final"]["azimuth_sigma_rad"].get<double>(), o.attitude_sigma_rad.z());
  EXPECT_EQ(j["stops"].get<std::size_t>(), nav.counters().stops);
  EXPECT_EQ(j["counters"]["gaps"].get<std::size_t>(), nav.counters().gaps);
  ASSERT_EQ(j["surveys"].size(), 1u);
  EXPECT_EQ(j["surveys"][0]["azimuth_deg"].get<double>(), nav.surveys()[0].azimuth_rad * kRadToDeg);
  ASSERT_EQ(j["rotation_requests"].size(), 1u);
  EXPECT_EQ(j["rotation_requests"][0]["time_ns"].get<std::uint64_t>(), run.requests[0].time_ns);

  // CSV output (no --json): one row per aligned sample, the nav command's columns.
  const test_support::CliRun csv = test_support::run_ridanet(
      "nav " + path +
      " --format increments --quiet --imu adis16488a --alignment-s 30 --rida-request-after-s 40 "
      "--rida-duration-s 60");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("time_s,mode,roll_deg,pitch_deg,azimuth_deg,", 0), 0u);
  EXPECT_NE(csv.out.find(",rida,"), std::string::npos);
  EXPECT_NE(csv.out.find(",zupt,"), std::string::npos);
}

// --aiding rida+mag: the navigator process' magnetometer configuration (site_magnetometer_aiding:
// the lab's field as reference, WMM uncertainty) over a stop whose capsule reads that field.
// From a given heading (--azimuth-deg, 2 deg sigma, no magnetometer heading yet) the survey is
// taken during the rotation, passes the field-quality check, and the hole azimuth it leaves is
// within 3 sigma of the scenario's 70 deg, with a sigma below half the gyro-only one. With the
// coarse alignment's magnetometer heading instead, the survey of that same stop is checked but
// not applied (its declination error is the alignment's: online_navigator.cpp).
TEST(NavIncrements, MagnetometerAidingTakesOneSurveyAndPullsTheAzimuthToTheTruth) {
  test::Scenario sc;
  sc.preset = adis16488a_preset();
  sc.nav.alignment_s = 30.0;
  sc.nav.rida_request_after_static_s = 40.0;
  sc.nav.rida_duration_s = 60.0;
  sc.field_ned_ut =
      site_field_ned_ut(kThesisLabLatitude_deg * kDegToRad, kThesisLabLongitude_deg * kDegToRad,
                        kThesisLabHeight_m, kThesisDeclination_deg * kDegToRad);
  sc.lat_rad = kThesisLabLatitude_deg * kDegToRad;
  sc.height_m = kThesisLabHeight_m;
  const test::ScenarioRun run = test::run_scenario(sc);
  ASSERT_EQ(run.requests.size(), 1u);
  const std::string path = ::testing::TempDir() + "delivered_increments_mag.csv";
  {
    std::ofstream f(path);
    write_increment_csv_header(f);
    for (std::size_t i = 0; i < run.delivered.size(); ++i) {
      write_increment_csv_row(f, i + 1, run.delivered[i]);
    }
  }
  // The scenario's body-x azimuth at the stop is not 70 deg (that is the hole's): the given
  // heading is the true one at the aligned sample.
  std::size_t first = 0;
  while (first < run.outputs.size() && !run.outputs[first].aligned) ++first;
  ASSERT_LT(first, run.outputs.size());
  const double given_deg = euler_from_quat(run.truth[first]).azimuth_rad * kRadToDeg;
  const std::string flags =
      " --format increments --json --quiet --imu adis16488a --alignment-s 30 "
      "--rida-request-after-s 40 --rida-duration-s 60";
  const std::string given = fmt::format(" --azimuth-deg {:.9f}", given_deg);
  const test_support::CliRun plain = test_support::run_ridanet("nav " + path + flags + given);
  const test_support::CliRun mag = test_support::run_ridanet(
      "nav " + path + flags + given + " --aiding rida+mag --mag-reference wmm");
  const test_support::CliRun aligned_mag =
      test_support::run_ridanet("nav " + path + flags + " --aiding rida+mag --mag-reference wmm");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(mag.exit_code, 0) << mag.err;
  ASSERT_EQ(aligned_mag.exit_code, 0) << aligned_mag.err;
  const nlohmann::json jp = nlohmann::json::parse(plain.out);
  const nlohmann::json jm = nlohmann::json::parse(mag.out);
  const nlohmann::json ja = nlohmann::json::parse(aligned_mag.out);
  EXPECT_EQ(jp["counters"]["magnetic_surveys"].get<std::size_t>(), 0u);
  EXPECT_EQ(jm["counters"]["magnetic_surveys"].get<std::size_t>(), 1u);
  EXPECT_EQ(jm["counters"]["magnetic_applied"].get<std::size_t>(), 1u);
  EXPECT_EQ(ja["counters"]["magnetic_surveys"].get<std::size_t>(), 1u);
  EXPECT_EQ(ja["counters"]["magnetic_applied"].get<std::size_t>(), 0u);
  EXPECT_EQ(ja["counters"]["magnetic_flagged"].get<std::size_t>(), 0u);
  ASSERT_EQ(jm["surveys"].size(), 1u);
  const nlohmann::json& v = jm["surveys"][0];
  ASSERT_TRUE(v.contains("magnetometer"));
  EXPECT_TRUE(v["magnetometer"]["quality_passed"].get<bool>());
  EXPECT_GE(v["magnetometer"]["revolutions"].get<double>(), 20.0);
  const double az = v["azimuth_deg"].get<double>(), sig = v["azimuth_sigma_deg"].get<double>();
  const double sig_plain = jp["surveys"][0]["azimuth_sigma_deg"].get<double>();
  std::printf(
      "hole azimuth: rida %.3f +- %.3f deg, rida+mag %.3f +- %.3f deg, magnetic alignment "
      "%.3f +- %.3f deg (truth 70)\n",
      jp["surveys"][0]["azimuth_deg"].get<double>(), sig_plain, az, sig,
      ja["surveys"][0]["azimuth_deg"].get<double>(),
      ja["surveys"][0]["azimuth_sigma_deg"].get<double>());
  EXPECT_LT(std::abs(az - 70.0), 3.0 * sig);
  EXPECT_LT(sig, 0.5 * sig_plain);
}

TEST(NavIncrements, BadRowNamesTheLineAndExitsTwo) {
  const std::string path = ::testing::TempDir() + "bad_increments.csv";
  {
    std::ofstream f(path);
    write_increment_csv_header(f);
    f << "1,200000000,200000000,0,0,0,0,0,-9.8,0,0,0,\n";
    f << "2,400000000,200000000,0,zero,0,0,0,-9.8,0,0,0,\n";
  }
  const test_support::CliRun r = test_support::run_ridanet("nav " + path + " --format increments");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(":3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gy"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ridanet::nav
