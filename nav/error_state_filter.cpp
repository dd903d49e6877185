#include "nav/error_state_filter.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "nav/attitude.hpp"
#include "nav/gauss_markov.hpp"

namespace ridanet::nav {

namespace {

// Rows of Phi (and F) below velocity and attitude belong to the sensor-error states, whose
// dynamics are their own decay alone: those rows are diagonal. Exploiting it makes the
// prediction cost grow with the sensor states' count, not its cube (20 states: ~3k instead of
// ~16k multiply-adds for Phi P Phi^T).
constexpr int kCore = 6;
constexpr int kSensor = kStateCount - kCore;
static_assert(kVelocity == 0 && kAttitude == 3, "velocity and attitude lead the state vector");

bool sensor_rows_diagonal(const StateMatrix& m) {
  for (int i = kCore; i < kStateCount; ++i) {
    for (int j = 0; j < kStateCount; ++j) {
      if (j != i && m(i, j) != 0.0) return false;
    }
  }
  return true;
}

// a b for two matrices whose sensor rows are diagonal (the product's are too).
StateMatrix structured_product(const StateMatrix& a, const StateMatrix& b) {
  StateMatrix out = StateMatrix::Zero();
  const auto a_cc = a.topLeftCorner<kCore, kCore>();
  const auto a_cs = a.topRightCorner<kCore, kSensor>();
  const auto d_b = b.diagonal().tail<kSensor>();
  out.topLeftCorner<kCore, kCore>().noalias() = a_cc.lazyProduct(b.topLeftCorner<kCore, kCore>());
  out.topRightCorner<kCore, kSensor>().noalias() =
      a_cc.lazyProduct(b.topRightCorner<kCore, kSensor>()) + a_cs * d_b.asDiagonal();
  out.diagonal().tail<kSensor>() = a.diagonal().tail<kSensor>().cwiseProduct(d_b);
  return out;
}

// phi p phi^T. With phi = [[A, B], [0, D]], D diagonal: the core block is
// N A^T + M B^T with N = A P_cc + B P_sc and M = A P_cs + B P_ss, the cross block M D and the
// sensor block D P_ss D. Any other phi: the dense product.
StateMatrix congruence(const StateMatrix& phi, const StateMatrix& p) {
  if (!sensor_rows_diagonal(phi)) return phi * p * phi.transpose();
  const auto a = phi.topLeftCorner<kCore, kCore>();
  const auto b = phi.topRightCorner<kCore, kSensor>();
  const auto d = phi.diagonal().tail<kSensor>();
  // Coefficient-based (lazy) products: at these sizes Eigen's blocked GEMM costs more in packing
  // than it saves.
  const Eigen::Matrix<double, kCore, kCore> n = a.lazyProduct(p.topLeftCorner<kCore, kCore>()) +
                                                b.lazyProduct(p.bottomLeftCorner<kSensor, kCore>());
  const Eigen::Matrix<double, kCore, kSensor> m =
      a.lazyProduct(p.topRightCorner<kCore, kSensor>()) +
      b.lazyProduct(p.bottomRightCorner<kSensor, kSensor>());
  StateMatrix out;
  out.topLeftCorner<kCore, kCore>().noalias() =
      n.lazyProduct(a.transpose()) + m.lazyProduct(b.transpose());
  out.topRightCorner<kCore, kSensor>() = m * d.asDiagonal();
  out.bottomLeftCorner<kSensor, kCore>() = out.topRightCorner<kCore, kSensor>().transpose();
  out.bottomRightCorner<kSensor, kSensor>() =
      d.asDiagonal() * p.bottomRightCorner<kSensor, kSensor>() * d.asDiagonal();
  return out;
}

}  // namespace

ErrorStateFilter::ErrorStateFilter(const InitialSigma& s, const FilterNoise& noise)
    : noise_(noise) {
  auto set = [this](int i, double sigma) { p_(i, i) = sigma * sigma; };
  for (int k = 0; k < 3; ++k) {
    set(kVelocity + k, s.velocity_mps);
    set(kAccelBias + k, s.accel_bias_mps2);
    set(kGyroBias + k, s.gyro_bias_radps);
  }
  set(kAttitude + 0, s.tilt_rad);
  set(kAttitude + 1, s.tilt_rad);
  set(kAttitude + 2, s.azimuth_rad);
  set(kGyroScaleZ, s.gyro_scale_z);
  // The encoder reference is tied to the attitude when the navigator first sets it.
  set(kSpinReference, 0.0);
  set(kReferenceTilt + 0, 0.0);
  set(kReferenceTilt + 1, 0.0);
  // The drifts are stationary processes: their prior is their stationary sigma.
  for (int k = 0; k < 3; ++k) {
    set(kGyroDrift + k, noise.has_gyro_drift() ? noise.gyro_drift_sigma_radps : 0.0);
    set(kAccelDrift + k, noise.has_accel_drift() ? noise.accel_drift_sigma_mps2 : 0.0);
  }
}

void ErrorStateFilter::accumulate(const Eigen::Matrix3d& c_nb, const Eigen::Vector3d& f_ned,
                                  double gyro_z, double dt) {
  accumulate(c_nb, c_nb, f_ned, gyro_z, dt);
}

void ErrorStateFilter::accumulate(const Eigen::Matrix3d& c_nb, const Eigen::Matrix3d& c_nb_accel,
                                  const Eigen::Vector3d& f_ned, double gyro_z, double dt) {
  const double t_mid = window_s_ + 0.5 * dt;  // this step's centre, from the window start
  time_c_nb_ += c_nb * (t_mid * dt);
  time_c_nb_accel_ += c_nb_accel * (t_mid * dt);
  time_cz_wz_ += c_nb.col(2) * (gyro_z * t_mid * dt);
  window_s_ += dt;
  sum_c_nb_ += c_nb * dt;
  sum_c_nb_accel_ += c_nb_accel * dt;
  sum_f_ned_ += f_ned * dt;
  sum_cz_wz_ += c_nb.col(2) * (gyro_z * dt);
}

void ErrorStateFilter::predict(const Eigen::Vector3d& w_in, const Eigen::Vector3d& coriolis) {
  if (window_s_ <= 0.0) return;
  predict_about(w_in, coriolis, sum_f_ned_ / window_s_);
}

void ErrorStateFilter::predict(const Eigen::Vector3d& w_in, const Eigen::Vector3d& coriolis,
                               const Eigen::Vector3d& f_ned_linearization) {
  if (window_s_ <= 0.0) return;
  predict_about(w_in, coriolis, f_ned_linearization);
}

void ErrorStateFilter::predict_about(const Eigen::Vector3d& w_in, const Eigen::Vector3d& coriolis,
                                     const Eigen::Vector3d& f_ned) {
  const double t = window_s_;
  const Eigen::Matrix3d c = sum_c_nb_ / t;
  const Eigen::Matrix3d c_accel = sum_c_nb_accel_ / t;
  StateMatrix f = StateMatrix::Zero();
  f.block<3, 3>(kVelocity, kVelocity) = -skew(coriolis);
  f.block<3, 3>(kVelocity, kAttitude) = -skew(f_ned);
  f.block<3, 3>(kVelocity, kAccelBias) = c_accel;
  f.block<3, 3>(kAttitude, kAttitude) = -skew(w_in);
  f.block<3, 3>(kAttitude, kGyroBias) = c;
  f.block<3, 1>(kAttitude, kGyroScaleZ) = sum_cz_wz_ / t;
  const bool gyro_drift = noise_.has_gyro_drift();
  const bool accel_drift = noise_.has_accel_drift();
  if (accel_drift) {
    f.block<3, 3>(kVelocity, kAccelDrift) = c_accel;
    for (int k = 0; k < 3; ++k)
      f(kAccelDrift + k, kAccelDrift + k) = -1.0 / noise_.accel_drift_tau_s;
  }
  if (gyro_drift) {
    f.block<3, 3>(kAttitude, kGyroDrift) = c;
    for (int k = 0; k < 3; ++k) f(kGyroDrift + k, kGyroDrift + k) = -1.0 / noise_.gyro_drift_tau_s;
  }
  if (noise_.accel_bias_tau_s > 0.0) {
    for (int k = 0; k < 3; ++k) f(kAccelBias + k, kAccelBias + k) = -1.0 / noise_.accel_bias_tau_s;
  }
  if (noise_.gyro_bias_tau_s > 0.0) {
    for (int k = 0; k < 3; ++k) {
      if (noise_.gyro_gauss_markov_axes(k) > 0.0) {
        f(kGyroBias + k, kGyroBias + k) = -1.0 / noise_.gyro_bias_tau_s;
      }
    }
  }
  const StateMatrix ft = f * t;
  StateMatrix phi = StateMatrix::Identity() + ft + 0.5 * structured_product(ft, ft);
  // (F T)^2 / 2 takes the window's mean C_nb twice. Where C_nb turns inside the window (the
  // R-IDA spin: 0.49 rad per 0.1 s epoch) the second-order blocks are double integrals,
  // F_a int_0^T int_0^t C(s) ds dt = F_a (C_mean T^2 / 2 + sum C (T/2 - s) ds): the mean
  // attitude of the double integral lags the window's centre (by T/6 at a constant rate, i.e.
  // 0.08 rad of spin). Add the first-moment term (zero when C_nb is constant).
  {
    const Eigen::Matrix3d d_c = 0.5 * t * sum_c_nb_ - time_c_nb_;
    const Eigen::Matrix3d d_c_accel = 0.5 * t * sum_c_nb_accel_ - time_c_nb_accel_;
    const Eigen::Vector3d d_czw = 0.5 * t * sum_cz_wz_ - time_cz_wz_;
    const Eigen::Matrix3d f_va = -skew(f_ned);
    const Eigen::Matrix3d f_vv = -skew(coriolis);
    const Eigen::Matrix3d f_ee = -skew(w_in);
    phi.block<3, 3>(kVelocity, kGyroBias) += f_va * d_c;
    phi.block<3, 1>(kVelocity, kGyroScaleZ) += f_va * d_czw;
    phi.block<3, 3>(kAttitude, kGyroBias) += f_ee * d_c;
    phi.block<3, 1>(kAttitude, kGyroScaleZ) += f_ee * d_czw;
    phi.block<3, 3>(kVelocity, kAccelBias) += f_vv * d_c_accel;
    // The drifts couple through the same attitudes as the biases.
    if (gyro_drift) {
      phi.block<3, 3>(kVelocity, kGyroDrift) += f_va * d_c;
      phi.block<3, 3>(kAttitude, kGyroDrift) += f_ee * d_c;
    }
    if (accel_drift) phi.block<3, 3>(kVelocity, kAccelDrift) += f_vv * d_c_accel;
  }
  // The drifts' own transition exactly (the series is second order in T / tau).
  const double phi_gd = gauss_markov_transition(t, noise_.gyro_drift_tau_s);
  const double phi_ad = gauss_markov_transition(t, noise_.accel_drift_tau_s);
  for (int k = 0; k < 3; ++k) {
    if (gyro_drift) phi(kGyroDrift + k, kGyroDrift + k) = phi_gd;
    if (accel_drift) phi(kAccelDrift + k, kAccelDrift + k) = phi_ad;
  }

  // Continuous white-noise spectral densities; C N^2 I C^T = N^2 I for isotropic sensor noise.
  StateVector qc = StateVector::Zero();
  const double na2 = noise_.accel_vrw_mps_per_sqrt_s * noise_.accel_vrw_mps_per_sqrt_s;
  const double ng2 = noise_.gyro_arw_rad_per_sqrt_s * noise_.gyro_arw_rad_per_sqrt_s;
  const double qa = noise_.accel_bias_tau_s > 0.0
                        ? 2.0 * noise_.accel_bias_sigma_mps2 * noise_.accel_bias_sigma_mps2 /
                              noise_.accel_bias_tau_s
                        : 0.0;
  const double qg = noise_.gyro_bias_tau_s > 0.0
                        ? 2.0 * noise_.gyro_bias_sigma_radps * noise_.gyro_bias_sigma_radps /
                              noise_.gyro_bias_tau_s
                        : 0.0;
  const double qa_rw = noise_.accel_bias_rw_mps2_per_sqrt_s * noise_.accel_bias_rw_mps2_per_sqrt_s;
  const double qg_rw = noise_.gyro_bias_rw_radps_per_sqrt_s * noise_.gyro_bias_rw_radps_per_sqrt_s;
  for (int k = 0; k < 3; ++k) {
    qc(kVelocity + k) = na2;
    qc(kAttitude + k) = ng2;
    qc(kAccelBias + k) = qa + qa_rw;
    qc(kGyroBias + k) =
        noise_.gyro_bias_tau_s > 0.0 && noise_.gyro_gauss_markov_axes(k) > 0.0 ? qg : qg_rw;
    // Drift: white density 2 sigma^2 / tau (stationary variance sigma^2).
    if (gyro_drift) {
      qc(kGyroDrift + k) = 2.0 * noise_.gyro_drift_sigma_radps * noise_.gyro_drift_sigma_radps /
                           noise_.gyro_drift_tau_s;
    }
    if (accel_drift) {
      qc(kAccelDrift + k) = 2.0 * noise_.accel_drift_sigma_mps2 * noise_.accel_drift_sigma_mps2 /
                            noise_.accel_drift_tau_s;
    }
  }
  // Trapezoidal discretisation Qd = (Phi Qc Phi^T + Qc) T / 2 (Groves 2nd ed. eq. 3.46 family).
  StateMatrix qd = congruence(phi, StateMatrix(qc.asDiagonal()));
  qd.diagonal() += qc;
  qd *= 0.5 * t;
  // ... except the drifts' own variance, exactly sigma^2 (1 - e^(-2T/tau)) (nav/gauss_markov.hpp).
  for (int k = 0; k < 3; ++k) {
    if (gyro_drift) {
      qd(kGyroDrift + k, kGyroDrift + k) =
          gauss_markov_step_variance(noise_.gyro_drift_sigma_radps, noise_.gyro_drift_tau_s, t);
    }
    if (accel_drift) {
      qd(kAccelDrift + k, kAccelDrift + k) =
          gauss_markov_step_variance(noise_.accel_drift_sigma_mps2, noise_.accel_drift_tau_s, t);
    }
  }
  predict_with(phi, qd);

  window_s_ = 0.0;
  sum_c_nb_.setZero();
  sum_c_nb_accel_.setZero();
  sum_f_ned_.setZero();
  sum_cz_wz_.setZero();
  time_c_nb_.setZero();
  time_c_nb_accel_.setZero();
  time_cz_wz_.setZero();
}

void ErrorStateFilter::predict_with(const StateMatrix& phi, const StateMatrix& qd) {
  x_ = phi * x_;
  p_ = congruence(phi, p_) + qd;
  p_ = 0.5 * (p_ + p_.transpose()).eval();
}

void ErrorStateFilter::add_process_noise(int index, double variance) {
  p_(index, index) += variance;
}

void ErrorStateFilter::add_process_noise(int index, const Eigen::Matrix3d& covariance) {
  p_.block<3, 3>(index, index) += 0.5 * (covariance + covariance.transpose());
}

template <int M>
UpdateResult ErrorStateFilter::update(const Eigen::Matrix<double, M, 1>& innovation,
                                      const Eigen::Matrix<double, M, kStateCount>& h,
                                      const Eigen::Matrix<double, M, M>& r, double gate_nis) {
  UpdateResult out;
  const Eigen::Matrix<double, M, 1> y = innovation - h * x_;
  // P H^T once (the products are n x n x M, not n^3: see the Joseph form below).
  const Eigen::Matrix<double, kStateCount, M> ph = p_.lazyProduct(h.transpose());
  const Eigen::Matrix<double, M, M> s = h.lazyProduct(ph) + r;
  // S is at most 3x3: its Cholesky factor both proves it positive definite and inverts it.
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(s);
  if (llt.info() != Eigen::Success) return out;
  const Eigen::Matrix<double, M, M> s_inv = llt.solve(Eigen::Matrix<double, M, M>::Identity());
  out.nis = y.dot(s_inv * y);
  if (!std::isfinite(out.nis) || (gate_nis > 0.0 && out.nis > gate_nis)) return out;
  const Eigen::Matrix<double, kStateCount, M> k = ph * s_inv;
  x_ += k * y;
  // Joseph form (I-KH) P (I-KH)^T + K R K^T in its factored order, without forming I-KH:
  // A = (I-KH) P = P - K (P H^T)^T, then A (I-KH)^T = A - (A H^T) K^T (n^2 M each, not n^3).
  const StateMatrix a = p_ - k.lazyProduct(ph.transpose());
  const Eigen::Matrix<double, kStateCount, M> ah = a.lazyProduct(h.transpose());
  p_ = a - ah.lazyProduct(k.transpose()) + (k * r).lazyProduct(k.transpose());
  p_ = 0.5 * (p_ + p_.transpose()).eval();
  out.accepted = true;
  return out;
}

bool ErrorStateFilter::covariance_healthy() const {
  if (!p_.allFinite()) return false;
  if ((p_ - p_.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + p_.cwiseAbs().maxCoeff())) {
    return false;
  }
  return (p_.diagonal().array() >= 0.0).all();
}

template UpdateResult ErrorStateFilter::update<1>(const Eigen::Matrix<double, 1, 1>&,
                                                  const Eigen::Matrix<double, 1, kStateCount>&,
                                                  const Eigen::Matrix<double, 1, 1>&, double);
template UpdateResult ErrorStateFilter::update<2>(const Eigen::Matrix<double, 2, 1>&,
                                                  const Eigen::Matrix<double, 2, kStateCount>&,
                                                  const Eigen::Matrix<double, 2, 2>&, double);
template UpdateResult ErrorStateFilter::update<3>(const Eigen::Matrix<double, 3, 1>&,
                                                  const Eigen::Matrix<double, 3, kStateCount>&,
                                                  const Eigen::Matrix<double, 3, 3>&, double);

}  // namespace ridanet::nav
