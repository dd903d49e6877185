// Error-state (indirect, closed-loop) Kalman filter for the strapdown INS.
//
// Process model (psi/phi-angle INS error equations, Titterton & Weston 2nd ed. eq. 12.6-12.9,
// velocity-attitude part as in the thesis' eq. 3.6; position and gravity-gradient terms
// dropped, as the thesis does, because the tool does not move during a connection stop):
//   dv'   = -[f^n x] eps + C_nb (db_a + dd_a) - [(2 w_ie + w_en) x] dv + w_a
//   eps'  = -[w_in x] eps + C_nb (db_g + dd_g + e_z w_z ds_z)          + w_g
//   db'   = -db / tau + w_b + w_rw (first-order Gauss-Markov, tau <= 0: none; plus random walk)
//   dd'   = -dd / tau_d + w_d   (drift states; discretised exactly, nav/gauss_markov.hpp)
//   ds_z' = 0,  spin-ref' = 0,  ref-tilt' = 0
// The mechanization runs at the IMU rate; the covariance is propagated at a lower rate (as real
// INS do) from the window averages of C_nb, f^n and C_nb e_z w_z: Phi = I + F T + (F T)^2 / 2.
//
// Updates use the Joseph form P = (I-KH) P (I-KH)^T + K R K^T and are symmetrised, so P stays
// symmetric and positive semi-definite. A chi-square innovation gate rejects measurements that
// cannot belong to the model (a corrupted packet must not poison the state).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "nav/state_index.hpp"

namespace ridanet::nav {

// Continuous-time noise of the sensor model the filter assumes (SI).
struct FilterNoise {
  double gyro_arw_rad_per_sqrt_s = 0.0;
  double accel_vrw_mps_per_sqrt_s = 0.0;
  double gyro_bias_sigma_radps = 0.0;  // stationary sigma of the drift
  double gyro_bias_tau_s = 0.0;        // <= 0: random constant
  double accel_bias_sigma_mps2 = 0.0;
  double accel_bias_tau_s = 0.0;
  // Random-walk densities of the biases (added to the Gauss-Markov part). Besides real bias
  // wander they let the filter re-learn a bias it had to absorb a second-order effect into
  // (a 1 deg tilt leaks g (1 - cos 1 deg) = 1.5 mm/s^2 into the vertical accelerometer).
  double gyro_bias_rw_radps_per_sqrt_s = 0.0;
  double accel_bias_rw_mps2_per_sqrt_s = 0.0;
  // Gyro misalignment / non-orthogonality, 1 sigma per term (rad). The filter has no states for
  // it; a change of spin rate dw makes the x/y gyros' effective bias jump by M dw (1 mrad at
  // 281.25 deg/s is 1000 deg/h), which the navigator adds as bias uncertainty at the change.
  double gyro_cross_axis_sigma_rad = 0.0;
  // Per axis: 1 where the gyro bias state stands for a Gauss-Markov drift alone (no turn-on
  // bias, no misalignment-times-spin-rate constant): that axis is modelled as the first-order
  // Gauss-Markov process it is (gyro_bias_sigma_radps, gyro_bias_tau_s) instead of a random
  // constant plus random walk, whose variance grows without bound (2 sigma^2 t / tau) while
  // the drift's stays sigma^2. Used only when gyro_bias_tau_s > 0.
  Eigen::Vector3d gyro_gauss_markov_axes = Eigen::Vector3d::Ones();
  // First-order Gauss-Markov drift states (kGyroDrift, kAccelDrift) beside the bias states:
  // stationary 1 sigma per axis and correlation time; sigma or tau <= 0: the unit has no such
  // drift and the states stay at zero variance (inert). They start at the stationary sigma.
  double gyro_drift_sigma_radps = 0.0;
  double gyro_drift_tau_s = 0.0;
  double accel_drift_sigma_mps2 = 0.0;
  double accel_drift_tau_s = 0.0;
  bool has_gyro_drift() const { return gyro_drift_sigma_radps > 0.0 && gyro_drift_tau_s > 0.0; }
  bool has_accel_drift() const { return accel_drift_sigma_mps2 > 0.0 && accel_drift_tau_s > 0.0; }
};

// The estimate of a gyro bias the filter models as a Gauss-Markov drift (the axes of
// FilterNoise::gyro_gauss_markov_axes, gyro_bias_tau_s > 0) decays over dt as the drift does on
// average, b_est e^(-dt/tau): only then is the error b - b_est the -x/tau process the bias
// state's transition claims (a held estimate adds -b_est/tau to it, a drift the filter never
// allows for). The other axes' estimates are random constants and are held.
inline void decay_gauss_markov_gyro_bias(Eigen::Vector3d& gyro_bias_est, const FilterNoise& n,
                                         double dt_s) {
  if (!(n.gyro_bias_tau_s > 0.0)) return;
  const double phi = std::exp(-dt_s / n.gyro_bias_tau_s);
  for (int k = 0; k < 3; ++k) {
    if (n.gyro_gauss_markov_axes(k) > 0.0) gyro_bias_est(k) *= phi;
  }
}

// Initial 1-sigma of each state. Defaults: thesis Table 2.1 (velocity 0.2 m/s, pitch/roll 1 deg,
// azimuth 2 deg, accelerometer bias 30 mg, gyro drift 30 deg/h); spin-axis scale factor 1 %
// (the thesis' Table 3.4 order of magnitude).
struct InitialSigma {
  double velocity_mps = 0.2;
  double tilt_rad = 1.0 * 3.14159265358979323846 / 180.0;
  double azimuth_rad = 2.0 * 3.14159265358979323846 / 180.0;
  double accel_bias_mps2 = 30e-3 * 9.80665;
  double gyro_bias_radps = 30.0 * 3.14159265358979323846 / 180.0 / 3600.0;
  double gyro_scale_z = 0.01;
};

struct UpdateResult {
  bool accepted = false;
  double nis = 0.0;  // normalised innovation squared, y^T S^-1 y
};

class ErrorStateFilter {
 public:
  ErrorStateFilter(const InitialSigma& sigma0, const FilterNoise& noise);

