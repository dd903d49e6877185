#include "bha/capsule_engine.hpp"

#include "bha/imu_flags.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ridanet::bha {
namespace {

constexpr double kMicroteslaPerGauss = 100.0;  // 1 G = 1e-4 T

int output_samples_of(const CapsuleEngineConfig& c) {
  const double ratio = c.sensor.sample_rate_hz / c.output_rate_hz;
  const long n = std::lround(ratio);
  if (!(c.output_rate_hz > 0.0) || n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-9)
    throw std::invalid_argument("capsule: output rate " + std::to_string(c.output_rate_hz) +
                                " Hz must divide the sensor rate " +
                                std::to_string(c.sensor.sample_rate_hz) + " Hz");
  const double interval_ns = static_cast<double>(n) * 1e9 / c.sensor.sample_rate_hz;
  if (std::abs(interval_ns - std::round(interval_ns)) > 1e-6)
    throw std::invalid_argument("capsule: an output interval of " + std::to_string(n) +
                                " sensor samples is not a whole number of nanoseconds");
  return static_cast<int>(n);
}

}  // namespace

CapsuleEngine::CapsuleEngine(const CapsuleEngineConfig& config, uint32_t first_sequence)
    : config_(config),
      n_(output_samples_of(config)),
      sensor_(config.sensor),
      integrator_(n_),
      next_sequence_(first_sequence) {}

uint64_t CapsuleEngine::instant_ns(uint64_t k) const {
  return static_cast<uint64_t>(
      std::llround(static_cast<double>(k) * 1e9 / config_.sensor.sample_rate_hz));
}

uint64_t CapsuleEngine::first_instant_at_or_after(uint64_t t_ns) const {
  auto k = static_cast<uint64_t>(
      std::ceil(static_cast<double>(t_ns) * config_.sensor.sample_rate_hz * 1e-9));
  while (k > 0 && instant_ns(k - 1) >= t_ns) --k;
  while (instant_ns(k) < t_ns) ++k;
  const auto n = static_cast<uint64_t>(n_);
  return (k + n - 1) / n * n;
}

void CapsuleEngine::start_at_instant(uint64_t k) {
  next_k_ = k;
  integrator_.reset();
}

CapsuleStep CapsuleEngine::step(const nav::SpinSample& spin) {
  const uint64_t t_ns = instant_ns(next_k_);
  const auto s = sensor_.sample(static_cast<double>(t_ns) * 1e-9, spin);
  return finish_step(t_ns, s.measurement, s.truth);
}

CapsuleStep CapsuleEngine::step_recorded(const nav::ImuMeasurement& m) {
  const uint64_t t_ns = instant_ns(next_k_);
  nav::TableTruth unknown;
  unknown.time_s = static_cast<double>(t_ns) * 1e-9;
  return finish_step(t_ns, m, unknown);
}

CapsuleStep CapsuleEngine::finish_step(uint64_t t_ns, const nav::ImuMeasurement& measured,
                                       const nav::TableTruth& truth) {
  nav::ImuMeasurement m = measured;
  m.time_s = static_cast<double>(t_ns) * 1e-9;
  CapsuleStep out;
  out.truth = truth;
  out.raw.sequence = raw_sequence_++;
  out.raw.time_ns = t_ns;
  for (int i = 0; i < 3; ++i) {
    out.raw.gyro_radps[i] = m.gyro_radps[i];
    out.raw.accel_mps2[i] = m.accel_mps2[i];
    out.raw.mag_ut[i] = m.mag_ut[i];
  }
  out.raw.temperature_degc = static_cast<float>(config_.sensor.temperature_c);
  ++next_k_;
  const auto inc = integrator_.push(t_ns, m);
  if (!inc) return out;
  // What the radio packet can carry, exactly.
  relay::PackedImuSample p;
  for (int i = 0; i < 3; ++i) {
    p.gyro_radps[i] = inc->gyro_radps[i];
    p.accel_mps2[i] = inc->accel_mps2[i];
    p.mag_gauss[i] = inc->mag_ut[i] / kMicroteslaPerGauss;
  }
  const auto q = relay::quantised(p, config_.radio_format);
  ImuSample o;
  o.capsule_id = config_.capsule_id;
  o.sequence_number = next_sequence_++;
  o.sample_time_ns = inc->time_ns;
  o.interval_ns = static_cast<uint32_t>(inc->interval_ns);
  o.gyro_radps = q.gyro_radps;
  o.accel_mps2 = q.accel_mps2;
  for (int i = 0; i < 3; ++i) o.mag_ut[i] = q.mag_gauss[i] * kMicroteslaPerGauss;
  o.temperature_degc = static_cast<float>(config_.sensor.temperature_c);
  o.flags = kImuFlagIncrement;
  out.output = o;
  return out;
}

}  // namespace ridanet::bha
