// IMU packet packing: the thesis' 288 bits per 9-register sample (sec. 2.2.4.2), ADIS16488A
// LSB sizes (datasheet Rev. E: gyro 0.02 deg/s, accel 0.8 mg, magnetometer 0.1 mgauss per
// 16-bit LSB), round trip within half an LSB, CRC-32 catching corruption, and the per-layer
// overhead counted from the XBee manual (TX16 API frame: 1 delimiter + 2 length + 5 header +
// 1 checksum) and the standard (MHR 9 + FCS 2, SHR+PHR 6).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>
#include <random>

#include "relay/crc.hpp"
#include "relay/imu_packet.hpp"
#include "relay/layer_overhead.hpp"

using namespace ridanet::relay;

namespace {
PackedImuSample sample(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> g(-7.0, 7.0);      // rad/s (< 450 deg/s)
  std::uniform_real_distribution<double> a(-150.0, 150.0);  // m/s^2 (< 18 g)
  std::uniform_real_distribution<double> m(-2.5, 2.5);      // gauss
  PackedImuSample s;
  for (auto& v : s.gyro_radps) v = g(rng);
  for (auto& v : s.accel_mps2) v = a(rng);
  for (auto& v : s.mag_gauss) v = m(rng);
  s.encoder_counts = static_cast<std::int32_t>(rng() % 100000) - 50000;
  return s;
}
}  // namespace

TEST(ImuPacket, ThesisSampleIs288Bits) {
  EXPECT_EQ((PacketFormat{SampleEncoding::adis16488a_32, false}.sample_octets() * 8), 288u);
  EXPECT_EQ((PacketFormat{SampleEncoding::adis16488a_16, false}.sample_octets()), 18u);
  EXPECT_EQ((PacketFormat{SampleEncoding::float32, true}.sample_octets()), 40u);
}

TEST(ImuPacket, SamplesPerHundredBytePayload) {
  // (100 - 16) / 36 = 2; (100 - 16) / 18 = 4.
  EXPECT_EQ(samples_per_packet(PacketFormat{SampleEncoding::adis16488a_32, false}, 100), 2u);
  EXPECT_EQ(samples_per_packet(PacketFormat{SampleEncoding::adis16488a_16, false}, 100), 4u);
  EXPECT_EQ(samples_per_packet(PacketFormat{SampleEncoding::float32, true}, 100), 2u);
}

TEST(ImuPacket, RoundTripWithinHalfLsb) {
  std::mt19937_64 rng(8);
  for (auto enc :
       {SampleEncoding::adis16488a_16, SampleEncoding::adis16488a_32, SampleEncoding::float32}) {
    ImuPacket p;
    p.format = {enc, true};
    p.stream_id = 3;
    p.sequence = 0xFFFFFFF0u;
    p.first_sample_index = 123456;
    for (int i = 0; i < 2; ++i) p.samples.push_back(sample(rng));
    const auto bytes = encode_imu_packet(p);
    EXPECT_LE(bytes.size(), 100u);
    const auto r = decode_imu_packet(bytes);
    ASSERT_TRUE(r.ok()) << to_string(r.error);
    EXPECT_EQ(r.packet.sequence, p.sequence);
    EXPECT_EQ(r.packet.first_sample_index, p.first_sample_index);
    const QuantisationStep q = quantisation_step(enc);
    const double deg = std::numbers::pi / 180.0;
    if (enc == SampleEncoding::adis16488a_16) {
      EXPECT_NEAR(q.gyro_radps, 0.02 * deg, 1e-15);
      EXPECT_NEAR(q.accel_mps2, 0.8e-3 * 9.80665, 1e-15);
      EXPECT_NEAR(q.mag_gauss, 0.1e-3, 1e-15);
    }
    for (std::size_t i = 0; i < p.samples.size(); ++i) {
      const auto& a = p.samples[i];
      const auto& b = r.packet.samples[i];
      for (int k = 0; k < 3; ++k) {
        const double tol_g = enc == SampleEncoding::float32 ? 1e-6 * std::abs(a.gyro_radps[k])
                                                            : 0.5 * q.gyro_radps + 1e-15;
        const double tol_a = enc == SampleEncoding::float32 ? 1e-6 * std::abs(a.accel_mps2[k])
                                                            : 0.5 * q.accel_mps2 + 1e-12;
        const double tol_m = enc == SampleEncoding::float32 ? 1e-6 * std::abs(a.mag_gauss[k])
                                                            : 0.5 * q.mag_gauss + 1e-15;
        EXPECT_NEAR(b.gyro_radps[k], a.gyro_radps[k], tol_g);
        EXPECT_NEAR(b.accel_mps2[k], a.accel_mps2[k], tol_a);
        EXPECT_NEAR(b.mag_gauss[k], a.mag_gauss[k], tol_m);
      }
      EXPECT_EQ(b.encoder_counts, a.encoder_counts);
    }
  }
}

