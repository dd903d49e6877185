// Truth motion of the R-IDA rotation table: a capsule at rest on the Earth (fixed latitude and
// height) turned by a stepper motor about one body axis.
//
// Frames: n = local level North-East-Down; b = capsule body. The base attitude C_nb0 (roll,
// pitch, azimuth, aerospace Z-Y-X: C_nb0 = Rz(az) Ry(pitch) Rx(roll)) is the capsule's attitude
// at table angle 0 ("level" = roll = pitch = 0, "tilted" otherwise). The table turns the
// capsule by theta(t) about the unit body axis a (default +z, the thesis' azimuth rotation):
//
//   C_nb(t)   = C_nb0 · R(a, theta(t))                  (R: right-handed rotation about a)
//   w_ib^b    = C_bn(t) w_ie^n + theta'(t) a,   w_ie^n = Omega [cos(lat), 0, -sin(lat)]
//   f_ib^b    = -C_bn(t) g^n,                   g^n = [0, 0, gamma(lat, h)]
//             + theta'' a x r + w_nb x (w_nb x r) + 2 (C_bn w_ie^n) x (w_nb x r)
//
// with gamma the normal gravity of nav/earth.hpp and r an optional lever arm (body frame) from
// the rotation axis to the sensor (the thesis' IMU sat on the axis: r = 0). The position never
// moves, so the transport rate is zero and w_in = w_ie exactly.
//
// Profiles are what the SCX-11 controller executes (thesis App. A): holds, continuous runs at a
// pulse rate, and moves of an integer number of 0.05625° microsteps, each with a trapezoidal
// speed ramp at the table's acceleration limit. theta(t) is the smooth ramped motion (the rotor
// inertia filters the 5 kHz microstep staircase at 281.25 °/s); microstep_count(t) is the
// controller's integer pulse position, the staircase itself.
//
// Optionally the shaft is off the commanded angle by the stepper's position error
// (nav/stepper_position_error.hpp): true angle = theta_s(t) + e(theta_s(t)), theta_s the smooth
// profile. Both the encoder (back shaft) and the IMU (on the table, forward shaft) turn with the
// true shaft. At 281.25 deg/s the error's per-step part is at 312.5 Hz, far above what the IMU
// samples at 150 Hz; a rate taken at an instant would alias it. A sampled rate sensor reports
// (near enough: it averages internally over its output interval, and the ADIS16488A and STIM300
// also give delta angles) the mean rate over its sample interval, so the simulator's samples
// use truth_over_interval(): the error's rate is its angle increment over the interval (the
// smooth profile's rate stays the instantaneous one, so nothing changes without the error).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nav/stepper_position_error.hpp"

namespace ridanet::nav {

// Stepper and driver geometry (thesis App. A: PK245M-01BA 0.9° basic step; CMD2112P
// microstep driver "can minimize the basic step to 0.05625°", i.e. 16 microsteps per step).
inline constexpr double kStepperFullStep_deg = 0.9;
inline constexpr double kStepperMicrostep_deg = 0.05625;
// The thesis' R-IDA rate (§3.1.5: 281.25 °/s for 2 minutes) = 5000 microsteps per second.
inline constexpr double kRidaRate_dps = 281.25;

struct ProfileSegment {
  enum class Kind {
    kHold,  // table still for duration_s
    kRun,   // ramp up to rate_radps, run, ramp down: lasts duration_s in total
    kMove,  // move by an integer number of microsteps at up to |rate_radps|; duration follows
  };
  Kind kind = Kind::kHold;
  double duration_s = 0.0;
  double rate_radps = 0.0;      // signed for kRun (+ = right-handed about the axis)
  std::int64_t microsteps = 0;  // signed, kMove only

