// Magnetometer: the Earth's field in NED, turned into the body frame and distorted by hard
// iron (a constant offset from magnetised parts) and soft iron (a matrix from induced fields):
//
//   m = Q_lsb( S_soft · C_bn · B^n + b_hard + e_z b_axial + n ),   n ~ N(0, sigma²) per axis
//
// b_axial is the drill string's axial magnetic interference: magnetised steel above and below
// the non-magnetic collar adds a field along the tool axis (body z, the capsule's spin axis).
// It is a body-fixed offset like the z hard iron, and like it does not cancel under rotation
// about z; in a tilted well its azimuth error grows with sin I sin A (ISCWSA MWD model, AMIL).
//
// B^n comes from a given NED vector, from total intensity / declination / inclination, or from
// a tilted centred dipole (IGRF-13 degree-1 coefficients, epoch 2020.0). The dipole is a rough
// field (tens of percent and several degrees off the full model); use a given vector — e.g.
// from the WMM — when the numbers matter.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace ridanet::nav {

// IGRF-13 Gauss coefficients of degree 1, epoch 2020.0, nT (IAGA WG V-MOD, Alken et al. 2021,
// Earth Planets Space 73:49, Table 2).
struct DipoleCoefficients {
  double g10_nt = -29404.8;
  double g11_nt = -1450.9;
  double h11_nt = 4652.5;
};

// Field of the tilted centred dipole at geocentric radius r, geocentric latitude and longitude,
// in the geocentric local frame (north, east, radially down), µT.
Eigen::Vector3d dipole_field_geocentric_ut(double radius_m, double geocentric_latitude_rad,
                                           double longitude_rad, const DipoleCoefficients& c = {});

// The same at geodetic latitude / longitude / height on the WGS-84 ellipsoid, rotated into
// the geodetic NED frame (X = X' cos psi + Z' sin psi, Z = Z' cos psi - X' sin psi with psi the
// geodetic minus geocentric latitude, as in the IGRF synthesis programs).
Eigen::Vector3d dipole_field_ned_ut(double latitude_rad, double longitude_rad, double height_m,
                                    const DipoleCoefficients& c = {});

// B^n from total intensity F (µT), declination D (east of true north) and inclination I
// (positive down): [F cos I cos D, F cos I sin D, F sin I].
Eigen::Vector3d field_ned_from_declination_inclination(double total_ut, double declination_rad,
                                                       double inclination_rad);

// The field the project's simulated sites use (the capsule service and the navigator's reference
// alike): intensity and dip of the IGRF-13 dipole at the site, with the given declination (the
// dipole's own is several degrees off; the thesis gives the lab's, §3.1.4).
Eigen::Vector3d site_field_ned_ut(double latitude_rad, double longitude_rad, double height_m,
                                  double declination_rad);

struct MagnetometerParams {
  Eigen::Vector3d hard_iron_ut = Eigen::Vector3d::Zero();
  Eigen::Matrix3d soft_iron = Eigen::Matrix3d::Identity();
  double axial_interference_ut = 0.0;  // along body z (the tool axis)
  double noise_ut = 0.0;               // 1 sigma per sample and axis
  double lsb_ut = 0.0;                 // output resolution, 0 = none
};

class MagnetometerModel {
 public:
  MagnetometerModel(const MagnetometerParams& params, const Eigen::Vector3d& field_ned_ut,
                    std::uint64_t seed);

  // What the magnetometer reads with the body at attitude C_nb.
  Eigen::Vector3d measure(const Eigen::Matrix3d& dcm_nb);

  const Eigen::Vector3d& field_ned_ut() const { return field_ned_ut_; }
  const MagnetometerParams& params() const { return params_; }

 private:
  MagnetometerParams params_;
  Eigen::Vector3d field_ned_ut_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace ridanet::nav
