#include "nav/magnetometer_model.hpp"

#include <cmath>
#include <stdexcept>

#include "nav/earth.hpp"
#include "nav/imu_error_model.hpp"

namespace ridanet::nav {

namespace {
constexpr double kNanoteslaPerMicrotesla = 1e3;
constexpr std::uint64_t kMagStream = 3;  // derive_seed stream (1, 2: gyro, accel)
}  // namespace

Eigen::Vector3d dipole_field_geocentric_ut(double radius_m, double geocentric_latitude_rad,
                                           double longitude_rad, const DipoleCoefficients& c) {
  // Degree-1 potential V = a (a/r)^2 [g10 cos t + (g11 cos p + h11 sin p) sin t], t colatitude,
  // p longitude; B = -grad V; N = -B_theta, E = B_phi, D = -B_r.
  const double k = std::pow(earth::kSemiMajorAxis_m / radius_m, 3.0);
  const double theta = 0.5 * 3.14159265358979323846 - geocentric_latitude_rad;
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double cp = std::cos(longitude_rad);
  const double sp = std::sin(longitude_rad);
  const double b_r = 2.0 * k * (c.g10_nt * ct + (c.g11_nt * cp + c.h11_nt * sp) * st);
  const double b_theta = k * (c.g10_nt * st - (c.g11_nt * cp + c.h11_nt * sp) * ct);
  const double b_phi = k * (c.g11_nt * sp - c.h11_nt * cp);
  return Eigen::Vector3d(-b_theta, b_phi, -b_r) / kNanoteslaPerMicrotesla;
}

Eigen::Vector3d dipole_field_ned_ut(double latitude_rad, double longitude_rad, double height_m,
                                    const DipoleCoefficients& c) {
  // Geodetic -> geocentric through the meridian-plane position (WGS-84).
  const double rn = earth::transverse_radius_m(latitude_rad);
  const double p = (rn + height_m) * std::cos(latitude_rad);
  const double z = (rn * (1.0 - earth::kEccentricitySq) + height_m) * std::sin(latitude_rad);
  const double lat_c = std::atan2(z, p);
  const Eigen::Vector3d b = dipole_field_geocentric_ut(std::hypot(p, z), lat_c, longitude_rad, c);
  const double psi = latitude_rad - lat_c;
  return {b.x() * std::cos(psi) + b.z() * std::sin(psi), b.y(),
          b.z() * std::cos(psi) - b.x() * std::sin(psi)};
}

Eigen::Vector3d field_ned_from_declination_inclination(double total_ut, double declination_rad,
                                                       double inclination_rad) {
  const double h = total_ut * std::cos(inclination_rad);
  return {h * std::cos(declination_rad), h * std::sin(declination_rad),
          total_ut * std::sin(inclination_rad)};
}

MagnetometerModel::MagnetometerModel(const MagnetometerParams& params,
                                     const Eigen::Vector3d& field_ned_ut, std::uint64_t seed)
    : params_(params), field_ned_ut_(field_ned_ut), rng_(derive_seed(seed, kMagStream)) {
  if (!(params.noise_ut >= 0.0) || !(params.lsb_ut >= 0.0)) {
    throw std::invalid_argument(
        "magnetometer_model: MagnetometerParams.noise_ut and .lsb_ut must be >= 0");
  }
  if (!params.soft_iron.allFinite() || !params.hard_iron_ut.allFinite() ||
      !std::isfinite(params.axial_interference_ut) || !field_ned_ut.allFinite()) {
    throw std::invalid_argument(
        "magnetometer_model: soft_iron, hard_iron_ut and the field must be finite");
  }
}

Eigen::Vector3d MagnetometerModel::measure(const Eigen::Matrix3d& dcm_nb) {
  Eigen::Vector3d m =
      params_.soft_iron * (dcm_nb.transpose() * field_ned_ut_) + params_.hard_iron_ut;
  m.z() += params_.axial_interference_ut;
  for (int i = 0; i < 3; ++i) {
    if (params_.noise_ut > 0.0) m[i] += params_.noise_ut * normal_(rng_);
    m[i] = quantise(m[i], params_.lsb_ut);
  }
  return m;
}

Eigen::Vector3d site_field_ned_ut(double latitude_rad, double longitude_rad, double height_m,
                                  double declination_rad) {
  const Eigen::Vector3d dipole = dipole_field_ned_ut(latitude_rad, longitude_rad, height_m);
  return field_ned_from_declination_inclination(
      dipole.norm(), declination_rad, std::atan2(dipole.z(), std::hypot(dipole.x(), dipole.y())));
}

}  // namespace ridanet::nav
