#include "tools/ridanet/nav_view.hpp"

#include <fmt/format.h>

#include "tools/ridanet/monitor_state.hpp"

namespace ridanet::cli {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

std::string render_survey_line(const std::vector<SurveyStation>& surveys) {
  if (surveys.empty()) return {};
  const auto& s = surveys.back();
  return fmt::format(
      "survey   #{} md {:.1f} m  inc {:.3f} ± {:.3f}°  azi {:.2f} ± {:.2f}°  ({} so far)",
      s.station_index, s.md_m, s.inc_rad / kDeg, s.sigma_inc_rad / kDeg, s.azi_rad / kDeg,
      s.sigma_azi_rad / kDeg, surveys.size());
}

std::string render_motor_line(const std::optional<MotorStatus>& m) {
  if (!m) return "motor    no status yet";
  const char* mode = motor_mode_name(m->mode);
  return fmt::format(
      "motor    {:<13} {:7.2f}°/s  last command {} {}  (accepted {}, rejected auth {} replay {} "
      "range {})",
      mode, m->rate_radps / kDeg, m->last_command_id, motor_verdict_name(m->last_verdict),
      m->accepted, m->rejected_auth, m->rejected_replay, m->rejected_range);
}

}  // namespace ridanet::cli
