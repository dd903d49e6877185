// The summary's `drilling` block of a drilled well (ridanet up --well): the navigator's survey
// stations (RUN_DIR/navigator.json, md from the shared plan, positions by minimum curvature from
// the tie-on) against the plan's truth at the same md, and trajectory.csv / trajectory.svg in the
// run folder (nav/trajectory_report.hpp).
//
// Keys: stands, stations_joined, surveys [{md_m, inc_deg, azi_deg, inc_sigma_deg,
// azi_sigma_deg, tvd_m, north_m, east_m, ...}], truth [same keys, same md],
// position_error_at_td_m, max_inc_error_deg, max_azi_error_deg. Azimuth errors of stations
// whose true inclination is under kAzimuthDefinedInclination_deg are left out of the maximum
// (a near-vertical hole's azimuth is ill-defined: its error grows as 1 / sin(inclination)).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "nav/drilling_plan.hpp"

namespace ridanet::cli {

inline constexpr double kAzimuthDefinedInclination_deg = 5.0;

// `joins`: the relays started during the run (up_command.cpp); `stations_joined`: how many of
// them reported hearing their neighbours.
nlohmann::json drilling_summary(const nav::DrillingPlan& plan, double spacing_m,
                                const std::filesystem::path& run_dir, const nlohmann::json& joins,
                                int stations_joined);

}  // namespace ridanet::cli
