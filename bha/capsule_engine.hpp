// The capsule, clock-free: at every sensor instant (150 Hz, thesis §2.1.3.4) the caller gives
// the spin of the motor shaft it sits on (from the motor's encoder stream); the engine makes the
// IMU's point sample (nav/capsule_sensor.hpp) and, every N instants, the output sample that
// crosses the radio: delta-theta / delta-v increments over the interval
// (nav/increment_integrator.hpp), so that a radio rate far below the sensor rate does not alias
// the R-IDA spin (281.25 °/s is 56° per 0.2 s). The output is quantised exactly as the radio
// packet carries it (relay::quantised), so what the surface delivers is what the capsule logged,
// bit for bit (`ridanet verify`).
//
// Time grid: sensor instant k is at round(k * 1e9 / rate) ns of model time; an output closes at
// every k that is a multiple of N, so outputs sit on an exact grid of N / rate seconds (N must
// make that an integer number of nanoseconds). A capsule restarted mid-run resumes on the same
// grid, with its sequence numbers continuing from its log.
#pragma once

#include <cstdint>
#include <optional>

#include "bha/sample_log.hpp"
#include "nav/capsule_sensor.hpp"
#include "nav/increment_integrator.hpp"
#include "relay/imu_packet.hpp"
#include "ridanet/types.hpp"

namespace ridanet::bha {

struct CapsuleEngineConfig {
  uint32_t capsule_id = 1;
  nav::CapsuleSensorConfig sensor;   // its sample_rate_hz is the sensor rate
  double output_rate_hz = 5.0;       // what crosses the radio
  relay::PacketFormat radio_format;  // the packet's encoding, for quantisation
};

struct CapsuleStep {
  RawImuSample raw;
  nav::TableTruth truth;
  std::optional<ImuSample> output;  // when an output interval closed at this instant
};

class CapsuleEngine {
 public:
  // Throws std::invalid_argument when the output rate does not divide the sensor rate into an
  // integer number of sensor samples and nanoseconds. `first_sequence`: the output sequence to
  // continue from (0 for a new capsule, last logged + 1 after a restart).
  CapsuleEngine(const CapsuleEngineConfig& config, uint32_t first_sequence);

  // Model time of sensor instant k.
  [[nodiscard]] uint64_t instant_ns(uint64_t k) const;
  // The first instant at or after `t_ns` that opens an output interval (where a restarted
  // capsule resumes).
  [[nodiscard]] uint64_t first_instant_at_or_after(uint64_t t_ns) const;
  [[nodiscard]] uint64_t next_instant() const { return next_k_; }
  [[nodiscard]] uint64_t next_instant_ns() const { return instant_ns(next_k_); }
  void start_at_instant(uint64_t k);

  // Sample instant next_instant() with the shaft's spin then.
  CapsuleStep step(const nav::SpinSample& spin);
  // Instant next_instant() from a recorded measurement instead of the sensor model (replay of
  // a recorded file: the motion is whatever was recorded; the truth is unknown and left at
  // identity). Its own time is replaced by the instant's.
  CapsuleStep step_recorded(const nav::ImuMeasurement& m);
  [[nodiscard]] int samples_per_output() const { return n_; }
  [[nodiscard]] uint32_t next_sequence() const { return next_sequence_; }

 private:
  CapsuleStep finish_step(uint64_t t_ns, const nav::ImuMeasurement& m,
                          const nav::TableTruth& truth);

  CapsuleEngineConfig config_;
  int n_;
  nav::CapsuleSensor sensor_;
  nav::IncrementIntegrator integrator_;
  uint64_t next_k_ = 0;
  uint32_t next_sequence_ = 0;
  uint32_t raw_sequence_ = 0;
};

}  // namespace ridanet::bha
