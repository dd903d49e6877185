// The whole-system blocks of a run's summary (ridanet up --source capsule): `nav` (what the
// navigator published, scored against the capsule's truth at the same sample time), `motor`
// (the controller's verdicts), `capsule` (its SD-card log) and `verify` (the surface's delivered
// samples against that log, bit for bit).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tools/ridanet/run_watch.hpp"

namespace ridanet::cli {

void add_capsule_blocks(nlohmann::json& summary, const RunWatch& watch,
                        const std::filesystem::path& run_dir);

// a - b wrapped to (-180, 180] degrees.
double angle_difference_deg(double a_rad, double b_rad);

}  // namespace ridanet::cli
