#include "tools/ridanet/run_summary.hpp"

#include <cmath>
#include <fstream>

#include "tools/ridanet/verify_run.hpp"

namespace ridanet::cli {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

nlohmann::json file_json(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) return nullptr;
  try {
    return nlohmann::json::parse(f);
  } catch (const std::exception&) {
    return nullptr;
  }
}
}  // namespace

double angle_difference_deg(double a_rad, double b_rad) {
  double d = std::remainder(a_rad - b_rad, 2.0 * kPi);
  if (d <= -kPi) d += 2.0 * kPi;
  return d / kDeg;
}

void add_capsule_blocks(nlohmann::json& j, const RunWatch& watch,
                        const std::filesystem::path& dir) {
  const auto navigator = file_json(dir / "navigator.json");
  nlohmann::json nav = {{"nav_state_samples", watch.nav_samples()},
                        {"deadline_missed", watch.nav_deadline_missed()},
                        {"stops", navigator.is_object() ? navigator.value("stops", 0) : 0},
                        {"surveys", watch.surveys().size()},
                        {"final_azimuth_deg", nullptr},
                        {"final_azimuth_sigma_deg", nullptr},
                        {"final_azimuth_error_deg", nullptr}};
  if (navigator.is_object()) nav["navigator"] = navigator;
  if (auto v = watch.nav.samples(); !v.empty()) {
    const auto& n = v.front();
    nav["final_time_s"] = static_cast<double>(n.time_ns) * 1e-9;
    nav["final_mode"] = static_cast<int>(n.mode);
    nav["final_azimuth_deg"] = n.azimuth_rad / kDeg;
    nav["final_azimuth_sigma_deg"] = n.sigma_azimuth_rad / kDeg;
    nav["final_roll_deg"] = n.roll_rad / kDeg;
    nav["final_pitch_deg"] = n.pitch_rad / kDeg;
    // Scored against the truth of the very sample the state describes.
    if (auto t = watch.truth_at(n.time_ns)) {
      nav["final_azimuth_error_deg"] = angle_difference_deg(n.azimuth_rad, t->azimuth_rad);
      nav["final_roll_error_deg"] = angle_difference_deg(n.roll_rad, t->roll_rad);
      nav["final_pitch_error_deg"] = angle_difference_deg(n.pitch_rad, t->pitch_rad);
    }
  }
  j["nav"] = nav;
  nlohmann::json motor = {{"accepted", 0},
                          {"rejected_auth", 0},
                          {"rejected_replay", 0},
                          {"rejected_range", 0},
                          {"status_seen", false}};
  if (auto v = watch.motor.samples(); !v.empty()) {
    const auto& m = v.front();
    motor = {{"accepted", m.accepted},
             {"rejected_auth", m.rejected_auth},
             {"rejected_replay", m.rejected_replay},
             {"rejected_range", m.rejected_range},
             {"last_command_id", m.last_command_id},
             {"status_seen", true}};
  }
  motor["relayed_to_surface"] = !watch.motor_at_surface.samples().empty();
  j["motor"] = motor;
  const auto v = verify_run(dir);
  j["capsule"] = {{"samples_logged", v.capsule_samples},
                  {"raw_samples_logged", v.raw_samples},
                  {"backfilled", v.backfilled}};
  j["verify"] = verify_json(v);
}

}  // namespace ridanet::cli
