#include "bha/record_log.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "relay/crc.hpp"

namespace ridanet::bha {

namespace {

std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::string errno_text() {
  return std::strerror(errno);
}

// Why the bytes at `offset` are not a valid record, or an empty string when they are one.
std::string check_record(std::span<const std::uint8_t> file, std::size_t offset,
                         std::size_t* record_bytes) {
  const std::size_t left = file.size() - offset;
  const std::uint8_t* p = file.data() + offset;
  if (left < 2) return fmt::format("short header ({} of {} bytes)", left, kRecordHeaderBytes);
  if (get_u16(p) != kRecordMagic) {
    return fmt::format("bad magic {:02x} {:02x} (expected 52 4c)", p[0], p[1]);
  }
  if (left < kRecordHeaderBytes) {
    return fmt::format("short header ({} of {} bytes)", left, kRecordHeaderBytes);
  }
  const std::uint32_t payload = get_u32(p + 4);
  if (payload > kMaxRecordPayloadBytes) {
    return fmt::format("impossible payload length {} (limit {})", payload, kMaxRecordPayloadBytes);
  }
  const std::size_t total = kRecordHeaderBytes + payload + kRecordTrailerBytes;
  if (left < total) return fmt::format("short record ({} of {} bytes)", left, total);
  const std::uint32_t stored = get_u32(p + kRecordHeaderBytes + payload);
  const std::uint32_t computed = relay::crc32({p, kRecordHeaderBytes + payload});
  if (stored != computed) {
    return fmt::format("bad CRC (stored {:08x}, computed {:08x})", stored, computed);
  }
  *record_bytes = total;
  return {};
}

std::optional<std::uint64_t> next_valid_record(std::span<const std::uint8_t> file,
                                               std::size_t from) {
  for (std::size_t q = from; q + kRecordHeaderBytes + kRecordTrailerBytes <= file.size(); ++q) {
    if (file[q] != 0x52 || file[q + 1] != 0x4C) continue;
    std::size_t n = 0;
    if (check_record(file, q, &n).empty()) return q;
  }
  return std::nullopt;
}

ScanResult scan_bytes(std::span<const std::uint8_t> file,
                      const std::function<void(const RecordView&)>& fn) {
  ScanResult r;
  r.file_bytes = file.size();
  std::size_t offset = 0;
  while (offset < file.size()) {
    std::size_t n = 0;
    std::string why = check_record(file, offset, &n);
    if (!why.empty()) {
      LogDamage d;
      d.offset = offset;
      d.bytes = file.size() - offset;
      d.reason = std::move(why);
      d.next_valid_offset = next_valid_record(file, offset + 1);
      r.damage = std::move(d);
      break;
    }
    if (fn) {
      const std::uint8_t* p = file.data() + offset;
      fn(RecordView{offset,
                    p[2],
                    p[3],
                    {p + kRecordHeaderBytes, n - kRecordHeaderBytes - kRecordTrailerBytes}});
    }
    ++r.records;
    offset += n;
  }
  r.valid_bytes = offset;
  return r;
}

void write_all(int fd, const std::uint8_t* data, std::size_t n, const std::string& path) {
  // One call for the whole buffer; the loop only continues after a signal or a short write
  // (disk full), and a record torn that way is cut on the next open.
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw RecordLogError(path, "write failed: " + errno_text());
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Saves bytes that are about to be cut beside the log; returns the path used.
std::string save_cut_bytes(const std::string& path, std::uint64_t offset,
                           std::span<const std::uint8_t> bytes) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string copy = fmt::format("{}.cut-{}", path, offset);
    if (attempt > 0) copy += fmt::format(".{}", attempt);
    const int fd = ::open(copy.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      throw RecordLogError(copy, "cannot save the damaged bytes before cutting: " + errno_text());
    }
    try {
      write_all(fd, bytes.data(), bytes.size(), copy);
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::fsync(fd);
    ::close(fd);
    return copy;
  }
  throw RecordLogError(path, "cannot save the damaged bytes: 100 .cut copies exist already");
}

}  // namespace

std::vector<std::uint8_t> encode_record(std::uint8_t kind, std::uint8_t version,
                                        std::span<const std::uint8_t> payload) {
  if (payload.size() > kMaxRecordPayloadBytes) {
    throw std::invalid_argument(fmt::format("record_log: payload of {} bytes exceeds {}",
                                            payload.size(), kMaxRecordPayloadBytes));
  }
  std::vector<std::uint8_t> out(kRecordHeaderBytes + payload.size() + kRecordTrailerBytes);
  out[0] = static_cast<std::uint8_t>(kRecordMagic & 0xFF);
  out[1] = static_cast<std::uint8_t>(kRecordMagic >> 8);
  out[2] = kind;
  out[3] = version;
  put_u32(out.data() + 4, static_cast<std::uint32_t>(payload.size()));
  if (!payload.empty())
    std::memcpy(out.data() + kRecordHeaderBytes, payload.data(), payload.size());
  const std::size_t body = kRecordHeaderBytes + payload.size();
  put_u32(out.data() + body, relay::crc32({out.data(), body}));
  return out;
}

RecordLogError::RecordLogError(const std::string& path, const std::string& what,
                               std::optional<std::uint64_t> offset)
    : std::runtime_error(offset ? fmt::format("{}: {} at offset {}", path, what, *offset)
                                : fmt::format("{}: {}", path, what)),
      path_(path),
      offset_(offset) {}

// ---- reader ----

RecordLogReader::RecordLogReader(const std::string& path) : path_(path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw RecordLogError(path, "cannot open: " + errno_text());
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string e = errno_text();
    ::close(fd);
    throw RecordLogError(path, "cannot stat: " + e);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw RecordLogError(path, "not a regular file");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    map_ = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map_ == MAP_FAILED) {
      const std::string e = errno_text();
      map_ = nullptr;
      ::close(fd);
      throw RecordLogError(path, "cannot map: " + e);
    }
    data_ = static_cast<const std::uint8_t*>(map_);
  }
  ::close(fd);
}

