// A Fast DDS DataWriter for plain type T (converted to its fastddsgen wire type on write).
#pragma once

#include <fmt/format.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "services/bus/fast/fast_endpoint_qos.hpp"
#include "services/bus/fast/fast_generated.hpp"
#include "services/bus/fast/fast_participant.hpp"
#include "services/bus/fast/fast_return_code.hpp"
#include "services/bus/fast/fast_zeroed_type.hpp"

namespace ridanet::bus::fast {

template <class T>
class FastWriter final : public detail::WriterImpl {
  using WireT = typename fast_gen::Wire<T>::type;
  using PubSubT = typename fast_gen::Wire<T>::pubsub;

 public:
  FastWriter(std::shared_ptr<FastParticipant> participant, const std::string& topic, const Qos& qos,
             detail::WriterHandlers handlers)
      : participant_(std::move(participant)), topic_name_(topic), listener_(std::move(handlers)) {
    namespace dds = eprosima::fastdds::dds;
    auto* t = participant_->topic(topic, [] { return new ZeroedPaddingType<PubSubT>(); });
    publisher_ = participant_->publisher(qos.partitions);
    // Listener set at creation, so no match can be missed between creation and set_listener.
    writer_ = publisher_->create_datawriter(t, writer_qos(qos), &listener_,
                                            dds::StatusMask::publication_matched());
    if (writer_ == nullptr)
      throw std::runtime_error(fmt::format(
          "{}: create_datawriter on topic '{}' failed (QoS inconsistent? Fast DDS logs why)",
          participant_->where(), topic));
    FastParticipant::note_local_writer(writer_->guid(), qos.partitions);
  }

  ~FastWriter() override {
    writer_->set_listener(nullptr);
    if (auto rc = publisher_->delete_datawriter(writer_); !ok(rc))
      std::fprintf(stderr, "%s: delete_datawriter on topic '%s' failed: %s\n",
                   participant_->where().c_str(), topic_name_.c_str(),
                   return_code_name(rc).c_str());
  }
  FastWriter(const FastWriter&) = delete;
  FastWriter& operator=(const FastWriter&) = delete;

  void write(const void* plain_sample) override {
    WireT wire;
    fast_gen::to_wire(*static_cast<const T*>(plain_sample), wire);
    auto rc = writer_->write(&wire, eprosima::fastdds::dds::HANDLE_NIL);
    if (!ok(rc))
      throw std::runtime_error(fmt::format("{}: write on topic '{}' failed: {}",
                                           participant_->where(), topic_name_,
                                           return_code_name(rc)));
  }

  bool assert_liveliness() override { return ok(writer_->assert_liveliness()); }

  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    const auto ns = timeout.count();
    const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ns / 1'000'000'000),
                                           static_cast<uint32_t>(ns % 1'000'000'000));
    return ok(writer_->wait_for_acknowledgments(d));
  }
  // Deserialized with the type's own TopicDataType (fastddsgen), then written as a sample.
  void write_serialized(std::span<const uint8_t> cdr) override {
    PubSubT ts;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(cdr.size()));
    std::memcpy(payload.data, cdr.data(), cdr.size());
    payload.length = static_cast<uint32_t>(cdr.size());
    WireT wire;
    bool ok_bytes = false;
    try {
      ok_bytes = ts.deserialize(&payload, &wire);
    } catch (const std::exception&) {  // fastcdr throws BadParamException on a bad bound
      ok_bytes = false;
    }
    // fastcdr does not check a bounded sequence's bound when it reads: the plain type does.
    std::string bound_error;
    if (ok_bytes) {
      T plain;
      fast_gen::from_wire(wire, plain);
      bound_error = bounds_violation(plain);
      ok_bytes = bound_error.empty();
    }
    if (!ok_bytes)
      throw std::invalid_argument(fmt::format(
          "{}: {} bytes are not a valid {} for topic '{}'{}", participant_->where(), cdr.size(),
          ts.getName(), topic_name_, bound_error.empty() ? "" : ": " + bound_error));
    auto rc = writer_->write(&wire, eprosima::fastdds::dds::HANDLE_NIL);
    if (!ok(rc))
      throw std::runtime_error(fmt::format("{}: write on topic '{}' failed: {}",
                                           participant_->where(), topic_name_,
                                           return_code_name(rc)));
  }

 private:
  class Listener final : public eprosima::fastdds::dds::DataWriterListener {
   public:
    explicit Listener(detail::WriterHandlers h) : h_(std::move(h)) {}
    void on_publication_matched(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
      if (h_.on_match)
        h_.on_match(MatchStatus{s.current_count, s.current_count_change, s.total_count, handle(s)});
    }

   private:
    static EndpointHandle handle(const eprosima::fastdds::dds::PublicationMatchedStatus& s) {
      EndpointHandle h;
      const eprosima::fastrtps::rtps::octet* v = s.last_subscription_handle.value;
      std::memcpy(h.value.data(), v, h.value.size());
      return h;
    }
    detail::WriterHandlers h_;
  };

  // Declared first so it is destroyed last: the vendor entities below belong to it.
  std::shared_ptr<FastParticipant> participant_;
  std::string topic_name_;
  Listener listener_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace ridanet::bus::fast
