// A replica of the thesis' Kalman filter loop (thesis App. C, the Matlab listing, lines 4905-5490
// of ../shared/reference/thesis-rida-zigbee-mwd.txt), kept to reproduce the thesis' *metric*, so
// that its headline numbers (R-IDA 0.9802 deg, ZUPT 1.6720 deg) can be compared like with like.
//
// What the listing computes and reports, reproduced here on purpose (slips included):
//  * the reported "azimuth error" is the filter's own state x_est(6) at the end
//    (lines 5403, 5479-5488: `errors(nav_increment) = x_est(6)`, "Estimated Azimuth Error"),
//    not an error against truth;
//  * the state starts at +1 sigma of every state (line 5131: x = sqrt(diag P)), so the azimuth
//    state starts at +2 deg;
//  * the measurement is synthetic: z = rand(3,1) * 1e-4 (line 5378), uniform on [0, 1e-4] m/s;
//  * the specific force entering F is an increment (lines 4892-4896: f/fs) in g, plus the
//    calibration bias in g (line 4908), so -[f x] is ~1/150 of what it should be;
//  * the angular increments are divided by fs twice (lines 4900-4904 and 5196-5200), so the
//    attitude R_b_l the listing uses turns by theta/fs instead of theta;
//  * the "outage" branch (lines 5366-5373) runs the first 15 s of the loop with R = 1e20;
//  * Qd = w w^T (line 5090) puts the gyro noise (0.65 deg/s used as rad/s, line 5070) on the
//    accelerometer-bias states 7-9 and the accelerometer noise on the gyro-drift states 10-12;
//  * the accelerometer-bias prior is (9.8 * 30 * 100^-3)^2 = (0.29 mm/s^2)^2 (line 5095), not
//    (30 mg)^2; the Gauss-Markov rates are -1/30 and -1/15 (lines 4950-4955).
// The printed R-IDA variant (commented out, lines 5443-5471) cannot run as printed (it grows
// the 6x12 block `oo` to 9x12 and measures rand(2,1) against a 3-row H), so both methods use the
// active listing; they differ only through their input (R_b_l turning or not).
// PHI = expm(A dt) is evaluated by its Taylor series to 4th order (|A dt| < 0.01: the remainder
// is below 1e-12); tests/nav/test_thesis_replica.cpp checks it against Eigen's expm.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace ridanet::nav {

using ThesisVector = Eigen::Matrix<double, 12, 1>;
using ThesisMatrix = Eigen::Matrix<double, 12, 12>;

struct ThesisReplicaConfig {
  double latitude_rad = 0.0;
  double sample_rate_hz = 150.0;  // App. C "fs = 150"
  // App. C line 4908: fx = (fx_nav / fs + Bias_accl_X) (1 + Sca_fact_accl_x), g units. Bias and
  // scale of the thesis' six-position calibration (Table 3.2 as printed).
  Eigen::Vector3d accel_bias_g{0.0159, 0.0053, 0.0136};
  Eigen::Vector3d accel_scale_ratio{-0.008981, -0.008983, -0.008982};
  double outage_s = 15.0;  // App. C line 5145
  std::uint64_t seed = 1;  // for rand(3,1)
};

class ThesisReplica {
 public:
  // r_b_l0: body-to-"l" (ENU, the listing's local-level frame) attitude at the loop start.
  ThesisReplica(const ThesisReplicaConfig& config, const Eigen::Matrix3d& r_b_l0);

  // One loop iteration at 150 Hz: accelerometer in g (what the listing's file holds) and the
  // true capsule angle about body z (the listing's attitude turns by it divided by fs).
  void step(const Eigen::Vector3d& accel_g, double table_angle_rad);

  // The listing's "azimuth error" x_est(6), degrees (after the last update).
  double azimuth_state_deg() const;
  const ThesisVector& x() const { return x_est_; }
  const ThesisMatrix& p_minus() const { return p_minus_; }
  long iterations() const { return k_; }

  // The listing's continuous system matrix A for a body-to-l attitude and a specific force in
  // the listing's units (exposed for the test that checks PHI against expm).
  Eigen::Matrix<double, 12, 12> system_matrix(const Eigen::Matrix3d& r_b_l,
                                              const Eigen::Vector3d& f_b) const;
  static ThesisMatrix transition_taylor(const ThesisMatrix& a_dt);

 private:
  ThesisReplicaConfig config_;
  Eigen::Matrix3d r_b_l0_;
  ThesisMatrix qd_;
  ThesisMatrix p_minus_;
  ThesisVector x_prior_;
  ThesisVector x_est_;
  Eigen::Vector3d z_k_ = Eigen::Vector3d::Zero();
  long k_ = 0;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
};

}  // namespace ridanet::nav
