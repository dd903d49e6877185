// One realisation of a calibrated capsule magnetometer's errors, for the simulations (the Monte
// Carlo and the capsule service alike): raw x/y hard iron of the electronics, which cancels under
// rotation (its size does not enter a survey), and the residuals that do not cancel, drawn at the
// ISCWSA MWD model's 1 sigma (nav/magnetic_survey.hpp, SurveySensorSigma: Williamson, SPE 67616
// Table 2): z bias, a symmetric soft-iron (scale and cross-axis) matrix, axial drill-string
// interference. The navigator's alignment budget (nav/alignment_covariance.hpp) claims these.
#pragma once

#include <cstdint>
#include <random>

#include "nav/magnetic_survey.hpp"
#include "nav/magnetometer_model.hpp"

namespace ridanet::nav {

// Raw x/y hard iron of the capsule electronics, 1 sigma: assumed (no source gives one); it
// cancels under rotation.
inline constexpr double kRawHardIron_ut = 2.0;

// The seed stream (derive_seed's second argument) the magnetometer's draws come from, the same
// in the Monte Carlo and the capsule service so that one seed gives one tool.
inline constexpr std::uint64_t kMagnetometerSeedStream = 0x3A6;

// Draws into `params` (hard iron, soft iron, axial interference; noise untouched) from `n` over
// `rng`: the hard iron (x/y at `hard_iron_xy_ut`, z at the ISCWSA bias), the three scale
// factors, the three cross terms, the axial interference. `hard_iron_xy_ut`: kRawHardIron_ut
// for a tool whose heading comes only from rotation (the Monte Carlo's), the ISCWSA bias for
// one calibrated before its static coarse alignment (the capsule service's: the navigator's
// alignment budget assumes it, nav/alignment_covariance.hpp).
void draw_magnetometer_residuals(MagnetometerParams& params, const SurveySensorSigma& sigma,
                                 double hard_iron_xy_ut, std::mt19937_64& rng,
                                 std::normal_distribution<double>& n);

}  // namespace ridanet::nav
