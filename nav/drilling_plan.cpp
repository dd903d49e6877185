#include "nav/drilling_plan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "nav/earth.hpp"
#include "nav/hole_direction.hpp"
#include "nav/mechanization.hpp"

namespace ridanet::nav {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kSecondsPerHour = 3600.0;
// Below this dogleg an arc is a straight line (its binormal is undefined).
constexpr double kStraightDogleg_rad = 1e-12;

Eigen::Vector3d tangent(const SurveyStation& s) {
  return {std::sin(s.inc_rad) * std::cos(s.azi_rad), std::sin(s.inc_rad) * std::sin(s.azi_rad),
          std::cos(s.inc_rad)};
}

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument(fmt::format("drilling plan: {}: {}", field, what));
}

}  // namespace

DrillingPlan::DrillingPlan(WellPath path, const DrillingPlanParams& params)
    : path_(std::move(path)), p_(params) {
  if (path_.stations.size() < 2) bad("well", path_.source + ": needs at least two stations");
  if (p_.stands < 1) bad("stands", fmt::format("{} must be at least 1", p_.stands));
  if (p_.joints_per_stand < 1)
    bad("joints_per_stand", fmt::format("{} must be at least 1", p_.joints_per_stand));
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(p_.joint_length_m)) bad("joint_length_m", "must be > 0 m");
  if (!positive(p_.rop_m_per_h)) bad("rop_m_per_h", "must be > 0 m/h");
  if (!positive(p_.time_compression) || p_.time_compression < 1.0)
    bad("time_compression", fmt::format("{} must be >= 1", p_.time_compression));
  if (!positive(p_.first_stop_s)) bad("first_stop_s", "must be > 0 s");
  if (!positive(p_.connection_s)) bad("connection_s", "must be > 0 s");
  const double start = std::isnan(p_.start_md_m) ? path_.first_md_m() : p_.start_md_m;
  if (start < path_.first_md_m() || start >= path_.last_md_m())
    bad("start_md_m", fmt::format("{} m is outside the path {} ({} to {} m)", start, path_.source,
                                  path_.first_md_m(), path_.last_md_m()));
  md_.push_back(start);
  for (int k = 1; k <= p_.stands; ++k) md_.push_back(start + k * stand_length_m());
  if (md_.back() > path_.last_md_m())
    bad("stands", fmt::format("{} stands of {:.2f} m from md {} m reach md {:.2f} m, past the end "
                              "of {} (md {} m); drill fewer stands or start shallower",
                              p_.stands, stand_length_m(), start, md_.back(), path_.source,
                              path_.last_md_m()));
  drill_s_ = stand_length_m() / p_.rop_m_per_h * kSecondsPerHour / p_.time_compression;

  // Arcs from start_md to the end of the path, each frame carried from the one before.
  start_ = path_.at_md(start);
  Eigen::Matrix3d frame = dcm_nb_from_inclination_azimuth_toolface(
      start_.station.inc_rad, start_.station.azi_rad, p_.toolface_rad);
  for (std::size_t i = 0; i + 1 < path_.stations.size(); ++i) {
    const auto& a = path_.stations[i].station;
    const auto& b = path_.stations[i + 1].station;
    if (b.md_m <= start) continue;
    Arc arc;
    arc.md0 = std::max(a.md_m, start);
    arc.md1 = b.md_m;
    const double beta = dogleg_rad(a, b);
    if (beta > kStraightDogleg_rad) {
      arc.axis_n = tangent(a).cross(tangent(b)).normalized();
      arc.curvature_radpm = beta / (b.md_m - a.md_m);
    }
    arc.dcm_at_md0 = frame;
    frame = Eigen::AngleAxisd(arc.curvature_radpm * (arc.md1 - arc.md0), arc.axis_n)
                .toRotationMatrix() *
            frame;
    arcs_.push_back(arc);
  }

  // One string window per stand; its angle carries over to the next.
  double angle = 0.0;
  for (int k = 1; k <= p_.stands; ++k) {
    DrillingMotionParams w = p_.string;
    w.start_s = drill_start_s(k);
    w.stop_s = w.start_s + drill_s_;
    try {
      windows_.emplace_back(w);
    } catch (const std::invalid_argument& e) {
      bad("string",
          fmt::format("stand {} drills {:.3f} s of model time: {}", k, drill_s_, e.what()));
    }
    angle += windows_.back().at(w.stop_s).angle_rad;
    window_angle_rad_.push_back(angle);
  }
}

double DrillingPlan::duration_s() const {
  return p_.first_stop_s + p_.stands * (drill_s_ + p_.connection_s);
}

double DrillingPlan::drill_start_s(int k) const {
  return p_.first_stop_s + (k - 1) * (drill_s_ + p_.connection_s);
}

