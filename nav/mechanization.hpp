// Strapdown mechanization in the local-level NED frame with a quaternion attitude.
// Inputs are body-frame increments over one sample interval (angle dtheta = gyro * dt, velocity
// dvel = accel * dt). Follows Titterton & Weston 2nd ed. ch. 3.5 / 11.2 and Savage, "Strapdown
// Inertial Navigation Integration Algorithm Design" (1998), to first order in dt:
//   attitude  q_nb(k) = q(-zeta) * q_nb(k-1) * q(dtheta + coning),  zeta = w_in^n dt
//   velocity  v(k) = v(k-1) + (I - [zeta x]/2) C_nb(k-1) (dvel + dtheta x dvel / 2 + sculling)
//                   + (g^n - (2 w_ie^n + w_en^n) x v) dt
//   position  trapezoidal lat / lon / height from the mean velocity.
// Earth rate, radii and normal gravity come from nav/earth.hpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ridanet::nav {

struct NavState {
  double time_s = 0.0;
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d vel_ned_mps = Eigen::Vector3d::Zero();
  double lat_rad = 0.0;
  double lon_rad = 0.0;
  double height_m = 0.0;
};

struct MechanizationOptions {
  // The free-inertial vertical channel is unstable (height error -> gravity error -> height
  // error, time constant sqrt(R/2g) ~ 9.5 min). A downhole tool at a connection stop, or a lab
  // table, has a known height: holding it breaks that loop. The vertical velocity is still
  // integrated (so a ZUPT can see the vertical accelerometer error), only the height is fixed.
  bool hold_height = false;
  // Also force the vertical velocity to zero: a pure horizontal-channel mechanization, as in
  // the textbook Schuler analysis. Not for use under a filter that estimates vertical errors.
  bool zero_vertical_velocity = false;
  // The inputs are already compensated whole-interval increments (nav/increment_integrator.hpp):
  // dtheta the exact rotation vector of the interval, dvel the velocity increment resolved in the
  // body frame at the interval's start. Then q_nb(k) = q(-zeta) q_nb(k-1) q(dtheta) and
  // dv^n = C_nb(k-1) dvel with no coning, sculling or rotation compensation added (they are in
  // the increments; adding them again would be wrong by dtheta x dvel / 2 at every interval).
  bool compensated_increments = false;
};

// Earth rate in NED at latitude: [W cos L, 0, -W sin L].
Eigen::Vector3d earth_rate_ned_radps(double lat_rad);
// Transport rate (rotation of NED over the ellipsoid) for velocity v at lat / height.
Eigen::Vector3d transport_rate_ned_radps(double lat_rad, double height_m,
                                         const Eigen::Vector3d& vel_ned_mps);
// Normal gravity as a NED vector [0, 0, g].
Eigen::Vector3d gravity_ned_mps2(double lat_rad, double height_m);

class Mechanizer {
 public:
  explicit Mechanizer(const NavState& initial, MechanizationOptions options = {});

  // Advances by one sample: body angle increment (rad), velocity increment (m/s), interval (s).
  void update(const Eigen::Vector3d& dtheta_rad, const Eigen::Vector3d& dvel_mps, double dt_s);

  const NavState& state() const { return state_; }
  NavState& mutable_state() { return state_; }
  // Forget the previous increments (used after a gap: coning/sculling need contiguous samples).
  void reset_history() { have_previous_ = false; }

 private:
  NavState state_;
  MechanizationOptions options_;
  Eigen::Vector3d prev_dtheta_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prev_dvel_ = Eigen::Vector3d::Zero();
  bool have_previous_ = false;
};

}  // namespace ridanet::nav
