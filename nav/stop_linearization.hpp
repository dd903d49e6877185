// Where the error-state filter is linearized at a stop, and the covariance levelling leaves: the
// consistency fixes of issue 12 in one place, so that the offline Navigator (and with it the
// Monte Carlo) and the surface OnlineNavigator run the same filter.
//
// At a stop the tool is at rest and the housing does not turn, so two linearization points are
// known better than the estimate (first-estimate Jacobians, Huang, Mourikis & Roumeliotis, IJRR
// 29(5) 2010: evaluate F where the unobservable directions stay unobservable):
//   * the specific force is -g^n exactly: the velocity-attitude coupling -[f^n x] is taken there,
//     not at the estimated f^n, whose uncompensated accelerometer bias C_nb db_a (30 mg on a
//     Memsense, rotating with the capsule) couples azimuth into velocity and lets ZUPTs
//     "observe" a heading nothing measures;
//   * the attitude in dv' = C_nb db_a is the stop's first estimate (the housing attitude when
//     the stop began, turned by the encoder angle). The estimated C_nb changes with every
//     feedback, and a C_nb that changes with the corrections makes the vertical channel
//     separate tilt from horizontal accelerometer bias. Without rotation the gyro couplings
//     eps' = C_nb db_g + C_nb e_z w_z ds_z use it too; under rotation they keep the current
//     estimate (the rotation makes tilt and the encoder the spin-axis angle observable: a
//     first-estimate tilt times the prior scale error at 4.9 rad/s is a spurious tilt rate);
//   * without rotation the spin-axis rate the scale error multiplies, eps' = C_nb e_z w_z ds_z, is
//     the Earth rate's body-z component, not the measured one: at rest the measured rate is
//     gyro noise (a Memsense's 2e-3 rad/s over a 0.1 s window) on 5e-5 rad/s of Earth rate, and a
//     coupling that follows that noise makes the scale "observable" wherever C_nb e_z has a
//     horizontal part (an inclined stop), through the noise itself.
#pragma once

#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "nav/error_state_filter.hpp"
#include "nav/mechanization.hpp"

namespace ridanet::nav {

struct StopLinearizationOptions {
  // Linearize -[f^n x] about f^n = -g^n at a stop (false: the window's estimated f^n).
  bool at_rest = true;
  // ... and C_nb in the Jacobians at the stop's first estimate (needs at_rest).
  bool first_estimate_attitude = true;
  // w_ie in n at the stop's latitude: the body's true rate at a stop without rotation, where the
  // spin-axis scale coupling is taken (at_rest; earth_rate_ned_radps).
  Eigen::Vector3d w_ie_ned_radps = Eigen::Vector3d::Zero();
};

class StopLinearization {
 public:
  explicit StopLinearization(StopLinearizationOptions options = {}) : options_(options) {}

  // The stop's first estimate: the current attitude and the capsule's encoder angle now (0 if
  // there is no encoder). Until the first begin(), accumulate() uses the current estimate.
  void begin(const Eigen::Matrix3d& c_nb, double encoder_rad);
  // The housing moves again: back to the current estimate until the next begin().
  void end() { begun_ = false; }
  bool begun() const { return begun_; }
  const StopLinearizationOptions& options() const { return options_; }

  // One mechanization step dt into the filter's window. c_nb: the current estimate during the
  // step; f_ned: its estimated specific force; gyro_z: compensated spin-axis rate. at_stop: the
  // tool is known to be at rest now; rotating: the capsule spins about body z (R-IDA);
  // encoder_rad: the capsule angle during the step (nullopt: the angle at begin()).
  void accumulate(ErrorStateFilter& filter, bool at_stop, bool rotating,
                  const Eigen::Matrix3d& c_nb, std::optional<double> encoder_rad,
                  const Eigen::Vector3d& f_ned, double gyro_z, double dt) const;
  // Covariance prediction over the accumulated window at the navigation state s.
  void predict(ErrorStateFilter& filter, bool at_stop, const NavState& s) const;

 private:
  StopLinearizationOptions options_;
  bool begun_ = false;
  Eigen::Matrix3d c_nh_first_ = Eigen::Matrix3d::Identity();
  double encoder_first_rad_ = 0.0;
};

// Levelling with biased accelerometers makes C_nb_est f_meas vertical, f_meas = f + db: to
// first order eps x f^n = -C_nb db, i.e. eps_N = -(C_nb db)_E / g, eps_E = (C_nb db)_N / g.
// The tilt is therefore not independent of the accelerometer bias (thesis Table 2.1's 1 deg
// tilt beside a 30 mg bias is not what levelling leaves: 30 mg levels to 1.7 deg): sets the tilt
// block of P to J P_ba J^T + levelling noise and its cross-covariance with the bias to J P_ba,
// and clears the tilt's correlation with every other state. window_s: the levelling window.
// With an accelerometer drift state the window's mean drift levels in too (its variance in the
// tilt, its covariance with the drift at the window's end in the tilt-drift block).
void level_tilt_covariance(ErrorStateFilter& filter, const Eigen::Matrix3d& c_nb,
                           double gravity_mps2, double accel_vrw_mps_per_sqrt_s, double window_s);

// 1 sigma per axis of the alignment window's mean specific-force error besides the bias: the
// white noise averaged over the window and, with an accelerometer drift state, the drift's
// window mean (nav/gauss_markov.hpp).
double alignment_accel_noise_mps2(const FilterNoise& noise, double window_s);

}  // namespace ridanet::nav
