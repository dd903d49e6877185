// `ridanet nav` as a user runs it: the built binary, files written here, exit codes, messages.
// The record replayed is a perfect static IMU at the thesis lab written from first principles
// (gyro = C_bn w_ie^n, accel = -C_bn g^n, mag = C_bn B^n): the navigator must report the
// attitude it was written with.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "tests/support/cli_run.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

using RunResult = ridanet::test_support::CliRun;
RunResult run(const std::string& args) {
  return ridanet::test_support::run_ridanet("nav " + args);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// Static, level, azimuth 70 deg at 51.0794278 N: 130 s at 150 Hz, ridanet format.
// bad_line_after: insert a NaN row after that many data rows (0: none).
std::string static_record(int bad_after = 0, bool backwards = false) {
  const double lat = 51.0794278 * kDeg, w = 7.292115e-5, g = 9.8107;  // g: lab, approx.
  const double az = 70.0 * kDeg;
  // Level at azimuth az: C_bn = Rz(az)^T.
  auto to_body = [az](double n, double e, double d, double out[3]) {
    out[0] = std::cos(az) * n + std::sin(az) * e;
    out[1] = -std::sin(az) * n + std::cos(az) * e;
    out[2] = d;
  };
  double gyro[3], mag[3];
  to_body(w * std::cos(lat), 0.0, -w * std::sin(lat), gyro);
  const double decl = 14.7666 * kDeg, incl = 73.0 * kDeg;
  to_body(56.0 * std::cos(incl) * std::cos(decl), 56.0 * std::cos(incl) * std::sin(decl),
          56.0 * std::sin(incl), mag);
  std::ostringstream s;
  s.precision(12);
  s << "# ridanet-imu-record v1\n# sample_rate_hz=150\n# latitude_deg=51.0794278\n"
       "# longitude_deg=-114.132858\n# height_m=1106.6\n# declination_deg=14.7666\n"
       "time_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,accel_z_mps2,"
       "mag_x_ut,mag_y_ut,mag_z_ut,encoder_angle_rad\n";
  for (int k = 0; k < 150 * 130; ++k) {
    double t = k / 150.0;
    if (backwards && k == 200) t = 1.0;  // earlier than the previous row
    s << t << ',' << gyro[0] << ',' << gyro[1] << ',' << gyro[2] << ",0,0," << -g << ',' << mag[0]
      << ',' << mag[1] << ',' << mag[2] << ",0\n";
    if (bad_after > 0 && k + 1 == bad_after) s << t + 0.001 << ",nan,0,0,0,0,-9.8,1,0,1,0\n";
  }
  return s.str();
}

}  // namespace

TEST(NavCommand, HelpExitsZeroAndNamesTheInterface) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* s :
       {"--method", "--monte-carlo", "--runs", "--imu", "--json", "--seed", "--skip-bad-rows"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

TEST(NavCommand, MonteCarloJsonHasTheFixedKeys) {
  const RunResult r = run("--monte-carlo --runs 2 --imu adis16488a --json --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"rida_mean_azimuth_error_deg", "zupt_mean_azimuth_error_deg",
                        "rida_azimuth_sigma_deg", "zupt_azimuth_sigma_deg"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(j[k].is_number()) << k;
    EXPECT_TRUE(std::isfinite(j[k].get<double>())) << k;
  }
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["imu"], "adis16488a");
  EXPECT_NE(r.err.find("run 2/2"), std::string::npos) << "progress on stderr";
}

// --azimuth-deg and --outage reach the Monte Carlo's experiment (the table's azimuth, the
// reference outage), and a second --outage is refused.
TEST(NavCommand, MonteCarloTakesTheTableAzimuthAndTheOutage) {
  const RunResult r =
      run("--monte-carlo --runs 1 --imu adis16488a --json --seed 3 --azimuth-deg 160 --outage 1:2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["experiment"]["azimuth_deg"].get<double>(), 160.0);
  EXPECT_EQ(j["experiment"]["outage_s"][0].get<double>(), 1.0);
  EXPECT_EQ(j["experiment"]["outage_s"][1].get<double>(), 2.0);
  const RunResult two =
      run("--monte-carlo --runs 1 --imu adis16488a --json --outage 1:2 --outage 3:4");
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.err.find("--outage"), std::string::npos) << two.err;
}

