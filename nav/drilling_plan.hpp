// Drilling a well path, as a function of model time: where the capsule is (measured depth,
// position, velocity and acceleration along the path), how it is oriented, and whether the
// string is drilling or standing at a connection. The capsule's truth and the surface's depth
// both come from this one schedule (the rig knows the bit depth from its pipe tally and block
// height; the downhole tool does not measure depth, so md is never sent up the radio).
//
// Timeline (model seconds from the run's start):
//   [0, first_stop_s)                  stop at start_md (the tie-in survey)
//   stand k = 1..K:
//     drilling   drill_s = stand length / ROP / time_compression, md from md_{k-1} to md_k
//     connection connection_s, pumps off, md_k (survey k)
// A real stand takes about an hour (27.4 m at 30 m/h); `time_compression` divides only the
// drilling phases, connection stops are real time. Compression makes the capsule move and turn
// faster in model time (velocity L / drill_s, peak acceleration 2 pi L / drill_s^2): the truth
// carries exactly that motion, so the sensor reads what a tool moving that fast would read.
//
// Depth along a stand follows md(u) = md_{k-1} + L (u - sin(2 pi u) / (2 pi)), u = t / drill_s,
// so velocity and acceleration are zero at both ends (no step in the specific force). The string
// turns at `rpm` with `vibration` (nav/drilling_motion.hpp) over each drilling window; its angle
// accumulates stand after stand, so the tool face keeps the angle the string left it at.
//
// Attitude: body z along the hole. The frame is carried along the path by parallel transport
// (on a minimum-curvature arc: a rotation about the arc's binormal by the dogleg angle so far),
// starting at start_md with tool face `toolface_rad`; the string's angle turns it about body z.
// A real string does not twist with the azimuth of a near-vertical hole, which the
// Rz(azimuth) Ry(inclination) Rz(tool face) form would make it do; the hole direction is the
// same either way.
//
// Earth: latitude, longitude and height follow the path from the given surface location at
// start_md (north / east over the radii of curvature, height down by the TVD drilled), so gravity
// and Earth rate are those at the capsule. truth() adds transport rate and Coriolis, as the
// navigator's mechanization (nav/mechanization.hpp) assumes.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nav/drilling_motion.hpp"
#include "nav/rida_table.hpp"
#include "nav/well_path.hpp"

namespace ridanet::nav {

struct DrillingPlanParams {
  double start_md_m = std::numeric_limits<double>::quiet_NaN();  // NaN: the path's first station
  int stands = 3;
  int joints_per_stand = 3;
  double joint_length_m = 9.14;    // API range 2 drill pipe, ~30 ft
  double rop_m_per_h = 30.0;       // rate of penetration, real time
  double time_compression = 60.0;  // drilling phases only
  double first_stop_s = 60.0;      // before the first stand: alignment and the tie-in survey
  double connection_s = 60.0;      // each connection stop, real time
  double toolface_rad = 0.0;       // at start_md
  DrillingMotionParams string;     // rpm, ramp and vibration; its window is set per stand
  double lat_rad = 0.0, lon_rad = 0.0, height_m = 0.0;  // the location at start_md
};

enum class DrillingPhase { kStop, kDrilling };

struct DrillingPoint {
  DrillingPhase phase = DrillingPhase::kStop;
  int stand = 0;  // 0: the first stop; k: drilling stand k, or the connection after it
  double md_m = 0.0;
  double md_rate_mps = 0.0;
  double md_accel_mps2 = 0.0;
};

// The capsule's full kinematic state at one instant (NED; no motor spin).
struct DrillingKinematics {
  DrillingPoint point;
  SurveyPoint path;                                        // position and direction at md
  Eigen::Matrix3d dcm_base = Eigen::Matrix3d::Identity();  // transported frame, string angle 0
  Eigen::Vector3d base_rate_n = Eigen::Vector3d::Zero();   // angular velocity of that frame, n
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_ned_mps2 = Eigen::Vector3d::Zero();
  double lat_rad = 0.0, lon_rad = 0.0, height_m = 0.0;
  DrillingState string;  // accumulated over the stands
};

class DrillingPlan {
 public:
  // Throws std::invalid_argument naming the field (stands < 1, a non-positive length, rate,
  // compression or stop, a start md or a TD outside the path, a drilling window too short for
  // the string's ramps).
  DrillingPlan(WellPath path, const DrillingPlanParams& params);

  const WellPath& path() const { return path_; }
  const DrillingPlanParams& params() const { return p_; }
  double stand_length_m() const { return p_.joints_per_stand * p_.joint_length_m; }
  double start_md_m() const { return md_.front(); }
  double td_md_m() const { return md_.back(); }
  // md after stand k (0: start_md).
  double md_after_stand(int k) const { return md_.at(static_cast<std::size_t>(k)); }
  // Model duration of one drilling phase and of the whole plan (ends after the last connection).
  double drill_s() const { return drill_s_; }
  double duration_s() const;
  // Start of stand k's drilling (k >= 1) and of the connection after it.
  double drill_start_s(int k) const;
  double connection_start_s(int k) const { return drill_start_s(k) + drill_s_; }

  DrillingPoint point_at(double time_s) const;
  double md_at(double time_s) const { return point_at(time_s).md_m; }
  DrillingKinematics kinematics_at(double time_s) const;
  // The capsule's truth with the motor's spin on top of the string's (nav/capsule_sensor's
  // TableTruth: attitude, w_ib^b, f_ib^b including the string's translational vibration).
  TableTruth truth(double time_s, double motor_angle_rad, double motor_rate_radps,
                   double motor_accel_radps2) const;
  // The transported frame at md (string angle 0).
  Eigen::Matrix3d dcm_base_at_md(double md_m) const;

 private:
  struct Arc {
    double md0 = 0.0, md1 = 0.0;
    Eigen::Vector3d axis_n = Eigen::Vector3d::UnitZ();  // unit binormal (any if straight)
    double curvature_radpm = 0.0;                       // dogleg / course length
    Eigen::Matrix3d dcm_at_md0 = Eigen::Matrix3d::Identity();
  };
  const Arc& arc_at(double md_m) const;

  WellPath path_;
  DrillingPlanParams p_;
  std::vector<double> md_;  // start, after stand 1..K
  double drill_s_ = 0.0;
  std::vector<Arc> arcs_;  // from start_md to the path's end
  std::vector<DrillingMotion> windows_;
  std::vector<double> window_angle_rad_;  // string angle at the end of each window
  SurveyPoint start_;
};

}  // namespace ridanet::nav
