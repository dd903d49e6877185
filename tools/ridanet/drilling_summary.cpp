#include "tools/ridanet/drilling_summary.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "nav/trajectory_report.hpp"
#include "tools/ridanet/growing_string.hpp"
#include "tools/ridanet/run_summary.hpp"

namespace ridanet::cli {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

nlohmann::json station_json(double md, double inc, double azi, double inc_sigma, double azi_sigma,
                            double tvd, double north, double east) {
  return {{"md_m", md},
          {"inc_deg", inc / kDeg},
          {"azi_deg", azi / kDeg},
          {"inc_sigma_deg", inc_sigma / kDeg},
          {"azi_sigma_deg", azi_sigma / kDeg},
          {"tvd_m", tvd},
          {"north_m", north},
          {"east_m", east}};
}
}  // namespace

nlohmann::json drilling_summary(const nav::DrillingPlan& plan, double spacing_m,
                                const std::filesystem::path& dir, const nlohmann::json& joins,
                                int stations_joined) {
  const auto start = string_at_depth(plan.start_md_m(), spacing_m);
  const auto td = string_at_depth(plan.td_md_m(), spacing_m);
  nlohmann::json j = {{"well", plan.path().source},
                      {"stands", plan.params().stands},
                      {"start_md_m", plan.start_md_m()},
                      {"td_md_m", plan.td_md_m()},
                      {"drill_s", plan.drill_s()},
                      {"time_compression", plan.params().time_compression},
                      {"connection_s", plan.params().connection_s},
                      {"relays_at_start", start.relays},
                      {"relays_at_td", td.relays},
                      {"stations_joined", stations_joined},
                      {"joins", joins},
                      {"surveys", nlohmann::json::array()},
                      {"truth", nlohmann::json::array()},
                      {"position_error_at_td_m", nullptr},
                      {"max_inc_error_deg", nullptr},
                      {"max_azi_error_deg", nullptr}};
  nlohmann::json nav;
  if (std::ifstream f(dir / "navigator.json"); f) {
    try {
      nav = nlohmann::json::parse(f);
    } catch (const std::exception&) {
    }
  }
  if (!nav.is_object() || !nav.contains("survey_stations")) {
    j["error"] = "navigator.json has no survey_stations";
    return j;
  }
  std::vector<nav::SurveyedStation> surveyed;
  std::vector<nav::SurveyPoint> truth;
  double max_inc = 0.0, max_azi = 0.0;
  bool any_azi = false;
  for (const auto& s : nav["survey_stations"]) {
    nav::SurveyedStation st;
    st.md_m = s.at("md_m").get<double>();
    // One survey per depth: a stop split in two gives two; the later one stands, as in the
    // navigator's own minimum-curvature chain.
    if (!surveyed.empty() && !(st.md_m > surveyed.back().md_m)) {
      surveyed.pop_back();
      truth.pop_back();
      j["surveys"].erase(j["surveys"].size() - 1);
      j["truth"].erase(j["truth"].size() - 1);
    }
    st.inc_rad = s.at("inc_rad").get<double>();
    st.azi_rad = s.at("azi_rad").get<double>();
    st.inc_sigma_rad = s.at("sigma_inc_rad").get<double>();
    st.azi_sigma_rad = s.at("sigma_azi_rad").get<double>();
    st.tvd_m = s.at("tvd_m").get<double>();
    st.north_m = s.at("north_m").get<double>();
    st.east_m = s.at("east_m").get<double>();
    const auto t = plan.path().at_md(st.md_m);
    auto sj = station_json(st.md_m, st.inc_rad, st.azi_rad, st.inc_sigma_rad, st.azi_sigma_rad,
                           st.tvd_m, st.north_m, st.east_m);
    const double inc_err = (st.inc_rad - t.station.inc_rad) / kDeg;
    const double azi_err = angle_difference_deg(st.azi_rad, t.station.azi_rad);
    sj["inc_error_deg"] = inc_err;
    sj["azi_error_deg"] = azi_err;
    sj["rotated"] = s.value("rotated", false);
    j["surveys"].push_back(sj);
    j["truth"].push_back(station_json(st.md_m, t.station.inc_rad, t.station.azi_rad, 0.0, 0.0,
                                      t.tvd_m, t.north_m, t.east_m));
    surveyed.push_back(st);
    truth.push_back(t);
  }
  if (surveyed.empty()) return j;
  for (std::size_t k = 0; k < surveyed.size(); ++k) {
    max_inc = std::max(max_inc, std::abs(j["surveys"][k]["inc_error_deg"].get<double>()));
    if (truth[k].station.inc_rad >= kAzimuthDefinedInclination_deg * kDeg) {
      max_azi = std::max(max_azi, std::abs(j["surveys"][k]["azi_error_deg"].get<double>()));
      any_azi = true;
    }
  }
  const auto& a = surveyed.back();
  const auto& b = truth.back();
  j["position_error_at_td_m"] = std::sqrt((a.tvd_m - b.tvd_m) * (a.tvd_m - b.tvd_m) +
                                          (a.north_m - b.north_m) * (a.north_m - b.north_m) +
                                          (a.east_m - b.east_m) * (a.east_m - b.east_m));
  j["last_survey_md_m"] = a.md_m;
  j["max_inc_error_deg"] = max_inc;
  j["max_azi_error_deg"] = any_azi ? nlohmann::json(max_azi) : nlohmann::json(nullptr);
  try {
    nav::TrajectoryPlotOptions po;
    po.title =
        fmt::format("ridanet drilled {} stands of {}", plan.params().stands, plan.path().source);
    nav::write_trajectory_files(dir, nav::trajectory_rows(surveyed, truth), po);
    j["trajectory_csv"] = (dir / "trajectory.csv").string();
    j["trajectory_svg"] = (dir / "trajectory.svg").string();
  } catch (const std::exception& e) {
    j["error"] = e.what();
  }
  return j;
}

}  // namespace ridanet::cli
