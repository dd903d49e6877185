#include "relay/synthetic_source.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ridanet::relay {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
// Thesis R-IDA spin rate 281.25 deg/s; a 30 deg inclination; Earth field ~0.55 G (Calgary lab).
constexpr double kSpinRate_radps = 281.25 * kDegToRad;
constexpr double kInclination_rad = 30.0 * kDegToRad;
constexpr double kGravity_mps2 = 9.80665;
constexpr double kField_gauss = 0.55;
}  // namespace

PackedImuSample synthetic_sample(std::uint64_t index, double sample_rate_hz) {
  const double t = static_cast<double>(index) / sample_rate_hz;
  const double phi = std::fmod(kSpinRate_radps * t, 2.0 * std::numbers::pi);
  PackedImuSample s;
  s.gyro_radps = {0.0, 0.0, kSpinRate_radps};
  const double g_xy = kGravity_mps2 * std::sin(kInclination_rad);
  s.accel_mps2 = {g_xy * std::cos(phi), -g_xy * std::sin(phi),
                  kGravity_mps2 * std::cos(kInclination_rad)};
  s.mag_gauss = {kField_gauss * 0.4 * std::sin(phi), kField_gauss * 0.4 * std::cos(phi),
                 kField_gauss * 0.9};
  s.encoder_counts = static_cast<std::int32_t>(index % 5000);
  return s;
}

SyntheticStreamParams synthetic_stream_for(const Scenario& s) {
  SyntheticStreamParams p;
  p.sample_rate_hz = s.sample_rate_hz;
  p.format = s.packing;
  p.max_payload_octets = static_cast<std::size_t>(s.radio.max_rf_payload_bytes);
  return p;
}

SyntheticSource::SyntheticSource(SyntheticStreamParams params) : params_(params) {
  if (!(params_.sample_rate_hz > 0.0)) {
    throw std::invalid_argument("SyntheticSource: sample_rate_hz must be > 0");
  }
  const std::size_t fit = relay::samples_per_packet(params_.format, params_.max_payload_octets);
  if (fit == 0) {
    throw std::invalid_argument("SyntheticSource: not one sample fits max_payload_octets");
  }
  per_packet_ = params_.samples_per_packet == 0 ? fit : params_.samples_per_packet;
  if (per_packet_ > fit) {
    throw std::invalid_argument("SyntheticSource: samples_per_packet " +
                                std::to_string(per_packet_) + " exceeds the " +
                                std::to_string(fit) + " that fit the RF payload");
  }
}

TimeNs SyntheticSource::sample_time_ns(std::uint64_t index) const {
  return params_.epoch_ns + static_cast<TimeNs>(std::llround(static_cast<double>(index) * 1e9 /
                                                             params_.sample_rate_hz));
}

TimeNs SyntheticSource::ready_ns(std::uint32_t sequence) const {
  return sample_time_ns((static_cast<std::uint64_t>(sequence) + 1) * per_packet_ - 1);
}

std::size_t SyntheticSource::packet_octets() const {
  return kImuPacketHeaderOctets + per_packet_ * params_.format.sample_octets() +
         kImuPacketCrcOctets;
}

std::vector<std::uint8_t> SyntheticSource::packet_bytes(std::uint32_t sequence) const {
  ImuPacket p;
  p.format = params_.format;
  p.stream_id = params_.stream_id;
  p.sequence = sequence;
  const std::uint64_t first = static_cast<std::uint64_t>(sequence) * per_packet_;
  p.first_sample_index = static_cast<std::uint32_t>(first);
  for (std::size_t i = 0; i < per_packet_; ++i) {
    p.samples.push_back(synthetic_sample(first + i, params_.sample_rate_hz));
  }
  return encode_imu_packet(p);
}

std::optional<SourcePacket> SyntheticSource::poll(TimeNs now_ns) {
  if (ready_ns(next_sequence_) > now_ns) return std::nullopt;
  return take();
}

SourcePacket SyntheticSource::take() {
  SourcePacket out{next_sequence_, ready_ns(next_sequence_), packet_bytes(next_sequence_)};
  ++next_sequence_;
  return out;
}

}  // namespace ridanet::relay
