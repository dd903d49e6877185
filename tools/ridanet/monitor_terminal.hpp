// The monitor's lines for a terminal: the navigation line and the alert line that `ridanet up`'s
// live view and `ridanet measure` print under the per-hop table. Pure functions of
// MonitorState::state_json(); each line fits 100 columns (longer alert texts are cut, "...").
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace ridanet::cli {

inline constexpr std::size_t kTerminalColumns = 100;

// "nav    R-IDA       roll   12.50±0.05°  pitch   -3.25±0.05°  azimuth   45.00±0.30°  age 0.1 s"
std::string render_nav_line(const nlohmann::json& state);
// "alerts 3 | 14:32:01 station lost: station 2 lost: no report for 1.6 s ..." (the latest one)
std::string render_alert_line(const nlohmann::json& state);
// Both, each ending in a newline.
std::string render_monitor_lines(const nlohmann::json& state);

// Display columns of UTF-8 text (code points; the lines use only narrow characters).
std::size_t display_columns(const std::string& utf8);

}  // namespace ridanet::cli
