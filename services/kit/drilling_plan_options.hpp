// The drilling schedule's command-line options, shared by ridanet-capsule (its truth follows
// the plan) and ridanet-navigator (the surface's depth for each survey comes from the same
// plan, as a rig's depth comes from its pipe tally: the downhole tool measures no depth).
// `ridanet up --scenario drilling.toml --well FILE` passes both the same flags.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "nav/drilling_plan.hpp"

namespace ridanet::kit {

struct DrillingPlanOptions {
  std::string well;  // empty: no plan
  nav::DrillingPlanParams params;
  double toolface_deg = 0.0;
};

void add_drilling_plan_options(CLI::App& app, DrillingPlanOptions& o);

// The plan at the given surface location, or nullptr without --well. Throws nav::CsvError for a
// bad well file, std::invalid_argument naming the field for a bad plan.
std::shared_ptr<const nav::DrillingPlan> make_drilling_plan(const DrillingPlanOptions& o,
                                                            const nav::DrillingMotionParams& string,
                                                            double lat_rad, double lon_rad,
                                                            double height_m);

}  // namespace ridanet::kit
