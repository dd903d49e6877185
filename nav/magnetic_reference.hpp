// The reference geomagnetic field a survey is compared with, and how well it is known.
//
// MWD corrects magnetic to true azimuth with the declination of a field model, and checks each
// survey's total field |B| and dip against the same model (field-quality check). How far the
// model may be off at the well depends on the model:
//   wmm  World Magnetic Model 2020 (Chulliat et al., "The US/UK World Magnetic Model for
//        2020-2025", NOAA NCEI Technical Report 2020, doi 10.25923/ytk1-yx35, section 3 "error
//        model"): 1-sigma global uncertainty of F 145 nT and I 0.21 deg; of D sqrt(0.26^2 + (5625
//        nT / H)^2) deg, the second term the growth of the declination error where the horizontal
//        field H is weak. Checked (issue 12) against the error-model constants of NOAA's WMM2020
//        software (GeomagnetismHeader.h, MODEL_RELEASE_DATE "10 Dec 2019", MAG_WMMErrorCalc):
//        WMM_UNCERTAINTY_F 145, _I 0.21, _D_OFFSET 0.26, _D_COEF 5625 (also H 128, X 131,
//        Y 94, Z 157 nT). Not to be confused with WMM2015's (152 nT, 0.22, 0.24, 5432) or
//        WMM2025's (138 nT, 0.20, 0.26, 5417), which circulate in copies of the same header.
//   ifr  In-field referencing: the main-field model refined by a local aeromagnetic survey and
//        nearby observatory data, which removes most of the crustal field the global model
//        misses. The Operator Wellbore Survey Group's tool models, Rev 5.1 (tool-group A,
//        8 Oct 2020, issued through the ISCWSA; source "SPE 67616 and 63275"), "MWD+IFR1"
//        (A005Mc) and, for |B| and dip, "MWD+IFR1+AX" (A006Mc), as transcribed from the OWSG
//        spreadsheet into jonnymaserati/welleng, welleng/errors/iscwsa_json/owsg_a/
//        MWD+IFR1.json and MWD+IFR1+AX.json. 1 sigma, systematic (-U, -CI, -OI) and random (R)
//        terms root-sum-squared:
//          D  0.11, 0.09, 0.05, 0.10 deg and 1271, 712, 356, 3000 deg nT / H
//          F  40, 27, 13, 60 nT        I  0.07, 0.06, 0.03, 0.08 deg
//        i.e. D sqrt(0.18^2 + (3354 nT / H)^2) deg (0.27 deg at the thesis lab's H = 16.4 uT),
//        F 78 nT, I 0.13 deg. (The ISCWSA itself defines no IFR magnitudes: ISCWSA eBook,
//        section 19.3.4 "MWD error magnitudes".) Before issue 12's check these were 0.15 deg,
//        50 nT, 0.05 deg: the systematic D and F terms without their H and random terms, and a
//        dip half the table's.
// The standard MWD figures of the ISCWSA block in NOAA's header (DECG 0.36 deg, DBHG 5000 nT
// deg, MFI 130 nT, MDI 0.20 deg) are not used here.
#pragma once

#include <string_view>

#include <Eigen/Core>

namespace ridanet::nav {

enum class MagneticReferenceModel { kWmm, kIfr };

std::string_view to_string(MagneticReferenceModel m);
// Throws std::invalid_argument listing the accepted names ("wmm", "ifr").
MagneticReferenceModel magnetic_reference_from_string(std::string_view s);

// 1-sigma uncertainty of the reference field at a place with horizontal intensity H.
struct MagneticReferenceSigma {
  double total_ut = 0.0;
  double dip_rad = 0.0;
  double declination_rad = 0.0;
};
MagneticReferenceSigma reference_sigma(MagneticReferenceModel model, double horizontal_ut);

// Total field, dip (positive down) and declination (east positive) of a NED field vector.
struct FieldElements {
  double total_ut = 0.0;
  double dip_rad = 0.0;
  double declination_rad = 0.0;
};
FieldElements field_elements(const Eigen::Vector3d& field_ned_ut);

struct MagneticReference {
  FieldElements field;  // what the model says at the well
  MagneticReferenceSigma sigma;
  Eigen::Vector3d field_ned_ut() const;
};

}  // namespace ridanet::nav
