#include "nav/magnetic_reference.hpp"

#include <cmath>
#include <cstddef>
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
// OWSG MWD+IFR1 tool models, Rev 5.1 (see header): declination terms DEC-U, DEC-CI, DEC-OI
// (systematic) and DECR (random), deg; their horizontal-intensity terms DBH-U, DBH-CI, DBH-OI and
// DBHR, deg nT; total field MFI-U, MFI-CI, MFI-OI and MFIR, nT; dip MDI-U, MDI-CI, MDI-OI and
// MDIR, deg (MFI / MDI from the +AX variant A006Mc, the only IFR1 models that carry them).
constexpr double kIfrDeclination_deg[] = {0.11, 0.09, 0.05, 0.10};
constexpr double kIfrDeclinationH_nt_deg[] = {1271.0, 712.0, 356.0, 3000.0};
constexpr double kIfrTotal_nt[] = {40.0, 27.0, 13.0, 60.0};
constexpr double kIfrDip_deg[] = {0.07, 0.06, 0.03, 0.08};

template <std::size_t N>
double root_sum_square(const double (&terms)[N]) {
  double s = 0.0;
  for (const double t : terms) s += t * t;
  return std::sqrt(s);
}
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
    // One survey's error: the systematic terms (common to the field's surveys) and the random
    // ones (this survey's), root-sum-squared.
    const double h_nt = horizontal_ut * 1e3;
    s.total_ut = root_sum_square(kIfrTotal_nt) * 1e-3;
    s.dip_rad = root_sum_square(kIfrDip_deg) * kDeg;
    s.declination_rad = std::hypot(root_sum_square(kIfrDeclination_deg),
                                   root_sum_square(kIfrDeclinationH_nt_deg) / h_nt) *
                        kDeg;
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