DrillingPoint DrillingPlan::point_at(double t) const {
  DrillingPoint pt;
  pt.md_m = md_.front();
  if (t < p_.first_stop_s) return pt;
  const double period = drill_s_ + p_.connection_s;
  int k = static_cast<int>(std::floor((t - p_.first_stop_s) / period)) + 1;
  k = std::min(k, p_.stands);
  pt.stand = k;
  const double u = (t - drill_start_s(k)) / drill_s_;
  const double length = stand_length_m();
  if (u >= 1.0) {
    pt.md_m = md_[static_cast<std::size_t>(k)];
    return pt;
  }
  pt.phase = DrillingPhase::kDrilling;
  const double w = kTwoPi * u;
  pt.md_m = md_[static_cast<std::size_t>(k - 1)] + length * (u - std::sin(w) / kTwoPi);
  pt.md_rate_mps = length / drill_s_ * (1.0 - std::cos(w));
  pt.md_accel_mps2 = length / (drill_s_ * drill_s_) * kTwoPi * std::sin(w);
  return pt;
}

const DrillingPlan::Arc& DrillingPlan::arc_at(double md_m) const {
  auto it = std::upper_bound(arcs_.begin(), arcs_.end(), md_m,
                             [](double md, const Arc& a) { return md < a.md1; });
  if (it == arcs_.end()) return arcs_.back();
  return *it;
}

Eigen::Matrix3d DrillingPlan::dcm_base_at_md(double md_m) const {
  const Arc& a = arc_at(md_m);
  return Eigen::AngleAxisd(a.curvature_radpm * (md_m - a.md0), a.axis_n).toRotationMatrix() *
         a.dcm_at_md0;
}

DrillingKinematics DrillingPlan::kinematics_at(double t) const {
  DrillingKinematics k;
  k.point = point_at(t);
  const double md = k.point.md_m;
  k.path = path_.at_md(md);
  const Arc& arc = arc_at(md);
  k.dcm_base =
      Eigen::AngleAxisd(arc.curvature_radpm * (md - arc.md0), arc.axis_n).toRotationMatrix() *
      arc.dcm_at_md0;
  const Eigen::Vector3d t_n = k.dcm_base.col(2);  // the hole's tangent
  const double v = k.point.md_rate_mps;
  k.base_rate_n = arc.axis_n * (arc.curvature_radpm * v);
  k.vel_ned_mps = t_n * v;
  // d/dt (t v) = t md'' + (dt/ds) v^2, dt/ds = kappa (binormal x t) on the arc.
  k.accel_ned_mps2 =
      t_n * k.point.md_accel_mps2 + arc.curvature_radpm * arc.axis_n.cross(t_n) * (v * v);
  const double lat0 = p_.lat_rad;
  k.lat_rad =
      lat0 + (k.path.north_m - start_.north_m) / (earth::meridian_radius_m(lat0) + p_.height_m);
  k.lon_rad = p_.lon_rad + (k.path.east_m - start_.east_m) /
                               ((earth::transverse_radius_m(lat0) + p_.height_m) * std::cos(lat0));
  k.height_m = p_.height_m - (k.path.tvd_m - start_.tvd_m);
  // The string: the last window begun, on top of the angle the earlier ones left.
  for (std::size_t i = windows_.size(); i-- > 0;) {
    if (t < windows_[i].params().start_s) continue;
    k.string = windows_[i].at(t);
    if (i > 0) k.string.angle_rad += window_angle_rad_[i - 1];
    break;
  }
  return k;
}

TableTruth DrillingPlan::truth(double t, double motor_angle_rad, double motor_rate_radps,
                               double motor_accel_radps2) const {
  const DrillingKinematics k = kinematics_at(t);
  TableTruth out;
  out.time_s = t;
  out.angle_rad = motor_angle_rad + k.string.angle_rad;
  out.rate_radps = motor_rate_radps + k.string.rate_radps;
  out.accel_radps2 = motor_accel_radps2 + k.string.accel_radps2;
  out.dcm_nb =
      k.dcm_base * Eigen::AngleAxisd(out.angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.q_nb = Eigen::Quaterniond(out.dcm_nb).normalized();
  const Eigen::Matrix3d c_bn = out.dcm_nb.transpose();
  const Eigen::Vector3d w_ie = earth_rate_ned_radps(k.lat_rad);
  const Eigen::Vector3d w_en = transport_rate_ned_radps(k.lat_rad, k.height_m, k.vel_ned_mps);
  out.gyro_radps = c_bn * (w_ie + w_en + k.base_rate_n) + out.rate_radps * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d f_n = k.accel_ned_mps2 + (2.0 * w_ie + w_en).cross(k.vel_ned_mps) -
                              gravity_ned_mps2(k.lat_rad, k.height_m);
  out.accel_mps2 = c_bn * (f_n + k.dcm_base * k.string.accel_base_mps2);
  return out;
}

}  // namespace ridanet::nav
