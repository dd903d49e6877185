// Typed sample records: every field survives bit for bit (NaN payloads, -0.0, subnormals,
// infinities), the payload layout is the documented one byte by byte, and a sequence range is
// found through the index, by the reader and by the writer itself (backfill).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "bha/record_log.hpp"
#include "bha/sample_log.hpp"

namespace {

using namespace ridanet;
using namespace ridanet::bha;
namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const std::string p = ::testing::TempDir() + "bha_sample_log_" + name;
  fs::remove(p);
  return p;
}

double bits64(std::uint64_t b) {
  return std::bit_cast<double>(b);
}
float bits32(std::uint32_t b) {
  return std::bit_cast<float>(b);
}

// Awkward values: quiet NaN with a payload, signalling NaN, negative NaN, -0.0, the smallest
// subnormal, -inf, and ordinary numbers.
const std::uint64_t kOddBits[] = {
    0x7FF8000000001234ull, 0x7FF0000000000001ull, 0xFFF8DEADBEEF0001ull,
    0x8000000000000000ull, 0x0000000000000001ull, 0xFFF0000000000000ull,
    0x400921FB54442D18ull, 0xC0735C28F5C28F5Cull, 0x3FB999999999999Aull};

ImuSample odd_sample(std::uint32_t k) {
  ImuSample s;
  s.capsule_id = 0xA1B2C3D4u + k;
  s.sequence_number = 1000 + k;
  s.sample_time_ns = 0xFEDCBA9876543210ull + k;
  s.interval_ns = 6'666'667u;
  for (int i = 0; i < 3; ++i) {
    s.gyro_radps[static_cast<std::size_t>(i)] =
        bits64(kOddBits[(k + static_cast<unsigned>(i)) % 9]);
    s.accel_mps2[static_cast<std::size_t>(i)] =
        bits64(kOddBits[(k + 3u + static_cast<unsigned>(i)) % 9]);
    s.mag_ut[static_cast<std::size_t>(i)] =
        bits64(kOddBits[(k + 6u + static_cast<unsigned>(i)) % 9]);
  }
  s.temperature_degc = k % 2 == 0 ? bits32(0x7FC00123u) : bits32(0x80000000u);  // NaN / -0.0f
  s.flags = 0x80000003u;
  return s;
}

// Field-by-field bit comparison (operator== would call NaN != NaN).
void expect_same_bits(const ImuSample& a, const ImuSample& b) {
  EXPECT_EQ(a.capsule_id, b.capsule_id);
  EXPECT_EQ(a.sequence_number, b.sequence_number);
  EXPECT_EQ(a.sample_time_ns, b.sample_time_ns);
  EXPECT_EQ(a.interval_ns, b.interval_ns);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.gyro_radps[i]),
              std::bit_cast<std::uint64_t>(b.gyro_radps[i]));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.accel_mps2[i]),
              std::bit_cast<std::uint64_t>(b.accel_mps2[i]));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.mag_ut[i]), std::bit_cast<std::uint64_t>(b.mag_ut[i]));
  }
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a.temperature_degc),
            std::bit_cast<std::uint32_t>(b.temperature_degc));
  EXPECT_EQ(a.flags, b.flags);
}

TEST(SampleLog, FileNamesAreTheDocumentedOnes) {
  EXPECT_EQ(kCapsuleLogName, "capsule.sdlog");
  EXPECT_EQ(kSurfaceLogName, "surface.sdlog");
}

TEST(SampleLog, OutputSamplePayloadLayoutByteByByte) {
  ImuSample s;
  s.capsule_id = 0x04030201u;
  s.sequence_number = 0x08070605u;
  s.sample_time_ns = 0x100F0E0D0C0B0A09ull;
  s.interval_ns = 0x14131211u;
  s.gyro_radps = {1.0, -2.0, 0.5};  // 1.0 = 3ff0000000000000
  s.accel_mps2 = {0.0, 0.0, 9.80665};
  s.mag_ut = {bits64(0x0102030405060708ull), 0.0, -0.0};
  s.temperature_degc = 1.0f;  // 3f800000
  s.flags = 0xAABBCCDDu;
  const auto p = encode_payload(s);
  ASSERT_EQ(p.size(), 100u);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(p[i], i + 1) << i;  // the four integers, LE
  const std::uint8_t one[8] = {0, 0, 0, 0, 0, 0, 0xF0, 0x3F};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(p[20 + i], one[i]);
  EXPECT_EQ(p[28 + 7], 0xC0);                                       // -2.0 = c000...
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(p[68 + i], 8 - i);  // mag[0] LE
  EXPECT_EQ(p[84 + 7], 0x80);                                       // mag[2] = -0.0
  const std::uint8_t onef[4] = {0, 0, 0x80, 0x3F};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(p[92 + i], onef[i]);  // temperature
  EXPECT_EQ(p[96], 0xDD);
  EXPECT_EQ(p[99], 0xAA);
}

