// `ridanet survey` as a user runs it: the built binary, real files, exit codes and messages.
// Reference positions are the ISCWSA published values in data/ (0.006 m tolerance:
// published values are rounded to 0.01 m, our output to 0.0001 m).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_run.hpp"

namespace {

using RunResult = ridanet::test_support::CliRun;
std::string slurp(const std::string& path) {
  return ridanet::test_support::slurp_file(path);
}
RunResult run(const std::string& args) {
  return ridanet::test_support::run_ridanet("survey " + args);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::vector<std::vector<double>> parse_csv_body(const std::string& text, std::string* header) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

TEST(SurveyCommand, ReproducesIscwsaWell02) {
  const std::string path = std::string(RIDANET_DATA_DIR) + "/iscwsa-wellpaths/02.csv";
  const auto r = run(path + " --start-north 100");  // well 02 starts at N = 100 m
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header, ref_header;
  const auto rows = parse_csv_body(r.out, &header);
  const auto ref = parse_csv_body(slurp(path), &ref_header);
  EXPECT_EQ(header, "md_m,inc_deg,azi_deg,tvd_m,north_m,east_m,dls_deg_per_30m");
  ASSERT_EQ(rows.size(), ref.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 7u);
    for (std::size_t c = 0; c < 6; ++c) EXPECT_NEAR(rows[i][c], ref[i][c], 0.006) << i << "," << c;
  }
}

TEST(SurveyCommand, ColumnsInAnyOrderExtraColumnsIgnored) {
  // 3 deg/30 m build due east, from vertical: DLS must read 3.0 and the arc be a circle.
  const auto path = write_temp("order.csv",
                               "azi_deg,comment_code,inc_deg,md_m\n"
                               "90,7,0,0\n"
                               "90,7,3,30\n"
                               "90,7,6,60\n");
  const auto r = run(path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv_body(r.out, &header);
  ASSERT_EQ(rows.size(), 3u);
  const double radius_m = 30.0 / (3.0 * M_PI / 180.0);
  const double theta = 6.0 * M_PI / 180.0;
  EXPECT_NEAR(rows[2][0], 60.0, 1e-9);
  EXPECT_NEAR(rows[2][3], radius_m * std::sin(theta), 1e-4);
  EXPECT_NEAR(rows[2][5], radius_m * (1.0 - std::cos(theta)), 1e-4);
  EXPECT_NEAR(rows[2][4], 0.0, 1e-4);
  EXPECT_NEAR(rows[1][6], 3.0, 1e-4);
  EXPECT_NEAR(rows[2][6], 3.0, 1e-4);
}

const char* kBadFile =
    "md_m,inc_deg,azi_deg\n"  // line 1
    "0,0,0\n"                 // line 2
    "30,1,10\n"               // line 3
    "60,nan,10\n"             // line 4: NaN
    "90,3\n"                  // line 5: wrong column count
    "20,3,10\n"               // line 6: MD backwards (previous used station at 30 m)
    "120,181,10\n"            // line 7: inclination outside 0-180
    "150,4,12\n"              // line 8
    "180,5,12\n";             // line 9

TEST(SurveyCommand, NanRowIsAnErrorWithLineNumber) {
  const auto path = write_temp("nan.csv", "md_m,inc_deg,azi_deg\n0,0,0\n30,1,10\n60,nan,10\n");
  const auto r = run(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nan.csv:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--skip-bad-rows"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "nothing is written when the input is rejected";
}

TEST(SurveyCommand, WrongColumnCountIsAnErrorWithLineNumber) {
  const auto path = write_temp("cols.csv", "md_m,inc_deg,azi_deg\n0,0,0\n90,3\n");
  const auto r = run(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cols.csv:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 3 columns, found 2"), std::string::npos) << r.err;
}

TEST(SurveyCommand, MdBackwardsIsAnErrorWithLineNumber) {
  const auto path = write_temp("md.csv", "md_m,inc_deg,azi_deg\n0,0,0\n30,1,10\n20,1,10\n");
  const auto r = run(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("md.csv:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not increase"), std::string::npos) << r.err;
}

TEST(SurveyCommand, InclinationOutOfRangeIsAnErrorWithLineNumber) {
  const auto path = write_temp("inc.csv", "md_m,inc_deg,azi_deg\n0,0,0\n30,181,10\n");
  const auto r = run(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("inc.csv:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside [0, 180]"), std::string::npos) << r.err;
}

TEST(SurveyCommand, SkipBadRowsSkipsAndCountsEveryOne) {
  const auto path = write_temp("bad.csv", kBadFile);
  const auto r = run(path + " --skip-bad-rows");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* line : {"bad.csv:4:", "bad.csv:5:", "bad.csv:6:", "bad.csv:7:"}) {
    EXPECT_NE(r.err.find(line), std::string::npos) << line << " not reported in: " << r.err;
  }
  EXPECT_NE(r.err.find("skipped 4 bad row(s), used 4 station(s)"), std::string::npos) << r.err;
  std::string header;
  const auto rows = parse_csv_body(r.out, &header);
  ASSERT_EQ(rows.size(), 4u);
  const double kept_md[] = {0.0, 30.0, 150.0, 180.0};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(rows[i][0], kept_md[i]);
}

TEST(SurveyCommand, MissingColumnNamesWhatIsThere) {
  const auto path = write_temp("nocol.csv", "md_m,inclination,azi_deg\n0,0,0\n");
  const auto r = run(path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing required column 'inc_deg'"), std::string::npos) << r.err;
}

TEST(SurveyCommand, MissingFileIsBadInput) {
  const auto r = run(::testing::TempDir() + "does-not-exist.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot open file"), std::string::npos) << r.err;
}

TEST(SurveyCommand, HelpExitsZeroAndNamesTheColumns) {
  const auto r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("md_m, inc_deg, azi_deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--skip-bad-rows"), std::string::npos) << r.out;
}

}  // namespace