  static ProfileSegment hold(double duration_s);
  static ProfileSegment run(double rate_radps, double duration_s);
  static ProfileSegment move(std::int64_t microsteps, double max_rate_radps);
};

// `cycles` reciprocating CW/CCW swings: +microsteps then -microsteps, each at up to rate.
// Returns exactly to the start angle (integer pulses each way).
std::vector<ProfileSegment> reciprocating_profile(std::int64_t microsteps_per_swing,
                                                  double max_rate_radps, int cycles,
                                                  double dwell_s = 0.0);

struct RidaTableConfig {
  double latitude_rad = 0.0;
  double height_m = 0.0;
  double roll_rad = 0.0;  // base attitude at table angle 0
  double pitch_rad = 0.0;
  double azimuth_rad = 0.0;                                    // true azimuth of body x
  Eigen::Vector3d rotation_axis_b = Eigen::Vector3d::UnitZ();  // normalised on construction
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
  // Angular acceleration limit of the ramps; 0 = instantaneous rate changes.
  double max_accel_radps2 = 0.0;
  double microstep_rad = 0.0;  // 0 = kStepperMicrostep_deg
  // The shaft's position error against the commanded angle; empty (default): none.
  StepperPositionError position_error;
};

// Everything true about the capsule at one instant.
struct TableTruth {
  double time_s = 0.0;
  double angle_rad = 0.0;            // true table angle theta (accumulated, not wrapped)
  double rate_radps = 0.0;           // theta' (truth_over_interval: its mean over the interval)
  double accel_radps2 = 0.0;         // theta''
  std::int64_t microstep_count = 0;  // controller pulse position
  Eigen::Matrix3d dcm_nb = Eigen::Matrix3d::Identity();
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // w_ib^b, what a perfect gyro reads
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // f_ib^b, what a perfect accel reads
};

// The fixed geometry of a capsule at rest on the Earth turned about one body axis: base attitude
// C_nb0, unit spin axis a (body), Earth rate w_ie^n and normal gravity at the location, lever arm.
// Shared by the R-IDA table (profile-driven theta) and nav/capsule_sensor (caller-driven theta).
struct SpinFrame {
  Eigen::Matrix3d dcm_nb0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis_b = Eigen::Vector3d::UnitZ();  // unit
  Eigen::Vector3d earth_rate_n = Eigen::Vector3d::Zero();
  double gravity_mps2 = 0.0;
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
};

// Earth rate and normal gravity at latitude / height (nav/earth.hpp), around the given attitude.
SpinFrame make_spin_frame(const Eigen::Matrix3d& dcm_nb0, const Eigen::Vector3d& axis_b,
                          double latitude_rad, double height_m,
                          const Eigen::Vector3d& lever_arm_b_m = Eigen::Vector3d::Zero());

// The truth at one instant from the spin angle theta, rate theta' and acceleration theta''
// (the formulas at the top of this file). microstep_count is left 0: it belongs to the table.
TableTruth spin_truth(const SpinFrame& frame, double time_s, double angle_rad, double rate_radps,
                      double accel_radps2);

class RidaTable {
 public:
  // Throws std::invalid_argument naming the segment index/field for negative durations, a run
  // too short for its ramps, a zero rate on a move, or a zero rotation axis.
  RidaTable(const RidaTableConfig& config, std::vector<ProfileSegment> profile);

  // The truth at an instant (with a position error: rate theta_s' (1 + e'), acceleration
  // theta_s'' (1 + e') + theta_s'^2 e'').
  TableTruth truth(double time_s) const;
  // The truth a sample at time_s of a sensor averaging over [time_s - interval_s, time_s]
  // sees: as truth(time_s), but the position error's rate is its mean over the interval and
  // its acceleration is left out (the lever-arm terms use the smooth profile's; every R-IDA
  // configuration here has the IMU on the axis). Equal to truth() without a position error.
  TableTruth truth_over_interval(double time_s, double interval_s) const;
  // Kinematics only (cheaper than truth()): the true shaft angle and instantaneous rate.
  double angle_rad(double time_s) const;
  double rate_radps(double time_s) const;
  // The commanded (smooth profile) angle, without the position error.
  double commanded_angle_rad(double time_s) const;
  std::int64_t microstep_count(double time_s) const;

  double duration_s() const { return segments_.empty() ? 0.0 : segments_.back().end_s; }
  double microstep_rad() const { return microstep_rad_; }
  const RidaTableConfig& config() const { return config_; }
  const Eigen::Matrix3d& base_dcm_nb() const { return frame_.dcm_nb0; }
  // Earth rate and gravity in n at the table's location.
  const Eigen::Vector3d& earth_rate_n() const { return frame_.earth_rate_n; }
  double gravity_mps2() const { return frame_.gravity_mps2; }
  const SpinFrame& spin_frame() const { return frame_; }

 private:
  // A trapezoid: ramp at accel for t_ramp, cruise at rate, ramp down (rate may be 0: hold).
  struct Segment {
    double start_s = 0.0;
    double end_s = 0.0;
    double start_angle_rad = 0.0;
    double rate_radps = 0.0;    // signed cruise rate
    double ramp_s = 0.0;        // duration of each ramp
    double accel_radps2 = 0.0;  // magnitude of the ramp acceleration
  };
  struct Kinematics {
    double angle, rate, accel;
  };
  Kinematics kinematics(double time_s) const;

  RidaTableConfig config_;
  double microstep_rad_ = 0.0;
  std::vector<Segment> segments_;
  SpinFrame frame_;
};

// C_nb = Rz(azimuth) Ry(pitch) Rx(roll) (Titterton & Weston 2nd ed. §3.6.3.3, NED).
Eigen::Matrix3d dcm_nb_from_roll_pitch_azimuth(double roll_rad, double pitch_rad,
                                               double azimuth_rad);

}  // namespace ridanet::nav
