#include "nav/increment_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string_view>

#include <fmt/format.h>

namespace ridanet::nav {

namespace {

constexpr std::size_t kColumns = 13;
constexpr const char* kColumnNames[kColumns] = {"seq", "time_ns", "interval_ns", "gx", "gy",
                                                "gz",  "ax",      "ay",          "az", "mx",
                                                "my",  "mz",      "encoder_rad"};

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void write_increment_csv_header(std::ostream& out) {
  out << kIncrementCsvHeader << '\n';
}

void write_increment_csv_row(std::ostream& out, std::uint64_t seq, const OnlineSample& s) {
  std::string line = fmt::format("{},{},{}", seq, s.time_ns, s.interval_ns);
  for (const Eigen::Vector3d* v : {&s.gyro_radps, &s.accel_mps2, &s.mag_ut}) {
    for (int k = 0; k < 3; ++k) line += ',' + g17((*v)(k));
  }
  line += ',';
  if (s.encoder_rad) line += g17(*s.encoder_rad);
  out << line << '\n';
}

std::vector<IncrementRow> read_increment_csv(std::istream& in, const std::string& source) {
  std::vector<IncrementRow> rows;
  std::string line;
  std::size_t line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!have_header) {
      if (line != kIncrementCsvHeader) {
        throw CsvError(
            source, line_no,
            fmt::format("header '{}' is not the increment header '{}'", line, kIncrementCsvHeader));
      }
      have_header = true;
      continue;
    }
    std::vector<std::string_view> f;
    std::string_view rest(line);
    for (;;) {
      const auto comma = rest.find(',');
      f.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (f.size() != kColumns) {
      throw CsvError(source, line_no,
                     fmt::format("{} fields, the header has {}", f.size(), kColumns));
    }
    auto integer = [&](std::size_t i) {
      std::uint64_t v = 0;
      const auto r = std::from_chars(f[i].data(), f[i].data() + f[i].size(), v);
      if (r.ec != std::errc() || r.ptr != f[i].data() + f[i].size()) {
        throw CsvError(source, line_no,
                       fmt::format("{} '{}' is not a non-negative integer", kColumnNames[i], f[i]));
      }
      return v;
    };
    auto number = [&](std::size_t i) {
      double v = 0.0;
      const auto r = std::from_chars(f[i].data(), f[i].data() + f[i].size(), v);
      if (r.ec != std::errc() || r.ptr != f[i].data() + f[i].size() || !std::isfinite(v)) {
        throw CsvError(source, line_no,
                       fmt::format("{} '{}' is not a finite number", kColumnNames[i], f[i]));
      }
      return v;
    };
    IncrementRow row;
    row.seq = integer(0);
    row.sample.time_ns = integer(1);
    row.sample.interval_ns = integer(2);
    for (int k = 0; k < 3; ++k) {
      row.sample.gyro_radps(k) = number(3 + static_cast<std::size_t>(k));
      row.sample.accel_mps2(k) = number(6 + static_cast<std::size_t>(k));
      row.sample.mag_ut(k) = number(9 + static_cast<std::size_t>(k));
    }
    if (!f[12].empty()) row.sample.encoder_rad = number(12);
    rows.push_back(row);
  }
  if (!have_header) {
    throw CsvError(source, 0, fmt::format("no header line '{}'", kIncrementCsvHeader));
  }
  return rows;
}

std::vector<IncrementRow> read_increment_csv_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(path, 0, "cannot open the file; check the path");
  return read_increment_csv(in, path);
}

}  // namespace ridanet::nav
