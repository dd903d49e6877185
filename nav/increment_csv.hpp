// The delivered-increment CSV: the samples a navigator consumed, one per row, so that a run can
// be replayed offline (`ridanet nav FILE --format increments`) and give the same answer.
//
//   seq,time_ns,interval_ns,gx,gy,gz,ax,ay,az,mx,my,mz,encoder_rad
//
// seq: the sample's sequence number; time_ns / interval_ns: end and length of the interval
// (integers); g*: rad/s, a*: m/s^2, m*: µT in nav/increment_integrator.hpp's convention;
// encoder_rad empty when unknown. Doubles are written with %.17g, which round-trips exactly, so
// a replay is bit-identical to the run that wrote the file. Lines starting with '#' are comments.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "nav/csv_reader.hpp"
#include "nav/online_navigator.hpp"

namespace ridanet::nav {

inline constexpr const char* kIncrementCsvHeader =
    "seq,time_ns,interval_ns,gx,gy,gz,ax,ay,az,mx,my,mz,encoder_rad";

struct IncrementRow {
  std::uint64_t seq = 0;
  OnlineSample sample;
};

void write_increment_csv_header(std::ostream& out);
void write_increment_csv_row(std::ostream& out, std::uint64_t seq, const OnlineSample& s);

// Throws CsvError ("<source>:<line>: <problem>") on a wrong header, a wrong field count, or a
// field that is not a number (an integer for seq / time_ns / interval_ns).
std::vector<IncrementRow> read_increment_csv(std::istream& in, const std::string& source);
std::vector<IncrementRow> read_increment_csv_file(const std::string& path);

}  // namespace ridanet::nav
