// The online navigator's filter tuned to the sensor it listens to: process noise from the
// preset's densities (rate-free; the quantisation term is the capsule's 150 Hz sensor's) and
// initial sigmas from its error model. One recipe for the navigator process and for
// `ridanet nav --format increments`, so the offline replay is the same filter.
#pragma once

#include "nav/imu_preset.hpp"
#include "nav/online_navigator.hpp"

namespace ridanet::nav {

void apply_sensor_preset(OnlineNavigatorConfig& cfg, const ImuPreset& preset);

}  // namespace ridanet::nav
