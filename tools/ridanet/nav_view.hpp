// The survey and motor lines of the live views (the navigation and alert lines are the
// monitor's: monitor_terminal.hpp). Pure functions of the latest samples; each fits 100
// columns.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ridanet/types.hpp"

namespace ridanet::cli {

// "survey   #0 md 0.0 m  inc 0.01 ± 0.02°  azi 70.41 ± 1.95°" (empty without surveys)
std::string render_survey_line(const std::vector<SurveyStation>& surveys);
// "motor    CONSTANT_RATE 281.25°/s  last cmd 6100 accepted  (accepted 1, rejected 0/0/0)"
std::string render_motor_line(const std::optional<MotorStatus>& m);

}  // namespace ridanet::cli
