#include "nav/online_navigator_preset.hpp"

#include <algorithm>
#include <cmath>

#include "nav/imu_simulator.hpp"
#include "nav/magnetometer_model.hpp"
#include "nav/monte_carlo.hpp"

namespace ridanet::nav {

void apply_sensor_preset(OnlineNavigatorConfig& cfg, const ImuPreset& preset) {
  const ImuErrorParams params = imu_error_params(preset);
  cfg.noise = filter_noise_for(params, 1.0 / kThesisSampleRate_hz);
  cfg.sigma0 = initial_sigma_for(params, cfg.sigma0.azimuth_rad);
  // The coarse alignment's magnetometer noise (as in site_magnetometer_aiding).
  cfg.alignment_magnetometer.noise_ut =
      preset.mag_noise_ut > 0.0 ? preset.mag_noise_ut : adis16488a_preset().mag_noise_ut;
}

MagnetometerAiding site_magnetometer_aiding(const OnlineNavigatorConfig& cfg,
                                            const ImuPreset& preset, MagneticReferenceModel model) {
  MagnetometerAiding aid;
  const FieldElements field = field_elements(
      site_field_ned_ut(cfg.lat_rad, cfg.lon_rad, cfg.height_m, cfg.declination_rad));
  aid.reference.field = field;
  aid.reference.sigma = reference_sigma(model, field.total_ut * std::cos(field.dip_rad));
  aid.sensor.noise_ut =
      preset.mag_noise_ut > 0.0 ? preset.mag_noise_ut : adis16488a_preset().mag_noise_ut;
  aid.survey_s = std::max(2.0, std::min(60.0, cfg.rida_duration_s - 20.0));
  return aid;
}

}  // namespace ridanet::nav
