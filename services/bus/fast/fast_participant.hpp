// A Fast DDS 2.9 domain participant with the entities its endpoints share: one topic per name,
// one publisher/subscriber per distinct partition set. Endpoints hold a shared_ptr to it, so it
// is deleted only after every writer and reader.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "services/bus/detail/endpoint_impl.hpp"

namespace ridanet::bus::fast {

class FastParticipant final : public detail::ParticipantImpl {
 public:
  // Throws std::runtime_error naming the domain, the profile and what failed.
  FastParticipant(int32_t domain_id, NetworkProfile profile, DiscoveryScope scope);
  ~FastParticipant() override;
  FastParticipant(const FastParticipant&) = delete;
  FastParticipant& operator=(const FastParticipant&) = delete;

  Vendor vendor() const override { return Vendor::fastdds; }
  int32_t domain_id() const override { return domain_id_; }
  const NetworkProfile& profile() const override { return profile_; }
  // Observed in discovery by a short-lived second participant (see the .cpp for why).
  std::vector<std::string> announced_locators() const override;

  // The topic of this name, created on first use with the type make_type() returns. Throws when
  // the name is already used with another type.
  eprosima::fastdds::dds::Topic* topic(
      const std::string& name,
      const std::function<eprosima::fastdds::dds::TopicDataType*()>& make_type);
  eprosima::fastdds::dds::Publisher* publisher(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* subscriber(const std::vector<std::string>& partitions);

  eprosima::fastdds::dds::DomainParticipant* native() const { return participant_; }
  // The partitions of a writer some participant of this process discovered (Fast 2.9's
  // DataReader::get_matched_publication_data is not implemented); nullopt if none has.
  static std::optional<std::vector<std::string>> discovered_writer_partitions(
      const eprosima::fastrtps::rtps::GUID_t& writer);
  // A writer of this process, for discovered_writer_partitions(): a participant does not
  // "discover" its own writers, and its readers may match them.
  static void note_local_writer(const eprosima::fastrtps::rtps::GUID_t& writer,
                                const std::vector<std::string>& partitions);
  // "fastdds domain 3 (profile 'loopback')": the prefix of every error message.
  std::string where() const;

 private:
  // Records every writer this participant discovers, with its partitions, for
  // discovered_writer_partitions(). Declared before participant_, so it outlives it.
  class DiscoveryListener final : public eprosima::fastdds::dds::DomainParticipantListener {
   public:
    void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  };

  int32_t domain_id_;
  NetworkProfile profile_;
  DiscoveryScope scope_;
  DiscoveryListener discovery_listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;

  std::mutex mu_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Publisher*> publishers_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Subscriber*> subscribers_;

  mutable std::mutex locators_mu_;
  mutable std::optional<std::vector<std::string>> locators_;
};

// The FastParticipant behind a bus participant; throws if it belongs to another vendor.
std::shared_ptr<FastParticipant> as_fast(const std::shared_ptr<detail::ParticipantImpl>& p);

}  // namespace ridanet::bus::fast
