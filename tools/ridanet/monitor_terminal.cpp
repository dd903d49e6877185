#include "tools/ridanet/monitor_terminal.hpp"

#include <fmt/format.h>

namespace ridanet::cli {
namespace {

// Cuts to `columns` display columns, ending in "..." when something was cut.
std::string fit(const std::string& s, std::size_t columns) {
  if (display_columns(s) <= columns) return s;
  std::string out;
  std::size_t cols = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if ((c & 0xC0) != 0x80) {  // a code point starts here
      if (cols + 3 >= columns) break;
      ++cols;
    }
    out += s[i];
  }
  return out + "...";
}

}  // namespace

std::size_t display_columns(const std::string& utf8) {
  std::size_t n = 0;
  for (const char ch : utf8) n += (static_cast<unsigned char>(ch) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

std::string render_nav_line(const nlohmann::json& state) {
  const auto& n = state.at("nav");
  if (n.is_null()) return "nav    no surface/nav_state heard yet";
  auto num = [&](const char* k) {
    return n.contains(k) && n[k].is_number() ? n[k].get<double>() : 0.0;
  };
  return fit(fmt::format("nav    {:<11} roll {:7.2f}±{:.2f}°  pitch {:7.2f}±{:.2f}°  azimuth "
                         "{:7.2f}±{:.2f}°  age {:.1f} s",
                         n.value("mode", std::string("?")), num("roll_deg"), num("roll_sigma_deg"),
                         num("pitch_deg"), num("pitch_sigma_deg"), num("azimuth_deg"),
                         num("azimuth_sigma_deg"), num("age_s")),
             kTerminalColumns);
}

std::string render_alert_line(const nlohmann::json& state) {
  const auto& alerts = state.at("alerts");
  if (alerts.empty()) return "alerts none";
  const auto& a = alerts.back();
  std::string kind = a.value("kind", std::string());
  for (auto& c : kind)
    if (c == '_') c = ' ';
  // HH:MM:SS of the ISO time stamp (UTC).
  const std::string time = a.value("time", std::string());
  const std::string hms = time.size() >= 19 ? time.substr(11, 8) : time;
  return fit(fmt::format("alerts {} | {} UTC {}: {}", alerts.size(), hms, kind,
                         a.value("text", std::string())),
             kTerminalColumns);
}

std::string render_monitor_lines(const nlohmann::json& state) {
  return render_nav_line(state) + "\n" + render_alert_line(state) + "\n";
}

}  // namespace ridanet::cli