  // --- process model -------------------------------------------------------------------------
  // Adds one mechanization step (dt) to the current prediction window: attitude C_nb, specific
  // force in n, and the spin-axis (body z) rate the scale error multiplies: the true rate, as
  // well as it is known (StopLinearization passes the Earth rate's share at a still stop).
  void accumulate(const Eigen::Matrix3d& c_nb, const Eigen::Vector3d& f_ned_mps2,
                  double gyro_z_radps, double dt_s);
  // The same with a separate attitude for the accelerometer-bias coupling dv' = C db_a
  // (c_nb_accel, e.g. the first estimate of a stop) and for the gyro couplings eps' = C db_g +
  // C e_z w_z ds_z (c_nb_gyro: the current estimate, the axes the gyro errors turn the INS about).
  void accumulate(const Eigen::Matrix3d& c_nb_gyro, const Eigen::Matrix3d& c_nb_accel,
                  const Eigen::Vector3d& f_ned_mps2, double gyro_z_radps, double dt_s);
  double window_s() const { return window_s_; }
  // Propagates x and P over the accumulated window and clears it. The n-frame rate w_in and the
  // Coriolis rate 2 w_ie + w_en change slowly (with position) and are taken once per window.
  // No-op on an empty window.
  void predict(const Eigen::Vector3d& w_in_ned_radps,
               const Eigen::Vector3d& coriolis_rate_ned_radps);
  // The same, with the velocity-attitude coupling -[f^n x] linearized about a known specific
  // force instead of the window's estimated one. At a stop the tool is known to be at rest, so
  // f^n = -g^n exactly; the estimated f^n carries the uncompensated accelerometer bias C_nb db_a
  // (30 mg on a Memsense, rotating with the capsule), whose horizontal part couples the azimuth
  // error into velocity and lets ZUPTs "observe" a heading nothing measures (the EKF
  // linearization-point inconsistency of Huang, Mourikis & Roumeliotis, IJRR 29(5) 2010, which
  // first-estimate Jacobians fix by evaluating F at a point that keeps the unobservable
  // direction unobservable). Here that point is the physically known one.
  void predict(const Eigen::Vector3d& w_in_ned_radps,
               const Eigen::Vector3d& coriolis_rate_ned_radps,
               const Eigen::Vector3d& f_ned_linearization_mps2);
  // Generic predict step x = Phi x, P = Phi P Phi^T + Qd.
  void predict_with(const StateMatrix& phi, const StateMatrix& qd);
  // Extra uncertainty (e.g. for an interval the sensor stream did not cover).
  void add_process_noise(int index, double variance);
  // The same for a 3-vector block starting at index (a full covariance, e.g. along one axis).
  void add_process_noise(int index, const Eigen::Matrix3d& covariance);

  // --- measurement update ------------------------------------------------------------------
  // innovation y = z - h(x_nominal) (a difference of measured and predicted), so that
  // y = H dx + v, v ~ N(0, R). gate_nis <= 0 disables the gate.
  template <int M>
  UpdateResult update(const Eigen::Matrix<double, M, 1>& innovation,
                      const Eigen::Matrix<double, M, kStateCount>& h,
                      const Eigen::Matrix<double, M, M>& r, double gate_nis);

  const FilterNoise& noise() const { return noise_; }
  const StateVector& x() const { return x_; }
  const StateMatrix& p() const { return p_; }
  StateMatrix& mutable_p() { return p_; }
  // After the navigator has fed the estimate back into the nominal state.
  void reset_error_state() { x_.setZero(); }
  // True when P is finite and symmetric with a non-negative diagonal.
  bool covariance_healthy() const;

 private:
  void predict_about(const Eigen::Vector3d& w_in, const Eigen::Vector3d& coriolis,
                     const Eigen::Vector3d& f_ned);
  FilterNoise noise_;
  StateVector x_ = StateVector::Zero();
  StateMatrix p_ = StateMatrix::Zero();
  // Window sums (integrals over the window).
  double window_s_ = 0.0;
  Eigen::Matrix3d sum_c_nb_ = Eigen::Matrix3d::Zero();        // gyro couplings
  Eigen::Matrix3d sum_c_nb_accel_ = Eigen::Matrix3d::Zero();  // accelerometer-bias coupling
  Eigen::Vector3d sum_f_ned_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_cz_wz_ = Eigen::Vector3d::Zero();
  // Sums of X t dt, t from the window start: the second-order terms of Phi need the double
  // integral of the turning C_nb, not (mean C_nb) T^2 / 2 (see predict_about).
  Eigen::Matrix3d time_c_nb_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d time_c_nb_accel_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d time_cz_wz_ = Eigen::Vector3d::Zero();
};

}  // namespace ridanet::nav