TEST(SampleLog, DeliveredAndRawPayloadLayout) {
  DeliveredImu d;
  d.capsule_id = 7;
  d.sample = odd_sample(0);
  d.arrival_time_ns = 0x0807060504030201ull;
  d.status = IntegrityStatus::INTEGRITY_DUPLICATE;
  d.backfilled = true;
  const auto p = encode_payload(d);
  ASSERT_EQ(p.size(), 117u);
  EXPECT_EQ(p[0], 7);
  EXPECT_EQ(std::vector<std::uint8_t>(p.begin() + 4, p.begin() + 104), encode_payload(d.sample));
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(p[104 + i], i + 1);
  EXPECT_EQ(p[112], 2);  // INTEGRITY_DUPLICATE
  EXPECT_EQ(p[116], 1);

  RawImuSample r;
  r.sequence = 0x01020304u;
  r.time_ns = 5;
  r.temperature_degc = -0.0f;
  const auto q = encode_payload(r);
  ASSERT_EQ(q.size(), 88u);
  EXPECT_EQ(q[0], 4);
  EXPECT_EQ(q[3], 1);
  EXPECT_EQ(q[4], 5);
  EXPECT_EQ(q[87], 0x80);
}

TEST(SampleLog, EveryFieldRoundTripsBitForBitThroughTheFile) {
  const auto path = temp_path("roundtrip");
  std::vector<ImuSample> outputs;
  std::vector<DeliveredImu> delivered;
  std::vector<RawImuSample> raws;
  {
    SampleLogWriter log(path);
    EXPECT_TRUE(log.open_report().created);
    for (std::uint32_t k = 0; k < 9; ++k) {
      RawImuSample r;
      r.sequence = k;
      r.time_ns = 1'000'000'000ull + k * 6'666'667ull;
      for (std::size_t i = 0; i < 3; ++i) {
        r.gyro_radps[i] = bits64(kOddBits[(k + i + 1) % 9]);
        r.accel_mps2[i] = bits64(kOddBits[(k + i + 4) % 9]);
        r.mag_ut[i] = bits64(kOddBits[(k + i + 7) % 9]);
      }
      r.temperature_degc = bits32(0xFF800001u);  // a negative signalling-NaN float
      raws.push_back(r);
      log.append(r);
      outputs.push_back(odd_sample(k));
      log.append(outputs.back());
      DeliveredImu d;
      d.capsule_id = outputs.back().capsule_id;
      d.sample = outputs.back();
      d.arrival_time_ns = 0xFFFFFFFFFFFFFFFFull - k;
      d.status = static_cast<IntegrityStatus>(k % 3);
      d.backfilled = k % 2 == 1;
      delivered.push_back(d);
      log.append(d);
    }
  }
  const SampleLogReader reader(path);
  std::vector<ImuSample> got_out;
  std::vector<DeliveredImu> got_del;
  std::vector<RawImuSample> got_raw;
  SampleLogCounts counts;
  const ScanResult scan =
      reader.visit({[&](const ImuSample& s, std::uint64_t) { got_out.push_back(s); },
                    [&](const DeliveredImu& s, std::uint64_t) { got_del.push_back(s); },
                    [&](const RawImuSample& s, std::uint64_t) { got_raw.push_back(s); }},
                   &counts);
  EXPECT_FALSE(scan.damage.has_value());
  EXPECT_EQ(scan.records, 27u);
  EXPECT_EQ(counts.output, 9u);
  EXPECT_EQ(counts.delivered, 9u);
  EXPECT_EQ(counts.raw, 9u);
  ASSERT_EQ(got_out.size(), 9u);
  ASSERT_EQ(got_del.size(), 9u);
  ASSERT_EQ(got_raw.size(), 9u);
  for (std::size_t k = 0; k < 9; ++k) {
    expect_same_bits(got_out[k], outputs[k]);
    expect_same_bits(got_del[k].sample, delivered[k].sample);
    EXPECT_EQ(got_del[k].capsule_id, delivered[k].capsule_id);
    EXPECT_EQ(got_del[k].arrival_time_ns, delivered[k].arrival_time_ns);
    EXPECT_EQ(got_del[k].status, delivered[k].status);
    EXPECT_EQ(got_del[k].backfilled, delivered[k].backfilled);
    // Raw records compare as bytes: the encoding of what was read equals what was written.
    EXPECT_EQ(encode_payload(got_raw[k]), encode_payload(raws[k]));
    EXPECT_TRUE(std::isnan(got_raw[k].temperature_degc));
  }
  EXPECT_TRUE(std::signbit(got_out[1].temperature_degc));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(got_out[0].gyro_radps[0]), 0x7FF8000000001234ull);
}