TEST(NavCommand, MonteCarloTakesTheSpinSenseAndReportsTheStartNees) {
  const RunResult r =
      run("--monte-carlo --runs 1 --imu adis16488a --json --seed 3 --rida-rate-dps -281.25");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["experiment"]["rotation_rate_dps"].get<double>(), -281.25);
  EXPECT_TRUE(j["rida_per_state_nees_start"].contains("gyro_bias_x")) << r.out;
  EXPECT_TRUE(j["zupt_per_state_nees_start"].contains("gyro_bias_x")) << r.out;
  const RunResult zero = run("--monte-carlo --runs 1 --imu adis16488a --json --rida-rate-dps 0");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_NE(zero.err.find("--rida-rate-dps"), std::string::npos) << zero.err;
}

TEST(NavCommand, MonteCarloTracksTheReferenceTiltAndTakesTheEncoderReading) {
  const RunResult plain = run("--monte-carlo --runs 1 --imu adis16488a --json --seed 3");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json p = nlohmann::json::parse(plain.out);
  EXPECT_EQ(p["reference_tilt"], "untracked");
  EXPECT_EQ(p["encoder_reading"], "truncating");
  // Untracked, the tilt states are inert and not reported (nor counted in the pooled NEES).
  EXPECT_FALSE(p["rida_per_state_nees"].contains("reference_tilt_x")) << plain.out;
  const RunResult r =
      run("--monte-carlo --runs 1 --imu adis16488a --json --seed 3 --track-reference-tilt "
          "--encoder-reading white");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["reference_tilt"], "tracked");
  EXPECT_EQ(j["encoder_reading"], "white");
  EXPECT_TRUE(j["rida_per_state_nees"].contains("reference_tilt_x")) << r.out;
  EXPECT_TRUE(j["rida_per_state_nees"].contains("reference_tilt_y")) << r.out;
  EXPECT_FALSE(j["zupt_per_state_nees"].contains("reference_tilt_x")) << r.out;
  const RunResult bad =
      run("--monte-carlo --runs 1 --imu adis16488a --json --encoder-reading gray");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--encoder-reading"), std::string::npos) << bad.err;
}

// --table-position-error reaches the Monte Carlo (the JSON echoes it and the R-IDA runs change;
// the ZUPT stop, held at the commanded 0 where the error is 0, does not), and a bad value is
// refused naming the flag.
TEST(NavCommand, MonteCarloTakesTheTablePositionError) {
  const std::string base = "--monte-carlo --runs 1 --imu adis16488a --json --seed 3";
  const RunResult plain = run(base);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json p = nlohmann::json::parse(plain.out);
  EXPECT_EQ(p["table_position_error"], "none");
  const RunResult r = run(base + " --table-position-error stepper");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["table_position_error"], "stepper");
  EXPECT_NE(j["rida_per_state_nees"]["spin_reference"], p["rida_per_state_nees"]["spin_reference"]);
  EXPECT_EQ(j["zupt_per_state_nees"], p["zupt_per_state_nees"]);
  const RunResult bad = run(base + " --table-position-error wobbly");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--table-position-error"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("none or stepper"), std::string::npos) << bad.err;
}

TEST(NavCommand, MonteCarloRejectsUnknownImu) {
  const RunResult r = run("--monte-carlo --runs 1 --imu gyro9000 --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("memsense"), std::string::npos) << r.err;
}

TEST(NavCommand, ReplayOfAPerfectStaticRecordReportsItsAttitude) {
  const std::string path = write_temp("nav_static.csv", static_record());
  for (const char* method : {"rida", "zupt", "none"}) {
    const RunResult r = run(path + " --method " + method);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream in(r.out);
    std::string header, line, last;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("time_s,mode,roll_deg,pitch_deg,azimuth_deg", 0), 0u) << header;
    int rows = 0;
    while (std::getline(in, line)) {
      last = line;
      ++rows;
    }
    EXPECT_GT(rows, 90);  // 10 s after a 120 s alignment at 10 Hz
    std::vector<std::string> f;
    std::istringstream ls(last);
    std::string field;
    while (std::getline(ls, field, ',')) f.push_back(field);
    ASSERT_GE(f.size(), 5u);
    // Tolerances: the record's gravity is rounded (9.8107 vs normal gravity at the lab,
    // 1e-4 relative), which tilts nothing but leaves the heading from the magnetometer exact.
    EXPECT_NEAR(std::stod(f[2]), 0.0, 0.01) << last;
    EXPECT_NEAR(std::stod(f[3]), 0.0, 0.01) << last;
    EXPECT_NEAR(std::stod(f[4]), 70.0, 0.01) << last;
  }
}