RecordLogReader::~RecordLogReader() {
  if (map_ != nullptr) ::munmap(map_, size_);
}

ScanResult RecordLogReader::scan(const std::function<void(const RecordView&)>& fn) const {
  return scan_bytes(bytes(), fn);
}

std::optional<RecordView> RecordLogReader::read_at(std::uint64_t offset) const {
  if (offset >= size_) return std::nullopt;
  std::size_t n = 0;
  const auto file = bytes();
  if (!check_record(file, static_cast<std::size_t>(offset), &n).empty()) return std::nullopt;
  const std::uint8_t* p = data_ + offset;
  return RecordView{
      offset, p[2], p[3], {p + kRecordHeaderBytes, n - kRecordHeaderBytes - kRecordTrailerBytes}};
}

// ---- writer ----

RecordLogWriter::RecordLogWriter(const std::string& path, RecordIndex::KeyFn key)
    : path_(path), key_(std::move(key)) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw RecordLogError(path, "cannot open for appending: " + errno_text());
  try {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) throw RecordLogError(path, "cannot stat: " + errno_text());
    if (!S_ISREG(st.st_mode)) throw RecordLogError(path, "not a regular file");
    if (st.st_size == 0) {
      report_.created = true;
      return;
    }
    const RecordLogReader reader(path);
    const ScanResult scan = reader.scan([this](const RecordView& r) {
      if (!key_) return;
      if (const auto seq = key_(r)) index_.add(r.kind, *seq, r.offset);
    });
    report_.records_kept = scan.records;
    report_.bytes_kept = scan.valid_bytes;
    size_ = scan.valid_bytes;
    if (!scan.damage) return;
    const LogDamage& d = *scan.damage;
    const auto file = reader.bytes();
    if (d.offset == 0 && (file[0] != 0x52 || (file.size() >= 2 && file[1] != 0x4C))) {
      throw RecordLogError(
          path, fmt::format("not a record log (starts with {:02x}{}, a log starts with "
                            "52 4c); refusing to truncate it",
                            file[0], file.size() >= 2 ? fmt::format(" {:02x}", file[1]) : ""));
    }
    if (!d.torn_tail()) {
      report_.cut_copy_path = save_cut_bytes(path, d.offset, file.subspan(d.offset));
    }
    if (::ftruncate(fd_, static_cast<off_t>(d.offset)) != 0) {
      throw RecordLogError(path, "cannot cut the damaged tail: " + errno_text(), d.offset);
    }
    ::fsync(fd_);
    report_.cut = d;
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

