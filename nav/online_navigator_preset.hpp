// The online navigator's filter tuned to the sensor it listens to: process noise from the
// preset's densities (rate-free; the quantisation term is the capsule's 150 Hz sensor's) and
// initial sigmas from its error model. One recipe for the navigator process and for
// `ridanet nav --format increments`, so the offline replay is the same filter.
#pragma once

#include "nav/imu_preset.hpp"
#include "nav/online_navigator.hpp"

namespace ridanet::nav {

void apply_sensor_preset(OnlineNavigatorConfig& cfg, const ImuPreset& preset);

// The magnetometer heading update of the navigator process and of `ridanet nav --format
// increments --aiding rida+mag`: the reference is the site's field (site_field_ned_ut at the
// config's position and declination; the simulated capsule's field, so the reference's error
// is the model's stated sigma, not drawn), with `model`'s uncertainty; the sensor residuals of
// the ISCWSA MWD model (SurveySensorSigma) and the preset's magnetometer noise (the ADIS16488A's
// where the preset gives none, as in the Monte Carlo); the survey after 60 s of steady spin, or
// 20 s before a shorter rotation ends (at least 2 s).
MagnetometerAiding site_magnetometer_aiding(const OnlineNavigatorConfig& cfg,
                                            const ImuPreset& preset, MagneticReferenceModel model);

}  // namespace ridanet::nav
