#include "services/kit/drilling_plan_options.hpp"

namespace ridanet::kit {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

void add_drilling_plan_options(CLI::App& app, DrillingPlanOptions& o) {
  auto& p = o.params;
  app.add_option("--well", o.well,
                 "Drill this well path (CSV md_m, inc_deg, azi_deg; nav/well_path.hpp) on the "
                 "schedule below (nav/drilling_plan.hpp)");
  app.add_option("--start-md", p.start_md_m, "Drilling: start md (default: the first station)");
  app.add_option("--stands", p.stands, "Drilling: stands to drill")->capture_default_str();
  app.add_option("--joints-per-stand", p.joints_per_stand, "Drilling: joints per stand")
      ->capture_default_str();
  app.add_option("--joint-length-m", p.joint_length_m, "Drilling: joint length")
      ->capture_default_str();
  app.add_option("--rop-m-per-h", p.rop_m_per_h, "Drilling: rate of penetration (real time)")
      ->capture_default_str();
  app.add_option("--time-compression", p.time_compression,
                 "Drilling: model time of a drilling phase = real time / this")
      ->capture_default_str();
  app.add_option("--first-stop-s", p.first_stop_s, "Drilling: stop before the first stand")
      ->capture_default_str();
  app.add_option("--connection-s", p.connection_s, "Drilling: each connection stop")
      ->capture_default_str();
  app.add_option("--well-toolface-deg", o.toolface_deg, "Drilling: tool face at the start md")
      ->capture_default_str();
}

std::shared_ptr<const nav::DrillingPlan> make_drilling_plan(const DrillingPlanOptions& o,
                                                            const nav::DrillingMotionParams& string,
                                                            double lat_rad, double lon_rad,
                                                            double height_m) {
  if (o.well.empty()) return nullptr;
  auto p = o.params;
  p.string = string;
  p.toolface_rad = o.toolface_deg * kDeg;
  p.lat_rad = lat_rad;
  p.lon_rad = lon_rad;
  p.height_m = height_m;
  return std::make_shared<const nav::DrillingPlan>(nav::read_well_path(o.well), p);
}

}  // namespace ridanet::kit
