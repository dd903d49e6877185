// The navigation lines of the live views (ridanet up, ridanet measure): mode, roll / pitch /
// azimuth with their 1 sigma, the last survey, and the motor's last verdict. Pure functions of
// the latest samples, so they are testable; each line fits 100 columns.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ridanet/types.hpp"

namespace ridanet::cli {

std::string nav_mode_name(NavMode m);
std::string motor_verdict_name(MotorVerdict v);
// "nav      RIDA      roll  0.012 ± 0.020°  pitch ... azimuth  70.41 ± 1.95°  t 61.2 s"
std::string render_nav_line(const std::optional<NavState>& nav);
// "survey   #0 md 0.0 m  inc 0.01 ± 0.02°  azi 70.41 ± 1.95°" (empty without surveys)
std::string render_survey_line(const std::vector<SurveyStation>& surveys);
// "motor    CONSTANT_RATE 281.25°/s  last cmd 6100 accepted  (accepted 1, rejected 0/0/0)"
std::string render_motor_line(const std::optional<MotorStatus>& m);

}  // namespace ridanet::cli
