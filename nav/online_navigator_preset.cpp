#include "nav/online_navigator_preset.hpp"

#include "nav/imu_simulator.hpp"
#include "nav/monte_carlo.hpp"

namespace ridanet::nav {

void apply_sensor_preset(OnlineNavigatorConfig& cfg, const ImuPreset& preset) {
  const ImuErrorParams params = imu_error_params(preset);
  cfg.noise = filter_noise_for(params, 1.0 / kThesisSampleRate_hz);
  cfg.sigma0 = initial_sigma_for(params, cfg.sigma0.azimuth_rad);
}

}  // namespace ridanet::nav
