// ridanet-capsule: the IMU capsule at the bottom-hole assembly. At 150 Hz of model time it
// samples its sensor (nav/ presets: memsense, adis16488a, stim300) spun by the motor whose
// encoder it reads (bha/encoder), logs every raw sample and every output sample to its "SD
// card" (RUN_DIR/capsule.sdlog), publishes the output samples (delta-theta / delta-v increments
// at the radio rate) on bha/imu and its true attitude on sim/truth (instrumentation, out of
// band). Asked on bha/backfill_request, it re-sends logged samples at a bounded rate.
// --motion static (default): the capsule moves only with the motor's shaft. --motion drilling:
// the drill string also turns it at --rpm about the hole axis and shakes it (--vibration, the
// levels and their sources in nav/drilling_motion.hpp), from --drill-start-s to --drill-stop-s.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <deque>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <set>

#include "bha/capsule_engine.hpp"
#include "bha/imu_flags.hpp"
#include "bha/sample_log.hpp"
#include "nav/attitude.hpp"
#include "nav/drilling_motion.hpp"
#include "nav/hole_direction.hpp"
#include "nav/imu_error_model.hpp"
#include "nav/imu_preset.hpp"
#include "nav/imu_simulator.hpp"
#include "nav/magnetometer_model.hpp"
#include "nav/magnetometer_residuals.hpp"
#include "nav/record_reader.hpp"
#include "relay/scenario.hpp"
#include "services/kit/drilling_plan_options.hpp"
#include "services/kit/endpoints.hpp"
#include "services/kit/service_run.hpp"

using namespace ridanet;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// How far behind model time the capsule samples, so the motor's encoder sample for the same
// instant has arrived (the capsule sits on the shaft; in the simulation the shaft's state comes
// over DDS). It delays publication only; sample times are the instants themselves.
constexpr int64_t kEncoderWait_ns = 20'000'000;
// With no encoder sample this long after an instant, the motor is taken as stopped where it
// last was (a capsule without a motor process, or a dead motor).
constexpr int64_t kMotorSilent_ns = 250'000'000;

struct Options {
  kit::ServiceOptions service;
  std::string run_dir = ".";
  std::string imu = "memsense";
  uint32_t capsule_id = 1;
  uint32_t motor_id = 1;
  double output_rate_hz = 5.0;
  std::string encoding = "adis16488a-32";
  uint64_t seed = 1;
  double lat_deg = nav::kThesisLabLatitude_deg;
  double lon_deg = nav::kThesisLabLongitude_deg;
  double height_m = nav::kThesisLabHeight_m;
  double declination_deg = nav::kThesisDeclination_deg;
  std::string magnetometer_residuals = "iscwsa";
  double roll_deg = 0.0, pitch_deg = 0.0, azimuth_deg = nav::kThesisAzimuth_deg;
  double backfill_per_output = 2.0;  // re-sent samples per output interval, at most
  std::string record;                // replay this recorded file instead of the sensor model
  std::string record_format = "auto";
  // Hole direction (replaces roll / pitch / azimuth when given): body z down the hole.
  std::optional<double> inclination_deg, hole_azimuth_deg;
  double toolface_deg = 0.0;
  std::string motion = "static";
  double rpm = 60.0;
  std::string vibration = "mild";
  double drill_start_s = 0.0;
  double drill_stop_s = std::numeric_limits<double>::infinity();
  double drill_ramp_s = 5.0;
  std::optional<double> stick_slip, axial_g, lateral_g;  // override the level's figures
  kit::DrillingPlanOptions plan;  // --well: drill a well path (the string's figures from above)
};

