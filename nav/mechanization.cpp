#include "nav/mechanization.hpp"

#include <cmath>

#include "nav/attitude.hpp"
#include "nav/earth.hpp"

namespace ridanet::nav {

Eigen::Vector3d earth_rate_ned_radps(double lat_rad) {
  return {earth::kRotationRate_radps * std::cos(lat_rad), 0.0,
          -earth::kRotationRate_radps * std::sin(lat_rad)};
}

Eigen::Vector3d transport_rate_ned_radps(double lat_rad, double height_m,
                                         const Eigen::Vector3d& v) {
  const double rm = earth::meridian_radius_m(lat_rad) + height_m;
  const double rn = earth::transverse_radius_m(lat_rad) + height_m;
  return {v.y() / rn, -v.x() / rm, -v.y() * std::tan(lat_rad) / rn};
}

Eigen::Vector3d gravity_ned_mps2(double lat_rad, double height_m) {
  return {0.0, 0.0, earth::normal_gravity_mps2(lat_rad, height_m)};
}

Mechanizer::Mechanizer(const NavState& initial, MechanizationOptions options)
    : state_(initial), options_(options) {
  state_.q_nb.normalize();
}

void Mechanizer::update(const Eigen::Vector3d& dtheta, const Eigen::Vector3d& dvel, double dt) {
  NavState& s = state_;
  const Eigen::Vector3d w_ie = earth_rate_ned_radps(s.lat_rad);
  const Eigen::Vector3d w_en = transport_rate_ned_radps(s.lat_rad, s.height_m, s.vel_ned_mps);
  const Eigen::Vector3d g = gravity_ned_mps2(s.lat_rad, s.height_m);

  // Velocity rotation compensation to second order in the angle: the series of Savage's
  // (1 - cos a)/a^2 [a x] + (1 - sin a / a)/a^2 [a x]^2 (Savage 1998, eq. 7.2.2.2-11), plus the
  // two-sample coning and sculling corrections (eq. 7.1.1.1-14 / 7.2.2.2.2-23) when the previous
  // sample is contiguous. Without the [a x]^2 / 6 term a tilted capsule spinning at 281 deg/s
  // builds a spurious 0.01 m/s per minute.
  Eigen::Vector3d dtheta_c = dtheta;
  const Eigen::Vector3d dxv = dtheta.cross(dvel);
  Eigen::Vector3d dvel_c = options_.compensated_increments
                               ? Eigen::Vector3d(dvel)
                               : Eigen::Vector3d(dvel + 0.5 * dxv + dtheta.cross(dxv) / 6.0);
  if (have_previous_ && !options_.compensated_increments) {
    dtheta_c += prev_dtheta_.cross(dtheta) / 12.0;
    dvel_c += (prev_dtheta_.cross(dvel) + prev_dvel_.cross(dtheta)) / 12.0;
  }

  const Eigen::Matrix3d c_nb = s.q_nb.toRotationMatrix();
  const Eigen::Vector3d v_old = s.vel_ned_mps;
  // The n frame turns by zeta during the interval: resolve the increment at mid-interval
  // (Savage 1998 eq. 7.2.2.2-9), which cancels the body-rotation term exactly at rest.
  const Eigen::Vector3d zeta = (w_ie + w_en) * dt;
  const Eigen::Vector3d dv_n = c_nb * dvel_c;
  Eigen::Vector3d v_new =
      v_old + dv_n - 0.5 * zeta.cross(dv_n) + (g - (2.0 * w_ie + w_en).cross(v_old)) * dt;

  if (options_.zero_vertical_velocity) v_new.z() = 0.0;
  const Eigen::Vector3d v_mid = 0.5 * (v_old + v_new);
  const double rm = earth::meridian_radius_m(s.lat_rad) + s.height_m;
  const double rn = earth::transverse_radius_m(s.lat_rad) + s.height_m;
  if (!options_.hold_height) s.height_m -= v_mid.z() * dt;
  s.lat_rad += v_mid.x() / rm * dt;
  s.lon_rad += v_mid.y() / (rn * std::cos(s.lat_rad)) * dt;
  s.vel_ned_mps = v_new;

  s.q_nb = quat_from_rotvec(-zeta) * s.q_nb * quat_from_rotvec(dtheta_c);
  s.q_nb.normalize();
  s.time_s += dt;

  prev_dtheta_ = dtheta;
  prev_dvel_ = dvel;
  have_previous_ = true;
}

}  // namespace ridanet::nav