TEST(SampleLog, ARecordThatDoesNotDecodeNamesFileAndOffset) {
  const auto path = temp_path("baddecode");
  std::uint64_t bad_offset = 0;
  {
    RecordLogWriter log(path);
    log.append(static_cast<std::uint8_t>(SampleRecordKind::output_sample), kSampleRecordVersion,
               encode_payload(odd_sample(1)));
    // CRC is right, but 99 bytes is not an output sample.
    std::vector<std::uint8_t> short_payload = encode_payload(odd_sample(2));
    short_payload.pop_back();
    bad_offset = log.append(static_cast<std::uint8_t>(SampleRecordKind::output_sample),
                            kSampleRecordVersion, short_payload);
  }
  const SampleLogReader reader(path);
  try {
    reader.visit({});
    FAIL() << "a 99-byte output sample was accepted";
  } catch (const SampleLogError& e) {
    EXPECT_EQ(e.offset(), bad_offset);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("99 bytes, expected 100"), std::string::npos) << e.what();
  }
}

TEST(SampleLog, LookupOfASequenceRange) {
  const auto path = temp_path("range");
  {
    SampleLogWriter log(path);
    for (std::uint32_t k = 0; k < 100; ++k) {
      RawImuSample r;
      r.sequence = k;
      log.append(r);
      ImuSample s = odd_sample(0);
      s.sequence_number = k;
      s.sample_time_ns = k * 100'000'000ull;
      log.append(s);
      DeliveredImu d;
      d.sample = s;
      log.append(d);
      if (k == 42) log.append(d);  // delivered twice
    }
    // The writer answers from its own index (a backfill request for 40..44).
    const auto again = log.output_samples(40, 44);
    ASSERT_EQ(again.size(), 5u);
    for (std::uint32_t i = 0; i < 5; ++i) {
      EXPECT_EQ(again[i].sequence_number, 40 + i);
      EXPECT_EQ(again[i].sample_time_ns, (40 + i) * 100'000'000ull);
    }
  }
  const SampleLogReader reader(path);
  const auto outs = reader.output_samples(10, 19);
  ASSERT_EQ(outs.size(), 10u);
  for (std::uint32_t i = 0; i < 10; ++i) EXPECT_EQ(outs[i].sequence_number, 10 + i);
  const auto dels = reader.delivered_samples(41, 43);
  ASSERT_EQ(dels.size(), 4u);
  EXPECT_EQ(dels[1].sample.sequence_number, 42u);
  EXPECT_EQ(dels[2].sample.sequence_number, 42u);
  EXPECT_EQ(reader.raw_samples(95, 200).size(), 5u);
  EXPECT_TRUE(reader.output_samples(100, 200).empty());

  // Reopened for appending, the writer rebuilds its index from the file.
  SampleLogWriter reopened(path);
  EXPECT_EQ(reopened.open_report().records_kept, 301u);
  ASSERT_EQ(reopened.output_samples(99, 99).size(), 1u);
  EXPECT_EQ(reopened.output_samples(99, 99)[0].sequence_number, 99u);
}

}  // namespace