// The shaft's spin at model time t from the encoder samples around it.
class SpinHistory {
 public:
  void add(const EncoderSample& e) {
    std::lock_guard lk(mu_);
    if (!h_.empty() && e.sample_time_ns <= h_.back().sample_time_ns) return;
    h_.push_back(e);
    while (h_.size() > 1024) h_.pop_front();
  }
  // nullopt while the sample for t may still come.
  std::optional<nav::SpinSample> at(uint64_t t_ns, uint64_t model_now_ns) const {
    std::lock_guard lk(mu_);
    if (h_.empty() || h_.back().sample_time_ns < t_ns) {
      if (model_now_ns < t_ns + static_cast<uint64_t>(kMotorSilent_ns)) return std::nullopt;
      nav::SpinSample s;  // the motor is silent: it stays where it was
      if (!h_.empty()) s.angle_rad = h_.back().angle_rad;
      return s;
    }
    std::size_t i = h_.size() - 1;
    while (i > 0 && h_[i - 1].sample_time_ns >= t_ns) --i;
    const auto& b = h_[i];
    if (i == 0 || b.sample_time_ns == t_ns) {
      nav::SpinSample s{b.angle_rad, b.rate_radps, 0.0};
      if (i > 0) s.accel_radps2 = accel(h_[i - 1], b);
      return s;
    }
    const auto& a = h_[i - 1];
    const double f = static_cast<double>(t_ns - a.sample_time_ns) /
                     static_cast<double>(b.sample_time_ns - a.sample_time_ns);
    return nav::SpinSample{a.angle_rad + f * (b.angle_rad - a.angle_rad),
                           a.rate_radps + f * (b.rate_radps - a.rate_radps), accel(a, b)};
  }

 private:
  static double accel(const EncoderSample& a, const EncoderSample& b) {
    const double dt = static_cast<double>(b.sample_time_ns - a.sample_time_ns) * 1e-9;
    return dt > 0 ? (b.rate_radps - a.rate_radps) / dt : 0.0;
  }
  mutable std::mutex mu_;
  std::deque<EncoderSample> h_;
};

bha::CapsuleEngineConfig engine_config(const Options& o, const relay::PacketFormat& format) {
  bha::CapsuleEngineConfig c;
  c.capsule_id = o.capsule_id;
  c.output_rate_hz = o.output_rate_hz;
  c.radio_format = format;
  auto& s = c.sensor;
  s.preset = nav::imu_preset_by_name(o.imu);
  s.sample_rate_hz = nav::kThesisSampleRate_hz;
  s.latitude_rad = o.lat_deg * kDeg;
  s.height_m = o.height_m;
  if (o.inclination_deg || o.hole_azimuth_deg) {
    s.base_dcm_nb = nav::dcm_nb_from_inclination_azimuth_toolface(
        o.inclination_deg.value_or(0.0) * kDeg, o.hole_azimuth_deg.value_or(0.0) * kDeg,
        o.toolface_deg * kDeg);
  } else {
    s.base_dcm_nb = nav::dcm_nb_from_roll_pitch_azimuth(o.roll_deg * kDeg, o.pitch_deg * kDeg,
                                                        o.azimuth_deg * kDeg);
  }
  nav::DrillingMotionParams d;
  d.rpm = o.rpm;
  d.start_s = o.drill_start_s;
  d.stop_s = o.drill_stop_s;
  d.ramp_s = o.drill_ramp_s;
  d = nav::drilling_vibration(o.vibration, d);
  if (o.stick_slip) d.torsional_fraction = *o.stick_slip;
  if (o.axial_g) d.axial_mps2 = *o.axial_g * nav::kStandardGravity_mps2;
  if (o.lateral_g) d.lateral_mps2 = *o.lateral_g * nav::kStandardGravity_mps2;
  if (!o.plan.well.empty()) {
    // The plan's truth replaces the fixed base attitude and the single drilling window.
    s.plan = kit::make_drilling_plan(o.plan, d, s.latitude_rad, o.lon_deg * kDeg, o.height_m);
  } else if (o.motion == "drilling") {
    nav::DrillingMotion check(d);  // bad figures fail here, at start, naming the field
    s.drilling = d;
  }
  s.seed = o.seed;
  // The lab's field: IGRF-13 dipole intensity and dip, the thesis' declination (§3.1.4).
  nav::MagnetometerConfig mag;
  mag.field_ned_ut = nav::site_field_ned_ut(s.latitude_rad, o.lon_deg * kDeg, o.height_m,
                                            o.declination_deg * kDeg);
  mag.params.noise_ut = s.preset.mag_noise_ut;
  mag.params.lsb_ut = s.preset.mag_lsb_ut;
  // A calibrated tool's residuals, which the navigator's alignment budget claims
  // (nav/magnetometer_residuals.hpp); "none": a perfect magnetometer but for its noise.
  if (o.magnetometer_residuals == "iscwsa") {
    std::mt19937_64 rng(nav::derive_seed(o.seed, nav::kMagnetometerSeedStream));
    std::normal_distribution<double> n;
    const nav::SurveySensorSigma iscwsa;
    nav::draw_magnetometer_residuals(mag.params, iscwsa, iscwsa.bias_ut, rng, n);
  }
  s.magnetometer = mag;
  return c;
}

