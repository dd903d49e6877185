#include "nav/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

#include "nav/attitude.hpp"
#include "nav/earth.hpp"
#include "nav/encoder_model.hpp"
#include "nav/imu_simulator.hpp"
#include "nav/magnetometer_residuals.hpp"
#include "nav/thesis_replica.hpp"

namespace ridanet::nav {
namespace {

constexpr double kFoldCorrelationTime_s = 20.0;

void summarise(MethodSummary& s) {
  const auto n = static_cast<double>(s.azimuth_error_deg.size());
  double sum = 0.0, sum_abs = 0.0, sum_sq = 0.0, sum_sigma = 0.0, sum_nees = 0.0;
  for (std::size_t i = 0; i < s.azimuth_error_deg.size(); ++i) {
    const double e = s.azimuth_error_deg[i];
    sum += e;
    sum_abs += std::abs(e);
    sum_sq += e * e;
    sum_sigma += s.azimuth_sigma_deg[i];
    sum_nees += (e * e) / (s.azimuth_sigma_deg[i] * s.azimuth_sigma_deg[i]);
  }
  s.mean_abs_error_deg = sum_abs / n;
  s.rms_error_deg = std::sqrt(sum_sq / n);
  const double mean = sum / n;
  s.std_error_deg = n > 1 ? std::sqrt(std::max(0.0, (sum_sq - n * mean * mean) / (n - 1))) : 0.0;
  s.mean_sigma_deg = sum_sigma / n;
  s.mean_nees_azimuth = sum_nees / n;
  double t = 0.0;
  for (const double v : s.thesis_metric_runs_deg) t += v;
  s.thesis_metric_deg = s.thesis_metric_runs_deg.empty()
                            ? 0.0
                            : t / static_cast<double>(s.thesis_metric_runs_deg.size());
}

}  // namespace

FilterNoise filter_noise_for(const ImuErrorParams& e, double dt, bool spins) {
  FilterNoise n;
  auto white = [dt](const TriadErrorParams& t) {
    return std::sqrt(t.white_noise_density * t.white_noise_density + t.lsb * t.lsb / 12.0 * dt);
  };
  // A drift as short as the aiding's time scales (0.1-10 s) is neither white nor a bias: it
  // gets its own Gauss-Markov states, with the unit's sigma and tau.
  auto short_drift = [](const TriadErrorParams& t) {
    return t.gauss_markov_sigma > 0.0 && t.gauss_markov_correlation_time_s > 0.0 &&
           t.gauss_markov_correlation_time_s < kFoldCorrelationTime_s;
  };
  if (short_drift(e.gyro)) {
    n.gyro_drift_sigma_radps = e.gyro.gauss_markov_sigma;
    n.gyro_drift_tau_s = e.gyro.gauss_markov_correlation_time_s;
  }
  if (short_drift(e.accel)) {
    n.accel_drift_sigma_mps2 = e.accel.gauss_markov_sigma;
    n.accel_drift_tau_s = e.accel.gauss_markov_correlation_time_s;
  }
  auto walk = [](const TriadErrorParams& t) {
    if (t.gauss_markov_sigma > 0.0 && t.gauss_markov_correlation_time_s >= kFoldCorrelationTime_s) {
      return t.gauss_markov_sigma * std::sqrt(2.0 / t.gauss_markov_correlation_time_s);
    }
    return 0.0;
  };
  n.gyro_arw_rad_per_sqrt_s = white(e.gyro);
  n.accel_vrw_mps_per_sqrt_s = white(e.accel);
  n.gyro_bias_rw_radps_per_sqrt_s = walk(e.gyro);
  n.accel_bias_rw_mps2_per_sqrt_s = walk(e.accel);
  n.gyro_cross_axis_sigma_rad = e.gyro.misalignment_sigma_rad;
  // A long drift that is the whole of an axis' bias (no turn-on spread, no fixed bias; on x/y
  // also no misalignment, which spin turns into a constant bias): modelled as the Gauss-Markov
  // process it is, not as a random walk (STIM300: the data sheet gives a bias range, not a
  // repeatability, so its bias is the 0.5 deg/h instability alone).
  const TriadErrorParams& g = e.gyro;
  if (g.gauss_markov_sigma > 0.0 && g.gauss_markov_correlation_time_s >= kFoldCorrelationTime_s &&
      g.bias_turn_on_sigma == 0.0) {
    n.gyro_bias_sigma_radps = g.gauss_markov_sigma;
    n.gyro_bias_tau_s = g.gauss_markov_correlation_time_s;
    for (int k = 0; k < 3; ++k) {
      const bool constant_part =
          g.bias(k) != 0.0 || (spins && k < 2 && g.misalignment_sigma_rad > 0.0);
      n.gyro_gauss_markov_axes(k) = constant_part ? 0.0 : 1.0;
    }
  } else {
    n.gyro_gauss_markov_axes.setZero();
  }
  return n;
}

InitialSigma initial_sigma_for(const ImuErrorParams& e, double azimuth_sigma_rad) {
  InitialSigma s;  // thesis Table 2.1
  s.azimuth_rad = azimuth_sigma_rad;
  auto bias = [](const TriadErrorParams& t) {
    const double gm =
        t.gauss_markov_correlation_time_s >= kFoldCorrelationTime_s ? t.gauss_markov_sigma : 0.0;
    return std::sqrt(t.bias_turn_on_sigma * t.bias_turn_on_sigma + gm * gm +
                     t.bias.squaredNorm() / 3.0);
  };
  // The sensor's own spread where the error model has one, Table 2.1 only where it has none: a
  // prior far wider than the sensor leaves states the stop cannot separate (spin-axis bias and
  // scale at one constant rate) at their prior, with a NEES of (true spread / prior)^2 << 1.
  auto own = [](double sensor, double table) { return sensor > 0.0 ? sensor : table; };
  s.gyro_bias_radps = own(bias(e.gyro), s.gyro_bias_radps);
  // At rest the accelerometers read gravity through their scale factor (z) and misalignment
  // (x/y): an effective bias of up to g max(scale, misalignment) the filter must allow for.
  const double g_cross = units::kStandardGravity_mps2 *
                         std::max(e.accel.misalignment_sigma_rad, e.accel.scale_factor_sigma);
  s.accel_bias_mps2 = own(std::hypot(bias(e.accel), g_cross), s.accel_bias_mps2);
  s.gyro_scale_z =
      own(std::hypot(e.gyro.scale_factor_sigma, std::abs(e.gyro.scale_factor.z())), s.gyro_scale_z);
  return s;
}

double effective_arw_rad_per_sqrt_s(const FilterNoise& n) {
  // Over a stop much longer than tau the drift's integral is a random walk of density^2
  // 2 sigma^2 tau (docs/nav-results.md, nav-trust section 5).
  const double d = n.has_gyro_drift() ? n.gyro_drift_sigma_radps : 0.0;
  const double tau = n.has_gyro_drift() ? n.gyro_drift_tau_s : 0.0;
  return std::sqrt(n.gyro_arw_rad_per_sqrt_s * n.gyro_arw_rad_per_sqrt_s + 2.0 * d * d * tau);
}

double gyrocompass_azimuth_bound_rad(double arw, double lat, double stop_s) {
  return arw / (earth::kRotationRate_radps * std::cos(lat) * std::sqrt(stop_s));
}

double combine_with_prior_rad(double bound, double prior) {
  return 1.0 / std::sqrt(1.0 / (prior * prior) + 1.0 / (bound * bound));
}

namespace {

// Seed stream of the diagnostic white encoder reading (MonteCarloConfig::EncoderReading): its
// own, so the other draws stay paired with the truncating runs.
constexpr std::uint64_t kEncoderReadingSeedStream = 0xE7C;
// Seed stream of the table's stepper position error (MonteCarloConfig::TablePositionError).
constexpr std::uint64_t kTablePositionErrorSeedStream = 0x57E9;

// The sensor error each bias state stands for at this instant: turn-on bias, the Gauss-Markov
// drift where the filter models it as a bias (tau >= kFoldCorrelationTime_s; shorter drifts
// are in its white noise), and what scale factor and misalignment make of the current input
// (the filter has no states for them, except the spin-axis gyro's scale factor).
Eigen::Vector3d effective_bias(const RealisedTriadErrors& r, const Eigen::Vector3d& drift,
                               const TriadErrorParams& p, const Eigen::Vector3d& input) {
  Eigen::Vector3d b = r.bias + r.scale_misalignment * input;
  if (p.gauss_markov_sigma > 0.0 && p.gauss_markov_correlation_time_s >= kFoldCorrelationTime_s) {
    b += drift;
  }
  return b;
}

// NED -> the thesis listing's ENU "l" frame.
Eigen::Matrix3d enu_from_ned() {
  Eigen::Matrix3d t;
  t << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return t;
}

}  // namespace

MonteCarloResult run_thesis_monte_carlo(const MonteCarloConfig& mc) {
  if (mc.runs < 1) throw std::invalid_argument("monte carlo: runs must be >= 1");
  if (!(mc.rotate_s > 0.0)) throw std::invalid_argument("monte carlo: rotate_s must be > 0");
  if (!std::isfinite(mc.rida_rate_dps) || mc.rida_rate_dps == 0.0) {
    throw std::invalid_argument("monte carlo: rida_rate_dps must be finite and non-zero");
  }
  if (!(std::abs(mc.table_roll_deg) < 90.0) || !(std::abs(mc.table_pitch_deg) < 90.0)) {
    throw std::invalid_argument(
        "monte carlo: table_roll_deg and table_pitch_deg must be within (-90, 90) deg");
  }
  MonteCarloResult out;
  out.imu = mc.preset.name;
  out.runs = mc.runs;
  out.seed = mc.seed;
  const double dt = 1.0 / kThesisSampleRate_hz;
  ImuErrorParams params = imu_error_params(mc.preset, CalibrationState::kCalibrated);
  // The filter's spin-axis scale prior falls back to thesis Table 3.4's order (1 %) when the
  // preset has no scale spread (Memsense calibrated, ADIS16488A: residual not specified). A
  // truth of exactly 0 against that prior leaves the state where nothing excites it (a ZUPT
  // stop) at NEES 0 -- the prior is then never tested. The truth side is the wrong one: no
  // unit's residual scale is exactly known, so the unit draws it from the stated prior.
  const bool scale_unspecified =
      params.gyro.scale_factor_sigma == 0.0 && params.gyro.scale_factor.isZero(0.0);

  NavigatorConfig base;
  base.lat_rad = kThesisLabLatitude_deg * kDegToRad;
  base.lon_rad = kThesisLabLongitude_deg * kDegToRad;
  base.height_m = kThesisLabHeight_m;
  base.declination_rad = kThesisDeclination_deg * kDegToRad;
  base.alignment_s = mc.static_s;
  base.update_interval_s = mc.update_interval_s;
  base.outages = {mc.outage};
  base.noise = filter_noise_for(params, dt);
  base.sigma0 = initial_sigma_for(params, mc.initial_azimuth_sigma_deg * kDegToRad);
  if (mc.scale_from_prior && scale_unspecified) {
    // All three axes (the draw count is the same either way, so the other draws stay paired);
    // on x/y the scale only multiplies the Earth rate, and is scored in the effective bias.
    params.gyro.scale_factor_sigma = base.sigma0.gyro_scale_z;
  }
  base.nominal_dt_s = dt;
  base.linearize_at_rest = mc.linearize_at_rest;
  base.first_estimate_attitude = mc.first_estimate_attitude;
  base.zupt_sigma_mps = mc.zupt_sigma_mps;

  out.gyro_arw_rad_per_sqrt_s = effective_arw_rad_per_sqrt_s(base.noise);
  const double bound =
      gyrocompass_azimuth_bound_rad(out.gyro_arw_rad_per_sqrt_s, base.lat_rad, mc.rotate_s);
  out.azimuth_bound_deg = bound * kRadToDeg;
  out.azimuth_bound_with_prior_deg =
      combine_with_prior_rad(bound, base.sigma0.azimuth_rad) * kRadToDeg;
  out.nees_band = nees_band_95(mc.runs);

  // The listing's loop starts at sample (2 * 60 + 1) * 150 (1-based), i.e. 1 s into the stop.
  const auto replica_start =
      static_cast<std::size_t>(std::llround((mc.static_s + 1.0) * kThesisSampleRate_hz) - 1);

  std::mt19937_64 heading_rng(derive_seed(mc.seed, 0xA21D));
  std::normal_distribution<double> n01;
  for (int run = 0; run < mc.runs; ++run) {
    const std::uint64_t seed = derive_seed(mc.seed, static_cast<std::uint64_t>(run) + 1);
    const double heading_error_rad = mc.initial_azimuth_sigma_deg * kDegToRad * n01(heading_rng);
    const bool replica = run < mc.thesis_metric_runs;
    for (const AidingMethod method : {AidingMethod::kRida, AidingMethod::kZupt}) {
      ImuSimulationConfig sim = thesis_experiment_config(
          mc.preset, seed, mc.table_roll_deg * kDegToRad, mc.table_pitch_deg * kDegToRad);
      sim.errors = params;
      sim.table.azimuth_rad = mc.azimuth_deg * kDegToRad;
      if (mc.table_position_error == MonteCarloConfig::TablePositionError::kStepper) {
        // One motor per unit: the same error under both methods (the ZUPT table holds at the
        // commanded 0, where the error is 0 by definition).
        sim.table.position_error =
            StepperPositionError::draw(derive_seed(seed, kTablePositionErrorSeedStream));
      }
      if (method == AidingMethod::kRida) {
        sim.profile = {ProfileSegment::hold(mc.static_s),
                       ProfileSegment::run(mc.rida_rate_dps * kDegToRad, mc.rotate_s)};
      } else {
        sim.profile = {ProfileSegment::hold(mc.static_s + mc.rotate_s)};
      }
      NavigatorConfig cfg = base;
      cfg.method = method;
      // Without rotation the gyro misalignment never becomes a constant x/y bias.
      if (method == AidingMethod::kZupt) cfg.noise = filter_noise_for(params, dt, false);
      cfg.initial_azimuth_rad = mc.azimuth_deg * kDegToRad + heading_error_rad;
      const bool with_mag = mc.magnetometer_heading && method == AidingMethod::kRida;
      if (with_mag) {
        MagnetometerConfig& mag = *sim.magnetometer;
        std::mt19937_64 mag_rng(derive_seed(seed, kMagnetometerSeedStream));
        std::normal_distribution<double> mag_n;  // own distribution: keeps the heading draws paired
        // The capsule's magnetometer: raw hard iron and the ISCWSA residuals
        // (nav/magnetometer_residuals.hpp).
        draw_magnetometer_residuals(mag.params, SurveySensorSigma{}, kRawHardIron_ut, mag_rng,
                                    mag_n);
        // The thesis gives no Memsense magnetometer noise: the ADIS16488A's stands in.
        if (!(mag.params.noise_ut > 0.0)) {
          const ImuPreset adis = adis16488a_preset();
          mag.params.noise_ut = adis.mag_noise_ut;
          mag.params.lsb_ut = adis.mag_lsb_ut;
        }
        const FieldElements truth = field_elements(mag.field_ned_ut);
        MagnetometerAiding aid;
        aid.reference.sigma =
            reference_sigma(mc.mag_reference, truth.total_ut * std::cos(truth.dip_rad));
        aid.reference.field.total_ut =
            truth.total_ut + aid.reference.sigma.total_ut * mag_n(mag_rng);
        aid.reference.field.dip_rad = truth.dip_rad + aid.reference.sigma.dip_rad * mag_n(mag_rng);
        aid.reference.field.declination_rad =
            truth.declination_rad + aid.reference.sigma.declination_rad * mag_n(mag_rng);
        aid.sensor.noise_ut = mag.params.noise_ut;
        aid.survey_s = std::max(2.0, std::min(60.0, mc.rotate_s - 20.0));
        cfg.magnetometer = aid;
        out.mag_declination_sigma_deg = aid.reference.sigma.declination_rad * kRadToDeg;
      }
      std::mt19937_64 zupt_rng(derive_seed(seed, method == AidingMethod::kRida ? 0x2A7 : 0x2A8));
      std::normal_distribution<double> zupt_n(0.0, cfg.zupt_sigma_mps);
      if (mc.zupt_residual_motion) {
        cfg.zupt_residual_velocity = [&zupt_rng, &zupt_n] {
          return Eigen::Vector3d(zupt_n(zupt_rng), zupt_n(zupt_rng), zupt_n(zupt_rng));
        };
      }
      cfg.track_reference_tilt = mc.track_reference_tilt;
      const bool white_reading = method == AidingMethod::kRida &&
                                 mc.encoder_reading == MonteCarloConfig::EncoderReading::kWhite;
      std::mt19937_64 reading_rng(derive_seed(seed, kEncoderReadingSeedStream));
      std::uniform_real_distribution<double> reading_n(-0.5, 0.5);
      const double count_rad = 2.0 * kPi / kEncoderCountsPerRev;
      Navigator nav(cfg);
      ImuSimulator simulator(sim);
      std::optional<ThesisReplica> thesis;
      ThesisReplicaConfig tc;
      tc.latitude_rad = base.lat_rad;
      tc.sample_rate_hz = kThesisSampleRate_hz;
      tc.outage_s = mc.outage.end_s - mc.outage.start_s;
      tc.seed = derive_seed(seed, method == AidingMethod::kRida ? 0x7E51 : 0x7E52);
      // The filter's x and P refer to its last epoch (P is propagated at epochs only), so the
      // run is scored there, against the truth and the sensor's errors at that sample; scoring
      // the samples after it (up to one epoch of unpropagated accelerometer noise in the
      // velocity) would mix two instants.
      const ImuErrorModel& em = simulator.error_model();
      struct Scored {
        StateVector e = StateVector::Zero();
        StateVector x = StateVector::Zero();
        StateMatrix p = StateMatrix::Zero();
        NavOutput o;
        double azimuth_error_rad = 0.0;
      } scored, s_start;
      bool epoch = false;
      int epochs = 0;
      nav.on_epoch = [&epoch, &epochs](const NavOutput&) {
        epoch = true;
        ++epochs;
      };
      auto score = [&](const TableTruth& truth) {
        Scored r;
        r.o = nav.output();
        r.azimuth_error_rad =
            wrap_pi(r.o.attitude.azimuth_rad - euler_from_dcm(truth.dcm_nb).azimuth_rad);
        // Full error state against truth (estimate - truth for v and eps; truth - estimate for
        // the sensor errors, the sign the filter's states carry).
        r.e.segment<3>(kVelocity) = r.o.vel_ned_mps;
        const Eigen::Quaterniond q_est = nav.state().q_nb;
        r.e.segment<3>(kAttitude) = rotvec_from_quat(q_est * truth.q_nb.conjugate());
        r.e.segment<3>(kAccelBias) =
            effective_bias(em.accel_errors(), em.accel_drift(), params.accel, truth.accel_mps2) -
            r.o.accel_bias_mps2;
        Eigen::Vector3d gyro_eff =
            effective_bias(em.gyro_errors(), em.gyro_drift(), params.gyro, truth.gyro_radps);
        const double scale_z = em.gyro_errors().scale_misalignment(2, 2);
        gyro_eff.z() -= scale_z * truth.gyro_radps.z();  // carried by the scale-factor state
        r.e.segment<3>(kGyroBias) = gyro_eff - r.o.gyro_bias_radps;
        r.e(kGyroScaleZ) = scale_z - r.o.gyro_scale_z;
        // The drift states against the simulator's own drift (used where the filter has them:
        // the short drifts, which effective_bias leaves out).
        r.e.segment<3>(kAccelDrift) = em.accel_drift() - r.o.accel_drift_mps2;
        r.e.segment<3>(kGyroDrift) = em.gyro_drift() - r.o.gyro_drift_radps;
        if (nav.encoder_reference().established()) {
          const Eigen::Quaterniond q_h_true =
              truth.q_nb *
              Eigen::Quaterniond(Eigen::AngleAxisd(-truth.angle_rad, Eigen::Vector3d::UnitZ()));
          // The reference's error in the axes its states are taken along.
          const Eigen::Vector3d e_ref =
              nav.encoder_reference().reference_axes_ned().transpose() *
              rotvec_from_quat(nav.encoder_reference().reference_q_nh() * q_h_true.conjugate());
          r.e(kReferenceTilt) = e_ref.x();
          r.e(kReferenceTilt + 1) = e_ref.y();
          r.e(kSpinReference) = e_ref.z();
        }
        r.x = nav.filter().x();
        r.p = nav.filter().p();
        return r;
      };
      while (!simulator.done()) {
        const std::size_t index = simulator.next_index();
        const ImuSimulationStep step = simulator.next();
        epoch = false;
        if (white_reading) {
          nav.push(step.measurement, step.truth.angle_rad + count_rad * reading_n(reading_rng));
        } else {
          nav.push(step.measurement, step.encoder.angle_rad);
        }
        if (epoch) scored = score(step.truth);
        // Epoch 1 is the alignment's own; epoch 2 the stop's first propagated one.
        if (epoch && epochs == 2) s_start = scored;
        if (replica && index >= replica_start && nav.aligned()) {
          if (!thesis) {
            thesis.emplace(tc, enu_from_ned() * nav.state().q_nb.toRotationMatrix());
          }
          thesis->step(step.measurement.accel_mps2 / units::kStandardGravity_mps2,
                       step.truth.angle_rad);
        }
      }
      const NavOutput& o = scored.o;
      MethodSummary& s = method == AidingMethod::kRida ? out.rida : out.zupt;
      s.azimuth_error_deg.push_back(scored.azimuth_error_rad * kRadToDeg);
      s.azimuth_sigma_deg.push_back(o.attitude_sigma_rad.z() * kRadToDeg);
      if (thesis) s.thesis_metric_runs_deg.push_back(thesis->azimuth_state_deg());
      if (with_mag && nav.last_survey()) {
        const MagneticSurveyResult& sv = *nav.last_survey();
        ++out.mag_surveys;
        out.mag_surveys_applied += sv.applied ? 1 : 0;
        out.mag_surveys_failed_qc += sv.quality.passed() ? 0 : 1;
        out.mag_heading_sigma_deg += sv.heading.sigma_rad * kRadToDeg;
        out.mag_tilt_share_deg +=
            std::abs(sv.heading.h_attitude.x()) * o.attitude_sigma_rad.x() * kRadToDeg;
      }
      s.nees.add(scored.e - scored.x, scored.p);
      s.nees_start.add(s_start.e - s_start.x, s_start.p);
    }
    if (mc.progress) mc.progress(run + 1, mc.runs);
  }
  summarise(out.rida);
  summarise(out.zupt);
  if (out.mag_surveys > 0) {
    out.mag_heading_sigma_deg /= out.mag_surveys;
    out.mag_tilt_share_deg /= out.mag_surveys;
  }
  return out;
}

}  // namespace ridanet::nav
