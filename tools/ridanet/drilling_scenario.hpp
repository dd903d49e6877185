// The [drilling] table of a scenario file (deploy/scenarios/drilling.toml): which well, how many
// stands, how fast (ROP and the time compression of the drilling phases), how long each
// connection stops, the string's rotation and vibration, and the navigator's stop plan. Loaded
// as strictly as the radio part (relay/scenario.hpp): unknown keys and bad values are errors
// naming file:line:column and the key. The joint length is the scenario's [pipe] joint_length_m.
#pragma once

#include <optional>
#include <string>

#include "relay/scenario.hpp"

namespace ridanet::cli {

struct DrillingScenario {
  std::string well;  // resolved against the scenario file's folder; empty: none given
  std::optional<double> start_md_m;
  int stands = 3;
  int joints_per_stand = 3;
  double rop_m_per_h = 30.0;
  double time_compression = 60.0;
  double first_stop_s = 60.0;
  double connection_s = 60.0;
  double toolface_deg = 0.0;
  double rpm = 60.0;
  std::string vibration = "mild";
  double ramp_s = 5.0;
  double alignment_s = 30.0;
  double rida_after_s = 40.0;
  double rida_duration_s = 60.0;
};

// nullopt when the file has no [drilling] table. Throws relay::ScenarioError.
std::optional<DrillingScenario> load_drilling_scenario(const std::string& scenario_file);

}  // namespace ridanet::cli