int run(const Options& o, kit::ServiceRun& svc) {
  const auto enc = relay::parse_sample_encoding(o.encoding);
  if (!enc) {
    fmt::print(stderr,
               "ridanet-capsule: --encoding '{}': use adis16488a-16, adis16488a-32 or float32\n",
               o.encoding);
    return 2;
  }
  const relay::PacketFormat format{*enc, true};
  const auto log_path = (std::filesystem::path(o.run_dir) / bha::kCapsuleLogName).string();
  bha::SampleLogWriter log(log_path);
  if (const auto& rep = log.open_report(); rep.cut)
    fmt::print(stderr, "ridanet-capsule: {}: cut {} bytes at offset {} ({}; kept {} records)\n",
               log_path, rep.cut->bytes, rep.cut->offset, rep.cut->reason, rep.records_kept);
  // Resume after the last output sample the card holds (a restart after kill -9).
  std::optional<uint32_t> last;
  bha::SampleLogReader(log_path).visit(
      {[&](const ImuSample& s, uint64_t) { last = std::max(last.value_or(0), s.sequence_number); },
       {},
       {}});
  const uint32_t first_sequence = last ? *last + 1 : 0;
  if (last) fmt::print(stderr, "ridanet-capsule: resuming after logged sample {}\n", *last);
  auto config = engine_config(o, format);
  // A recorded file replaces the sensor model: its samples play at their own rate from the
  // run's start, whatever the motor does (the file holds the motion that was recorded).
  std::optional<nav::ImuRecord> record;
  if (!o.record.empty()) {
    nav::RecordOptions ro;
    ro.format = o.record_format == "thesis"    ? nav::RecordFormat::kThesis
                : o.record_format == "ridanet" ? nav::RecordFormat::kRidanet
                                               : nav::RecordFormat::kAuto;
    record = nav::read_imu_record(o.record, ro);
    if (record->samples.size() < 2)
      throw std::invalid_argument("--record " + o.record + ": fewer than two samples");
    const auto& s = record->samples;
    const double rate = record->metadata.sample_rate_hz.value_or(
        static_cast<double>(s.size() - 1) / (s.back().time_s - s.front().time_s));
    config.sensor.sample_rate_hz = rate;
    fmt::print(stderr, "ridanet-capsule: replaying {} ({} samples at {:.3f} Hz, {:.1f} s)\n",
               o.record, s.size(), rate, static_cast<double>(s.size()) / rate);
  }
  bha::CapsuleEngine engine(config, first_sequence);

  auto& p = svc.participant();
  SpinHistory spin;
  std::mutex mu;
  std::deque<BackfillRequest> requests;
  bus::Reader<EncoderSample>::Handlers he;
  he.on_data = [&](const EncoderSample& e, const bus::SampleInfo&) {
    if (e.motor_id != o.motor_id) return;
    spin.add(e);
    svc.wake();
  };
  auto encoder_in = kit::open_reader(p, topics::bha_encoder, std::move(he));
  bus::Reader<BackfillRequest>::Handlers hb;
  hb.on_data = [&](const BackfillRequest& r, const bus::SampleInfo&) {
    if (r.capsule_id != o.capsule_id) return;
    {
      std::lock_guard lk(mu);
      requests.push_back(r);
    }
    svc.wake();
  };
  auto backfill_in = kit::open_reader(p, topics::bha_backfill, std::move(hb));
  auto imu_out = kit::open_writer(p, topics::bha_imu);
  auto truth_out = kit::open_writer(p, topics::truth);

  const auto clock = svc.wait_for_start();
  if (!clock) return 0;
  // Resume on the output grid at the first instant not yet past.
  engine.start_at_instant(
      engine.first_instant_at_or_after(static_cast<uint64_t>(std::max<int64_t>(0, clock->now()))));
  const double output_interval_s = 1.0 / o.output_rate_hz;
  std::deque<ImuSample> resend;
  std::set<uint32_t> queued;  // sequences in `resend`
  int64_t next_resend_model = 0;
  uint64_t outputs = 0, raws = 0, resent = 0;
  while (!svc.stopping()) {
    const int64_t now = clock->now();
    for (;;) {
      const uint64_t t = engine.next_instant_ns();
      if (static_cast<int64_t>(t) > now - kEncoderWait_ns) break;
      std::optional<bha::CapsuleStep> stepped;
      if (record) {
        const auto k = engine.next_instant();
        if (k >= record->samples.size()) break;  // the record has ended: nothing more to send
        stepped = engine.step_recorded(record->samples[k]);
      } else {
        const auto s = spin.at(t, static_cast<uint64_t>(now));
        if (!s) break;
        stepped = engine.step(*s);
      }
      const auto& step = *stepped;
      log.append(step.raw);
      ++raws;
      if (!step.output) continue;
      log.append(*step.output);
      imu_out.write(*step.output);
      ++outputs;
      if (record) continue;  // no truth for a recorded file
      const auto e = nav::euler_from_quat(step.truth.q_nb);
      Truth tr;
      tr.capsule_id = o.capsule_id;
      tr.time_ns = step.output->sample_time_ns;
      tr.roll_rad = e.roll_rad;
      tr.pitch_rad = e.pitch_rad;
      tr.azimuth_rad = e.azimuth_rad;
      tr.spin_angle_rad = step.truth.angle_rad;
      tr.spin_rate_radps = step.truth.rate_radps;
      truth_out.write(tr);
    }
    {
      std::lock_guard lk(mu);
      while (!requests.empty()) {
        const auto r = requests.front();
        requests.pop_front();
        // A range asked again while its first answer is still queued is not queued twice.
        std::size_t already = 0;
        for (auto s : log.output_samples(r.first_sequence, r.last_sequence)) {
          if (!queued.insert(s.sequence_number).second) {
            ++already;
            continue;
          }
          s.flags |= bha::kImuFlagBackfill;
          resend.push_back(s);
        }
        fmt::print(stderr,
                   "ridanet-capsule: backfill request {}: samples {}-{}, {} queued ({} were "
                   "already)\n",
                   r.request_id, r.first_sequence, r.last_sequence, resend.size(), already);
      }
    }
    // Re-sent samples go out at a bounded rate beside the live stream.
    if (!resend.empty() && now >= next_resend_model) {
      const auto n = static_cast<std::size_t>(std::max(1.0, o.backfill_per_output));
      for (std::size_t i = 0; i < n && !resend.empty(); ++i) {
        imu_out.write(resend.front());
        queued.erase(resend.front().sequence_number);
        resend.pop_front();
        ++resent;
      }
      next_resend_model = now + static_cast<int64_t>(output_interval_s * 1e9);
    }
    int64_t wake_model = static_cast<int64_t>(engine.next_instant_ns()) + kEncoderWait_ns;
    if (!resend.empty()) wake_model = std::min(wake_model, next_resend_model);
    svc.sleep_until(clock->monotonic_for(wake_model));
  }
  log.sync();
  fmt::print(stderr, "ridanet-capsule: {} raw samples, {} output samples logged, {} re-sent\n",
             raws, outputs, resent);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ridanet-capsule: the IMU capsule at the BHA (150 Hz sensor, SD-card log, bha/imu)"};
  Options o;
  kit::add_service_options(app, o.service);
  app.add_option("--run-dir", o.run_dir, "Run folder: the SD-card log capsule.sdlog goes here")
      ->capture_default_str();
  app.add_option("--imu", o.imu, "Sensor preset: memsense, adis16488a, stim300")
      ->check(CLI::IsMember({"memsense", "adis16488a", "stim300"}))
      ->capture_default_str();
  app.add_option("--capsule-id", o.capsule_id, "Capsule id (IMU stream id, < 128)")
      ->check(CLI::Range(1, 127))
      ->capture_default_str();
  app.add_option("--motor-id", o.motor_id, "Motor whose encoder spins this capsule")
      ->capture_default_str();
  app.add_option("--rate-hz", o.output_rate_hz,
                 "Output samples per second over the radio (must divide 150 Hz)")
      ->capture_default_str();
  app.add_option("--encoding", o.encoding, "Radio sample encoding (quantisation of the output)")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Sensor error realisation")->capture_default_str();
  app.add_option("--lat-deg", o.lat_deg, "Latitude")->capture_default_str();
  app.add_option("--lon-deg", o.lon_deg, "Longitude")->capture_default_str();
  app.add_option("--height-m", o.height_m, "Height")->capture_default_str();
  app.add_option("--magnetometer-residuals", o.magnetometer_residuals,
                 "Magnetometer errors left after calibration: iscwsa (the ISCWSA MWD model's "
                 "1 sigma, drawn from --seed) or none (noise only)")
      ->check(CLI::IsMember({"iscwsa", "none"}))
      ->capture_default_str();
  app.add_option("--declination-deg", o.declination_deg, "Magnetic declination, east +")
      ->capture_default_str();
  app.add_option("--roll-deg", o.roll_deg, "Base attitude: roll")->capture_default_str();
  app.add_option("--pitch-deg", o.pitch_deg, "Base attitude: pitch")->capture_default_str();
  app.add_option("--azimuth-deg", o.azimuth_deg, "Base attitude: azimuth of body x")
      ->capture_default_str();
  app.add_option("--record", o.record,
                 "Replay this recorded IMU file (thesis or ridanet format, nav/record_reader.hpp) "
                 "instead of the sensor model; its rate must be a multiple of --rate-hz")
      ->check(CLI::ExistingFile);
  app.add_option("--record-format", o.record_format, "auto, thesis or ridanet")
      ->check(CLI::IsMember({"auto", "thesis", "ridanet"}))
      ->capture_default_str();
  app.add_option("--inclination-deg", o.inclination_deg,
                 "Hole inclination (body z down the hole; replaces --roll/--pitch/--azimuth)");
  app.add_option("--hole-azimuth-deg", o.hole_azimuth_deg, "Hole azimuth, clockwise from north");
  app.add_option("--toolface-deg", o.toolface_deg, "Tool face at spin angle 0 (with the hole)")
      ->capture_default_str();
  app.add_option("--motion", o.motion,
                 "static: moves only with the motor; drilling: the string also turns and shakes "
                 "the capsule")
      ->check(CLI::IsMember({"static", "drilling"}))
      ->capture_default_str();
  app.add_option("--rpm", o.rpm, "Drilling: mean rotary speed of the string (rev/min)")
      ->check(CLI::Range(0.0, 300.0))
      ->capture_default_str();
  app.add_option("--vibration", o.vibration,
                 "Drilling vibration level: none, mild, severe (nav/drilling_motion.hpp)")
      ->check(CLI::IsMember({"none", "mild", "severe"}))
      ->capture_default_str();
  app.add_option("--stick-slip", o.stick_slip,
                 "Drilling: torsional swing as a fraction of the rpm, 0-1 (overrides the level)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--axial-g", o.axial_g, "Drilling: peak axial vibration in g (overrides)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lateral-g", o.lateral_g, "Drilling: peak lateral vibration in g (overrides)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--drill-start-s", o.drill_start_s, "Drilling: model time the string starts")
      ->capture_default_str();
  app.add_option("--drill-stop-s", o.drill_stop_s,
                 "Drilling: model time the string has stopped (default: never)");
  app.add_option("--drill-ramp-s", o.drill_ramp_s, "Drilling: speed ramp at start and stop")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  kit::add_drilling_plan_options(app, o.plan);
  app.add_option("--backfill-per-output", o.backfill_per_output,
                 "Re-sent samples per output interval, at most")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  kit::ServiceRun svc("ridanet-capsule");
  try {
    svc.start(o.service);
    return run(o, svc);
  } catch (const nav::CsvError& e) {
    fmt::print(stderr, "ridanet-capsule: {}\n", e.what());  // FILE:LINE: what, what to do
    return 2;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "ridanet-capsule: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "ridanet-capsule: error: {}\n", e.what());
    return 1;
  }
}
