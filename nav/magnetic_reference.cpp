#include "nav/magnetic_reference.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "nav/magnetometer_model.hpp"

namespace ridanet::nav {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
// WMM2020 technical report, error model (see header).
constexpr double kWmmTotal_nt = 145.0;
constexpr double kWmmDip_deg = 0.21;
constexpr double kWmmDeclinationBase_deg = 0.26;
constexpr double kWmmDeclinationH_nt_deg = 5625.0;
// ISCWSA MWD+IFR1 (see header).
constexpr double kIfrDeclination_deg = 0.15;
constexpr double kIfrTotal_nt = 50.0;
constexpr double kIfrDip_deg = 0.05;
}  // namespace

std::string_view to_string(MagneticReferenceModel m) {
  return m == MagneticReferenceModel::kWmm ? "wmm" : "ifr";
}

MagneticReferenceModel magnetic_reference_from_string(std::string_view s) {
  if (s == "wmm") return MagneticReferenceModel::kWmm;
  if (s == "ifr") return MagneticReferenceModel::kIfr;
  throw std::invalid_argument("unknown magnetic reference '" + std::string(s) +
                              "'; use one of: wmm, ifr");
}

MagneticReferenceSigma reference_sigma(MagneticReferenceModel model, double horizontal_ut) {
  MagneticReferenceSigma s;
  if (model == MagneticReferenceModel::kWmm) {
    const double h_nt = horizontal_ut * 1e3;
    s.total_ut = kWmmTotal_nt * 1e-3;
    s.dip_rad = kWmmDip_deg * kDeg;
    s.declination_rad = std::hypot(kWmmDeclinationBase_deg, kWmmDeclinationH_nt_deg / h_nt) * kDeg;
  } else {
    s.total_ut = kIfrTotal_nt * 1e-3;
    s.dip_rad = kIfrDip_deg * kDeg;
    s.declination_rad = kIfrDeclination_deg * kDeg;
  }
  return s;
}

FieldElements field_elements(const Eigen::Vector3d& b) {
  FieldElements e;
  e.total_ut = b.norm();
  e.dip_rad = std::atan2(b.z(), std::hypot(b.x(), b.y()));
  e.declination_rad = std::atan2(b.y(), b.x());
  return e;
}

Eigen::Vector3d MagneticReference::field_ned_ut() const {
  return field_ned_from_declination_inclination(field.total_ut, field.declination_rad,
                                                field.dip_rad);
}

}  // namespace ridanet::nav
