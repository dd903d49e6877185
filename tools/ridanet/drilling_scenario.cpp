#include "tools/ridanet/drilling_scenario.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

namespace ridanet::cli {

namespace {

std::string where(const std::string& file, const toml::source_region& r) {
  return fmt::format("{}:{}:{}", file, r.begin.line, r.begin.column);
}

}  // namespace

std::optional<DrillingScenario> load_drilling_scenario(const std::string& file) {
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw relay::ScenarioError(
        fmt::format("{}: TOML syntax error: {}", where(file, e.source()), e.description()));
  }
  const toml::node* node = root.get("drilling");
  if (!node) return std::nullopt;
  if (!node->is_table())
    throw relay::ScenarioError(
        fmt::format("{}: drilling: must be a table ([drilling])", where(file, node->source())));
  const toml::table& t = *node->as_table();
  static constexpr std::array<std::string_view, 15> kAllowed = {
      "well",           "start_md_m",
      "stands",         "joints_per_stand",
      "rop_m_per_h",    "time_compression",
      "first_stop_s",   "connection_s",
      "toolface_deg",   "rpm",
      "vibration",      "ramp_s",
      "alignment_s",    "rida_after_s",
      "rida_duration_s"};
  for (const auto& [k, v] : t) {
    if (std::find(kAllowed.begin(), kAllowed.end(), k.str()) != kAllowed.end()) continue;
    std::string list;
    for (auto a : kAllowed) list += (list.empty() ? "" : ", ") + std::string(a);
    throw relay::ScenarioError(
        fmt::format("{}: unknown key 'drilling.{}'; allowed in [drilling]: {}",
                    where(file, k.source()), k.str(), list));
  }
  DrillingScenario d;
  const auto fail = [&](const toml::node& n, std::string_view key, const std::string& what) {
    throw relay::ScenarioError(
        fmt::format("{}: drilling.{}: {}", where(file, n.source()), key, what));
  };
  const auto number = [&](std::string_view key, double& out, double min, bool strict,
                          std::string_view requirement) {
    const toml::node* n = t.get(key);
    if (!n) return;
    if (!n->is_number()) fail(*n, key, fmt::format("must be a number ({})", requirement));
    const double v = n->value<double>().value_or(0.0);
    if (!std::isfinite(v) || (strict ? !(v > min) : !(v >= min)))
      fail(*n, key, fmt::format("{} is invalid: must be {}", v, requirement));
    out = v;
  };
  const auto integer = [&](std::string_view key, int& out, std::string_view requirement) {
    const toml::node* n = t.get(key);
    if (!n) return;
    if (!n->is_integer()) fail(*n, key, fmt::format("must be an integer ({})", requirement));
    const auto v = n->value<std::int64_t>().value_or(0);
    if (v < 1 || v > 10000) fail(*n, key, fmt::format("{} is invalid: must be {}", v, requirement));
    out = static_cast<int>(v);
  };
  if (const toml::node* n = t.get("well")) {
    if (!n->is_string()) fail(*n, "well", "must be a string (a CSV file, relative to this file)");
    std::filesystem::path p(n->value<std::string>().value_or(""));
    if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
    d.well = p.lexically_normal().string();
  }
  if (const toml::node* n = t.get("start_md_m")) {
    double v = 0.0;
    number("start_md_m", v, 0.0, false, ">= 0 m");
    d.start_md_m = v;
    (void)n;
  }
  integer("stands", d.stands, "1 to 10000");
  integer("joints_per_stand", d.joints_per_stand, "1 to 10000");
  number("rop_m_per_h", d.rop_m_per_h, 0.0, true, "> 0 m/h");
  number("time_compression", d.time_compression, 1.0, false, ">= 1");
  number("first_stop_s", d.first_stop_s, 0.0, true, "> 0 s");
  number("connection_s", d.connection_s, 0.0, true, "> 0 s");
  number("toolface_deg", d.toolface_deg, -360.0, false, "a number of degrees");
  number("rpm", d.rpm, 0.0, false, "0 to 300 rev/min");
  if (d.rpm > 300.0)
    fail(*t.get("rpm"), "rpm", fmt::format("{} is invalid: must be 0 to 300 rev/min", d.rpm));
  if (const toml::node* n = t.get("vibration")) {
    const auto v = n->value<std::string>();
    if (!v || (*v != "none" && *v != "mild" && *v != "severe"))
      fail(*n, "vibration", "must be \"none\", \"mild\" or \"severe\"");
    d.vibration = *v;
  }
  number("ramp_s", d.ramp_s, 0.0, false, ">= 0 s");
  number("alignment_s", d.alignment_s, 0.0, true, "> 0 s");
  number("rida_after_s", d.rida_after_s, 0.0, true, "> 0 s");
  number("rida_duration_s", d.rida_duration_s, 0.0, true, "> 0 s");
  return d;
}

}  // namespace ridanet::cli