RecordLogWriter::~RecordLogWriter() {
  if (fd_ >= 0) ::close(fd_);
}

std::uint64_t RecordLogWriter::append(std::uint8_t kind, std::uint8_t version,
                                      std::span<const std::uint8_t> payload) {
  const std::vector<std::uint8_t> record = encode_record(kind, version, payload);
  const std::uint64_t offset = size_;
  try {
    write_all(fd_, record.data(), record.size(), path_);
  } catch (...) {
    // Do not leave a torn record for the next append to bury in the middle of the file.
    (void)::ftruncate(fd_, static_cast<off_t>(offset));
    throw;
  }
  size_ += record.size();
  if (key_) {
    const RecordView view{offset, kind, version, payload};
    if (const auto seq = key_(view)) index_.add(kind, *seq, offset);
  }
  return offset;
}

std::optional<OwnedRecord> RecordLogWriter::read_at(std::uint64_t offset) const {
  if (offset + kRecordHeaderBytes + kRecordTrailerBytes > size_) return std::nullopt;
  std::uint8_t header[kRecordHeaderBytes];
  if (::pread(fd_, header, sizeof header, static_cast<off_t>(offset)) !=
      static_cast<ssize_t>(sizeof header)) {
    return std::nullopt;
  }
  const std::uint32_t payload = get_u32(header + 4);
  if (get_u16(header) != kRecordMagic || payload > kMaxRecordPayloadBytes ||
      offset + kRecordHeaderBytes + payload + kRecordTrailerBytes > size_) {
    return std::nullopt;
  }
  std::vector<std::uint8_t> bytes(kRecordHeaderBytes + payload + kRecordTrailerBytes);
  if (::pread(fd_, bytes.data(), bytes.size(), static_cast<off_t>(offset)) !=
      static_cast<ssize_t>(bytes.size())) {
    return std::nullopt;
  }
  std::size_t n = 0;
  if (!check_record(bytes, 0, &n).empty()) return std::nullopt;
  return OwnedRecord{offset,
                     bytes[2],
                     bytes[3],
                     {bytes.begin() + kRecordHeaderBytes,
                      bytes.begin() + static_cast<std::ptrdiff_t>(kRecordHeaderBytes + payload)}};
}

void RecordLogWriter::sync() {
  if (::fdatasync(fd_) != 0) throw RecordLogError(path_, "fdatasync failed: " + errno_text());
}

// ---- index ----

RecordIndex RecordIndex::build(const RecordLogReader& reader, const KeyFn& key) {
  RecordIndex index;
  reader.scan([&](const RecordView& r) {
    if (const auto seq = key(r)) index.add(r.kind, *seq, r.offset);
  });
  return index;
}

void RecordIndex::add(std::uint8_t kind, std::uint32_t sequence, std::uint64_t offset) {
  offsets_[{kind, sequence}].push_back(offset);
  ++size_;
}

std::vector<std::uint64_t> RecordIndex::lookup(std::uint8_t kind, std::uint32_t first,
                                               std::uint32_t last) const {
  std::vector<std::uint64_t> out;
  if (first > last) return out;
  for (auto it = offsets_.lower_bound({kind, first});
       it != offsets_.end() && it->first.first == kind && it->first.second <= last; ++it) {
    out.insert(out.end(), it->second.begin(), it->second.end());
  }
  return out;
}

}  // namespace ridanet::bha