// The capsule's packets carry the samples' own times (the time block): 24-octet header, so
// (100 - 28) / 40 = 1 sample with its encoder count, (100 - 28) / 36 = 2 without.
TEST(ImuPacket, TimeBlockRoundTripsAndCostsTwelveOctets) {
  EXPECT_EQ(samples_per_packet(PacketFormat{SampleEncoding::adis16488a_32, true, true}, 100), 1u);
  EXPECT_EQ(samples_per_packet(PacketFormat{SampleEncoding::adis16488a_32, false, true}, 100), 2u);
  std::mt19937_64 rng(5);
  ImuPacket p;
  p.format = {SampleEncoding::adis16488a_32, false, true};
  p.stream_id = 1;
  p.backfill = true;
  p.increment_form = true;
  p.first_sample_index = 77;
  p.first_sample_time_ns = 0x0123456789ABCDEFull;
  p.interval_ns = 200'000'000;
  p.samples = {sample(rng), sample(rng)};
  const auto bytes = encode_imu_packet(p);
  EXPECT_EQ(bytes.size(), 24u + 72u + 4u);
  const auto r = decode_imu_packet(bytes);
  ASSERT_TRUE(r.ok()) << to_string(r.error);
  EXPECT_TRUE(r.packet.format.timed);
  EXPECT_TRUE(r.packet.backfill);
  EXPECT_TRUE(r.packet.increment_form);
  EXPECT_EQ(r.packet.first_sample_time_ns, p.first_sample_time_ns);
  EXPECT_EQ(r.packet.interval_ns, p.interval_ns);
  EXPECT_EQ(r.packet.sample_time_ns(1), p.first_sample_time_ns + 200'000'000ull);
  // Untimed packets keep the 12-octet header.
  p.format.timed = false;
  EXPECT_EQ(encode_imu_packet(p).size(), 12u + 72u + 4u);
}

// A source that publishes quantised samples crosses the radio bit for bit: the packet returns
// exactly the quantised doubles.
TEST(ImuPacket, QuantisedSamplesCrossBitForBit) {
  std::mt19937_64 rng(11);
  for (auto enc :
       {SampleEncoding::adis16488a_16, SampleEncoding::adis16488a_32, SampleEncoding::float32}) {
    const PacketFormat f{enc, true, true};
    for (int trial = 0; trial < 200; ++trial) {
      const auto q = quantised(sample(rng), f);
      ImuPacket p;
      p.format = f;
      p.samples = {q};
      const auto back = decode_imu_packet(encode_imu_packet(p)).packet.samples.at(0);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(std::bit_cast<std::uint64_t>(back.gyro_radps[k]),
                  std::bit_cast<std::uint64_t>(q.gyro_radps[k]));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(back.accel_mps2[k]),
                  std::bit_cast<std::uint64_t>(q.accel_mps2[k]));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(back.mag_gauss[k]),
                  std::bit_cast<std::uint64_t>(q.mag_gauss[k]));
      }
    }
  }
}

TEST(ImuPacket, UnknownFlagBitsAreRefused) {
  ImuPacket p;
  p.samples = {PackedImuSample{}};
  auto bytes = encode_imu_packet(p);
  bytes[3] = 0x80;
  const std::size_t body = bytes.size() - 4;
  const auto crc = crc32(std::span<const std::uint8_t>(bytes).first(body));
  for (std::size_t i = 0; i < 4; ++i) bytes[body + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_EQ(decode_imu_packet(bytes).error, PacketDecodeError::bad_format);
}

TEST(ImuPacket, Crc32CatchesCorruption) {
  std::mt19937_64 rng(2);
  ImuPacket p;
  p.samples = {sample(rng), sample(rng)};
  const auto bytes = encode_imu_packet(p);
  for (std::size_t i = 0; i < bytes.size() * 8; ++i) {
    auto c = bytes;
    c[i / 8] ^= static_cast<std::uint8_t>(1u << (i % 8));
    EXPECT_FALSE(decode_imu_packet(c).ok());
  }
  EXPECT_EQ(decode_imu_packet(std::vector<std::uint8_t>(5, 0)).error, PacketDecodeError::too_short);
}

TEST(ImuPacket, LayerOverheadCounted) {
  const LayerOverhead o = layer_overhead({SampleEncoding::adis16488a_32, false}, 2, true);
  EXPECT_EQ(o.sample_octets, 72u);
  EXPECT_EQ(o.packet_header_octets, 16u);
  EXPECT_EQ(o.rf_payload_octets, 88u);
  EXPECT_EQ(o.mac_octets, 11u);
  EXPECT_EQ(o.psdu_octets, 99u);
  EXPECT_EQ(o.phy_octets, 6u);
  EXPECT_EQ(o.on_air_octets, 105u);
  EXPECT_EQ(o.ack_on_air_octets, 11u);
  EXPECT_EQ(o.uart_octets, 88u + 9u);
  EXPECT_NEAR(o.air_efficiency(), 72.0 / 116.0, 1e-12);
}
