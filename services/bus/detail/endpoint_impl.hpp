// Type-erased endpoints each vendor backend implements. Plain-type samples cross this boundary
// as const void* whose type the backend knows from the template it was created with.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "services/bus/discovery_scope.hpp"
#include "services/bus/events.hpp"
#include "services/bus/network_profile.hpp"
#include "services/bus/qos.hpp"
#include "services/bus/vendor.hpp"

namespace ridanet::bus::detail {

// Handlers are fixed at creation so no event can arrive before they exist. They run on the
// vendor's listener thread.
struct WriterHandlers {
  std::function<void(const MatchStatus&)> on_match;
};

struct ReaderHandlers {
  std::function<void(const void* plain_sample, const SampleInfo&)> on_sample;
  // When set, samples come here instead, serialized (services/bus/serialized.hpp), and
  // on_sample is not called.
  std::function<void(std::span<const uint8_t> cdr, const SampleInfo&)> on_serialized;
  std::function<void(const MatchStatus&)> on_match;
  std::function<void(const LivelinessStatus&)> on_liveliness;
  std::function<void(const DeadlineMissedStatus&)> on_deadline_missed;
};

class WriterImpl {
 public:
  virtual ~WriterImpl() = default;
  // Throws std::runtime_error with the vendor's return code when the write fails.
  virtual void write(const void* plain_sample) = 0;
  // Writes a sample given serialized (XCDR1 encapsulation header + CDR body); throws
  // std::invalid_argument when the bytes are not a valid sample of the writer's type.
  virtual void write_serialized(std::span<const uint8_t> cdr) = 0;
  // True when every matched reliable reader acknowledged every sample within `timeout`.
  virtual bool wait_for_acks(std::chrono::nanoseconds timeout) = 0;
  // Asserts a manual-by-topic writer's liveliness without a sample (an RTPS HEARTBEAT with
  // the liveliness flag); false when the vendor refused (Fast DDS 2.9 can, after the process
  // was stopped: "Error when restarting liveliness timer"): then write a sample instead.
  virtual bool assert_liveliness() = 0;
};

class ReaderImpl {
 public:
  virtual ~ReaderImpl() = default;
  // The partitions of a writer this reader is matched with (nullopt if it is not matched, or
  // not known to the vendor yet). Not called from the vendor's listener threads.
  virtual std::optional<std::vector<std::string>> publication_partitions(
      const EndpointHandle& writer) const = 0;
};

class ParticipantImpl {
 public:
  virtual ~ParticipantImpl() = default;
  virtual Vendor vendor() const = 0;
  virtual int32_t domain_id() const = 0;
  virtual const NetworkProfile& profile() const = 0;
  // The unicast locators this participant announces in discovery (address:port).
  virtual std::vector<std::string> announced_locators() const = 0;
};

template <class T>
std::unique_ptr<WriterImpl> make_writer(const std::shared_ptr<ParticipantImpl>& p,
                                        const std::string& topic, const Qos& qos,
                                        WriterHandlers handlers);
template <class T>
std::unique_ptr<ReaderImpl> make_reader(const std::shared_ptr<ParticipantImpl>& p,
                                        const std::string& topic, const Qos& qos,
                                        ReaderHandlers handlers);

}  // namespace ridanet::bus::detail
