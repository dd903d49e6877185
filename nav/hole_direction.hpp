// Borehole direction from a body attitude. The tool axis is body z, positive down the hole:
//   C_nb = Rz(hole azimuth) Ry(inclination) Rz(tool face)
// so body z points at `inclination` from vertical toward `azimuth` (clockwise from true north);
// at tool face 0 body x is the high side, and tool face turns right-handed about body z
// (clockwise looking down the hole, the gravity tool-face convention).
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/attitude.hpp"

namespace ridanet::nav {

inline Eigen::Matrix3d dcm_nb_from_inclination_azimuth_toolface(double inclination_rad,
                                                                double azimuth_rad,
                                                                double toolface_rad) {
  return (Eigen::AngleAxisd(azimuth_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(inclination_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(toolface_rad, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

// Inclination of body z from vertical down, [0, pi].
inline double inclination_of_body_z(const Eigen::Matrix3d& dcm_nb) {
  const Eigen::Vector3d z = dcm_nb.col(2);
  return std::atan2(std::hypot(z.x(), z.y()), z.z());
}

// Azimuth of the horizontal projection of body z, [0, 2 pi); 0 when the hole is vertical.
inline double azimuth_of_body_z(const Eigen::Matrix3d& dcm_nb) {
  const Eigen::Vector3d z = dcm_nb.col(2);
  return wrap_two_pi(std::atan2(z.y(), z.x()));
}

}  // namespace ridanet::nav
