// Layout of the error-state vector (one place, as KF-GINS does with its StateID enum).
// Error conventions (all "estimate minus truth"):
//   velocity     dv = v_est - v_true, NED, m/s
//   attitude     eps with C_nb_est = (I + [eps x]) C_nb_true, NED, rad (eps_D ~ azimuth error)
//   accel bias   residual accelerometer bias, body, m/s^2
//   gyro bias    residual gyro bias (drift), body, rad/s
//   gyro scale   residual scale-factor error of the spin-axis (body z) gyro, ratio
//   spin ref     error of the encoder-referenced housing attitude about the spin axis, rad
//   accel drift  residual first-order Gauss-Markov drift of the accelerometers, body, m/s^2
//   gyro drift   residual first-order Gauss-Markov drift of the gyros, body, rad/s
//   ref tilt     error of the encoder-referenced housing attitude about the reference housing's
//                x and y axes (its spin axis' tilt), rad
// The first 12 are the thesis' states (section 3.1.5, eq. 3.5). Single-axis rotation about body z
// modulates the x/y sensor errors but not the z ones, so the spin-axis scale factor and the
// encoder reference are added; they make the encoder observe the z gyro's bias and scale.
// The drift states (as KF-GINS' Gauss-Markov bias states) stand for a sensor's short-correlated
// bias instability beside its turn-on bias (the Memsense's 5 s gyro and 15 s accelerometer
// drifts, thesis App. C): a white density cannot stand for a drift whose correlation time is
// that of the aiding (docs/nav-results.md). A unit without such drifts leaves them at zero
// variance, where they are inert.
// The reference's tilt completes its error (with spin ref, the three components of the
// reference's rotation error in the housing axes it was set in). The reference inherits the
// levelling's tilt error (b_a / g: 16 mrad for a 16 mg bias); the ZUPTs of the spinning stop
// then learn the body's tilt, and through the correlation set at establishment the reference's,
// so that what is left of the reference's error -- and the residual's second-order term in it
// -- is small. Without it the residual's lever on the body's rotating tilt error is half the
// 16 mrad tilt H = u claims (docs/nav-results.md, branches spinsign and reftilt). Optional
// (NavigatorConfig::track_reference_tilt); untracked, the two states stay inert at zero variance.
#pragma once

#include <Eigen/Core>

namespace ridanet::nav {

enum StateIndex : int {
  kVelocity = 0,
  kAttitude = 3,
  kAccelBias = 6,
  kGyroBias = 9,
  kGyroScaleZ = 12,
  kSpinReference = 13,
  kAccelDrift = 14,
  kGyroDrift = 17,
  kReferenceTilt = 20,
  kStateCount = 22,
};

using StateVector = Eigen::Matrix<double, kStateCount, 1>;
using StateMatrix = Eigen::Matrix<double, kStateCount, kStateCount>;

}  // namespace ridanet::nav
