#include "nav/magnetometer_residuals.hpp"

namespace ridanet::nav {

void draw_magnetometer_residuals(MagnetometerParams& params, const SurveySensorSigma& sigma,
                                 double hard_iron_xy_ut, std::mt19937_64& rng,
                                 std::normal_distribution<double>& n) {
  // One expression, as the Monte Carlo has always drawn them, so its seeded results stand (the
  // three draws' order inside it is the compiler's).
  params.hard_iron_ut =
      Eigen::Vector3d(hard_iron_xy_ut * n(rng), hard_iron_xy_ut * n(rng), sigma.bias_ut * n(rng));
  Eigen::Matrix3d soft = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) soft(i, i) += sigma.scale * n(rng);
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) soft(i, j) = soft(j, i) = sigma.scale * n(rng);
  }
  params.soft_iron = soft;
  params.axial_interference_ut = sigma.axial_ut * n(rng);
}

}  // namespace ridanet::nav