TEST(NavCommand, BadRowStopsWithItsLineNumberOrIsSkippedWhenAsked) {
  // Data rows start on line 8 (7 header/metadata lines): the NaN row follows data row 500.
  const std::string path = write_temp("nav_nan.csv", static_record(500));
  const RunResult bad = run(path);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("nav_nan.csv:508"), std::string::npos) << bad.err;
  const RunResult skip = run(path + " --skip-bad-rows");
  EXPECT_EQ(skip.exit_code, 0) << skip.err;
  EXPECT_NE(skip.err.find("1 rows skipped"), std::string::npos) << skip.err;
}

TEST(NavCommand, TimeGoingBackwardsIsReportedWithTheLine) {
  const std::string path = write_temp("nav_back.csv", static_record(0, true));
  const RunResult r = run(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nav_back.csv:208"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not increase"), std::string::npos) << r.err;
}

TEST(NavCommand, ThesisFileWithWrongColumnCountAndRidaWithoutEncoder) {
  std::string text;
  for (int k = 0; k < 10; ++k) text += "0 0 0 0 0 -1 0.3 0.1 0.9\n";
  text += "0 0 0 0 0 -1 0.3 0.1\n";
  const RunResult r = run(write_temp("nav_thesis.txt", text));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nav_thesis.txt:11"), std::string::npos) << r.err;
  std::string ok;
  for (int k = 0; k < 10; ++k) ok += "0 0 0 0 0 -1 0.3 0.1 0.9\n";
  const RunResult rida = run(write_temp("nav_thesis_ok.txt", ok) + " --method rida");
  EXPECT_EQ(rida.exit_code, 2);
  EXPECT_NE(rida.err.find("--rida-rate-dps"), std::string::npos) << rida.err;
}

TEST(NavCommand, NoFileIsBadInput) {
  const RunResult r = run("");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(NavCommand, ThesisFormatRidaReplayFollowsTheTable) {
  // Thesis 9-column text (deg/s, g, a.u.): 120 s static, then 30 s at 281.25 deg/s about body z,
  // level, starting at azimuth 70 deg; perfect sensors written from first principles. With the
  // commanded rate as the encoder reference the final azimuth must be the table's:
  // 70 + 281.25 * 30 = 8507.5 deg -> 227.5 deg (tolerance 0.2 deg: the rate step between two
  // samples leaves up to half a sample, 0.94 deg, for the encoder update to remove).
  const double lat = 51.0794278 * kDeg, w = 7.292115e-5, g = 9.8107 / 9.80665;
  const double rate = 281.25 * kDeg;
  const double decl = 14.7666 * kDeg, incl = 73.0 * kDeg;
  const double bn = std::cos(incl) * std::cos(decl), be = std::cos(incl) * std::sin(decl);
  const double bd = std::sin(incl);
  std::ostringstream s;
  s.precision(12);
  for (int k = 0; k <= 150 * 150; ++k) {
    const double t = k / 150.0;
    const double az = 70.0 * kDeg + (t > 120.0 ? rate * (t - 120.0) : 0.0);
    const double c = std::cos(az), sn = std::sin(az);
    const double gx = c * w * std::cos(lat), gy = -sn * w * std::cos(lat);
    const double gz = -w * std::sin(lat) + (t > 120.0 ? rate : 0.0);
    s << gx / kDeg << ' ' << gy / kDeg << ' ' << gz / kDeg << " 0 0 " << -g << ' '
      << c * bn + sn * be << ' ' << -sn * bn + c * be << ' ' << bd << '\n';
  }
  const std::string path = write_temp("nav_thesis_rida.txt", s.str());
  const RunResult r = run(path + " --method rida --rida-rate-dps 281.25 --rida-start-s 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string last = r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1);
  std::vector<std::string> f;
  std::istringstream ls(last);
  std::string field;
  while (std::getline(ls, field, ',')) f.push_back(field);
  ASSERT_GE(f.size(), 5u) << last;
  EXPECT_NEAR(std::stod(f[0]), 150.0, 0.01);
  double d = std::stod(f[4]) - 227.5;
  d -= 360.0 * std::round(d / 360.0);
  EXPECT_NEAR(d, 0.0, 0.2) << last;
}
