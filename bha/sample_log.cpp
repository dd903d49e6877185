#include "bha/sample_log.hpp"

#include <fmt/format.h>

#include "bha/le_bytes.hpp"

namespace ridanet::bha {

namespace {

void put_sample(LeWriter& w, const ImuSample& s) {
  w.put(s.capsule_id);
  w.put(s.sequence_number);
  w.put(s.sample_time_ns);
  w.put(s.interval_ns);
  for (double v : s.gyro_radps) w.put(v);
  for (double v : s.accel_mps2) w.put(v);
  for (double v : s.mag_ut) w.put(v);
  w.put(s.temperature_degc);
  w.put(s.flags);
}

ImuSample get_sample(LeReader& r) {
  ImuSample s;
  s.capsule_id = r.get<std::uint32_t>();
  s.sequence_number = r.get<std::uint32_t>();
  s.sample_time_ns = r.get<std::uint64_t>();
  s.interval_ns = r.get<std::uint32_t>();
  for (double& v : s.gyro_radps) v = r.get<double>();
  for (double& v : s.accel_mps2) v = r.get<double>();
  for (double& v : s.mag_ut) v = r.get<double>();
  s.temperature_degc = r.get<float>();
  s.flags = r.get<std::uint32_t>();
  return s;
}

bool length_is(std::span<const std::uint8_t> payload, std::size_t expected, const char* what,
               std::string* why) {
  if (payload.size() == expected) return true;
  if (why != nullptr) {
    *why = fmt::format("{} payload is {} bytes, expected {}", what, payload.size(), expected);
  }
  return false;
}

std::uint8_t kind_byte(SampleRecordKind k) {
  return static_cast<std::uint8_t>(k);
}

}  // namespace

std::vector<std::uint8_t> encode_payload(const ImuSample& s) {
  LeWriter w;
  put_sample(w, s);
  return w.take();
}

std::vector<std::uint8_t> encode_payload(const DeliveredImu& s) {
  LeWriter w;
  w.put(s.capsule_id);
  put_sample(w, s.sample);
  w.put(s.arrival_time_ns);
  w.put(s.status);
  w.put(s.backfilled);
  return w.take();
}

std::vector<std::uint8_t> encode_payload(const RawImuSample& s) {
  LeWriter w;
  w.put(s.sequence);
  w.put(s.time_ns);
  for (double v : s.gyro_radps) w.put(v);
  for (double v : s.accel_mps2) w.put(v);
  for (double v : s.mag_ut) w.put(v);
  w.put(s.temperature_degc);
  return w.take();
}

std::optional<ImuSample> decode_output_sample(std::span<const std::uint8_t> payload,
                                              std::string* why) {
  if (!length_is(payload, kOutputSamplePayloadBytes, "output sample", why)) return std::nullopt;
  LeReader r(payload);
  return get_sample(r);
}

std::optional<DeliveredImu> decode_delivered_sample(std::span<const std::uint8_t> payload,
                                                    std::string* why) {
  if (!length_is(payload, kDeliveredSamplePayloadBytes, "delivered sample", why)) {
    return std::nullopt;
  }
  LeReader r(payload);
  DeliveredImu d;
  d.capsule_id = r.get<std::uint32_t>();
  d.sample = get_sample(r);
  d.arrival_time_ns = r.get<std::uint64_t>();
  d.status = static_cast<IntegrityStatus>(r.get<std::uint32_t>());
  const auto backfilled = r.get<std::uint8_t>();
  if (backfilled > 1) {
    if (why != nullptr) *why = fmt::format("delivered sample: backfilled byte is {}", backfilled);
    return std::nullopt;
  }
  d.backfilled = backfilled == 1;
  return d;
}

std::optional<RawImuSample> decode_raw_sample(std::span<const std::uint8_t> payload,
                                              std::string* why) {
  if (!length_is(payload, kRawSamplePayloadBytes, "raw sample", why)) return std::nullopt;
  LeReader r(payload);
  RawImuSample s;
  s.sequence = r.get<std::uint32_t>();
  s.time_ns = r.get<std::uint64_t>();
  for (double& v : s.gyro_radps) v = r.get<double>();
  for (double& v : s.accel_mps2) v = r.get<double>();
  for (double& v : s.mag_ut) v = r.get<double>();
  s.temperature_degc = r.get<float>();
  return s;
}

std::optional<std::uint32_t> sample_record_sequence(const RecordView& record) {
  if (record.version != kSampleRecordVersion) return std::nullopt;
  switch (static_cast<SampleRecordKind>(record.kind)) {
    case SampleRecordKind::output_sample:
      if (record.payload.size() != kOutputSamplePayloadBytes) return std::nullopt;
      return LeReader(record.payload.subspan(4)).get<std::uint32_t>();
    case SampleRecordKind::delivered_sample:
      if (record.payload.size() != kDeliveredSamplePayloadBytes) return std::nullopt;
      return LeReader(record.payload.subspan(8)).get<std::uint32_t>();
    case SampleRecordKind::raw_sample:
      if (record.payload.size() != kRawSamplePayloadBytes) return std::nullopt;
      return LeReader(record.payload).get<std::uint32_t>();
  }
  return std::nullopt;
}

// The writer indexes only its output samples (what a backfill request asks for); indexing every
// 150 Hz raw record would cost memory for nothing.
SampleLogWriter::SampleLogWriter(const std::string& path)
    : log_(path, [](const RecordView& r) -> std::optional<std::uint32_t> {
        if (r.kind != kind_byte(SampleRecordKind::output_sample)) return std::nullopt;
        return sample_record_sequence(r);
      }) {}

std::vector<ImuSample> SampleLogWriter::output_samples(std::uint32_t first,
                                                       std::uint32_t last) const {
  std::vector<ImuSample> out;
  const auto kind = kind_byte(SampleRecordKind::output_sample);
  for (const std::uint64_t offset : log_.index().lookup(kind, first, last)) {
    const auto rec = log_.read_at(offset);
    std::string why = "record no longer valid";
    auto s = rec ? decode_output_sample(rec->payload, &why) : std::nullopt;
    if (!s) throw SampleLogError(log_.path(), "indexed record does not decode: " + why, offset);
    out.push_back(*s);
  }
  return out;
}

std::uint64_t SampleLogWriter::append(const ImuSample& s) {
  return log_.append(kind_byte(SampleRecordKind::output_sample), kSampleRecordVersion,
                     encode_payload(s));
}
std::uint64_t SampleLogWriter::append(const DeliveredImu& s) {
  return log_.append(kind_byte(SampleRecordKind::delivered_sample), kSampleRecordVersion,
                     encode_payload(s));
}
std::uint64_t SampleLogWriter::append(const RawImuSample& s) {
  return log_.append(kind_byte(SampleRecordKind::raw_sample), kSampleRecordVersion,
                     encode_payload(s));
}

SampleLogReader::SampleLogReader(const std::string& path) : reader_(path) {}

const RecordIndex& SampleLogReader::index() const {
  if (!index_) index_ = RecordIndex::build(reader_, sample_record_sequence);
  return *index_;
}

ScanResult SampleLogReader::visit(const SampleVisitor& visitor, SampleLogCounts* counts) const {
  SampleLogCounts local;
  const ScanResult result = reader_.scan([&](const RecordView& rec) {
    const auto kind = static_cast<SampleRecordKind>(rec.kind);
    const bool known = kind == SampleRecordKind::output_sample ||
                       kind == SampleRecordKind::delivered_sample ||
                       kind == SampleRecordKind::raw_sample;
    if (!known) {
      ++local.other;
      return;
    }
    if (rec.version != kSampleRecordVersion) {
      throw SampleLogError(reader_.path(),
                           fmt::format("record of kind {} has version {}, this reader knows {}",
                                       rec.kind, rec.version, kSampleRecordVersion),
                           rec.offset);
    }
    std::string why;
    switch (kind) {
      case SampleRecordKind::output_sample: {
        const auto s = decode_output_sample(rec.payload, &why);
        if (!s) throw SampleLogError(reader_.path(), why, rec.offset);
        ++local.output;
        if (visitor.output) visitor.output(*s, rec.offset);
        break;
      }
      case SampleRecordKind::delivered_sample: {
        const auto s = decode_delivered_sample(rec.payload, &why);
        if (!s) throw SampleLogError(reader_.path(), why, rec.offset);
        ++local.delivered;
        if (visitor.delivered) visitor.delivered(*s, rec.offset);
        break;
      }
      case SampleRecordKind::raw_sample: {
        const auto s = decode_raw_sample(rec.payload, &why);
        if (!s) throw SampleLogError(reader_.path(), why, rec.offset);
        ++local.raw;
        if (visitor.raw) visitor.raw(*s, rec.offset);
        break;
      }
    }
  });
  if (counts != nullptr) *counts = local;
  return result;
}

namespace {

template <class T, class Decode>
std::vector<T> lookup_range(const RecordLogReader& reader, const RecordIndex& index,
                            SampleRecordKind kind, std::uint32_t first, std::uint32_t last,
                            Decode decode) {
  std::vector<T> out;
  for (const std::uint64_t offset : index.lookup(static_cast<std::uint8_t>(kind), first, last)) {
    const auto rec = reader.read_at(offset);
    std::string why;
    auto s = rec ? decode(rec->payload, &why) : std::nullopt;
    if (!s) throw SampleLogError(reader.path(), "indexed record does not decode: " + why, offset);
    out.push_back(*s);
  }
  return out;
}

}  // namespace

std::vector<ImuSample> SampleLogReader::output_samples(std::uint32_t first,
                                                       std::uint32_t last) const {
  return lookup_range<ImuSample>(reader_, index(), SampleRecordKind::output_sample, first, last,
                                 decode_output_sample);
}
std::vector<DeliveredImu> SampleLogReader::delivered_samples(std::uint32_t first,
                                                             std::uint32_t last) const {
  return lookup_range<DeliveredImu>(reader_, index(), SampleRecordKind::delivered_sample, first,
                                    last, decode_delivered_sample);
}
std::vector<RawImuSample> SampleLogReader::raw_samples(std::uint32_t first,
                                                       std::uint32_t last) const {
  return lookup_range<RawImuSample>(reader_, index(), SampleRecordKind::raw_sample, first, last,
                                    decode_raw_sample);
}

}  // namespace ridanet::bha
