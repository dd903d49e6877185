#include "services/bus/participant.hpp"

#include <fmt/format.h>

#include "services/bus/detail/backends.hpp"

namespace ridanet::bus {

Participant::Participant(std::shared_ptr<detail::ParticipantImpl> impl) : impl_(std::move(impl)) {}
Participant::~Participant() = default;

std::unique_ptr<Participant> Participant::create(Vendor vendor, int32_t domain_id,
                                                 const NetworkProfile& profile,
                                                 const DiscoveryScope& scope) {
  if (auto err = profile.validate(); !err.empty())
    throw std::runtime_error(fmt::format("bus: network profile '{}': {}", profile.name, err));
  if (domain_id < 0 || domain_id > profile.max_domain_id())
    throw std::runtime_error(fmt::format(
        "bus: domain id {} is outside 0..{} for network profile '{}' (port mapping PB {} DG {})",
        domain_id, profile.max_domain_id(), profile.name, profile.port_base, profile.domain_gain));
  if (profile.security.enabled()) {
    if (auto why = security_unsupported_reason(vendor == Vendor::cyclonedds); !why.empty())
      throw std::runtime_error(fmt::format("bus: secured participant refused: {}", why));
    if (auto err = profile.security.validate(); !err.empty())
      throw std::runtime_error(fmt::format("bus: network profile '{}': {}", profile.name, err));
  }
  if (auto err = scope.validate(profile); !err.empty())
    throw std::runtime_error(fmt::format("bus: discovery scope ({}) with network profile '{}': {}",
                                         scope.describe(), profile.name, err));
  auto impl = vendor == Vendor::cyclonedds ? cyclone::create_participant(domain_id, profile, scope)
                                           : fast::create_participant(domain_id, profile, scope);
  return std::unique_ptr<Participant>(new Participant(std::move(impl)));
}

namespace detail {

template <class T>
std::unique_ptr<WriterImpl> make_writer(const std::shared_ptr<ParticipantImpl>& p,
                                        const std::string& topic, const Qos& qos,
                                        WriterHandlers handlers) {
  if (p->vendor() == Vendor::cyclonedds)
    return cyclone::make_writer<T>(p, topic, qos, std::move(handlers));
  return fast::make_writer<T>(p, topic, qos, std::move(handlers));
}

template <class T>
std::unique_ptr<ReaderImpl> make_reader(const std::shared_ptr<ParticipantImpl>& p,
                                        const std::string& topic, const Qos& qos,
                                        ReaderHandlers handlers) {
  if (p->vendor() == Vendor::cyclonedds)
    return cyclone::make_reader<T>(p, topic, qos, std::move(handlers));
  return fast::make_reader<T>(p, topic, qos, std::move(handlers));
}

RIDANET_FOR_EACH_TOPIC_TYPE(RIDANET_BUS_INSTANTIATE_ENDPOINTS)

}  // namespace detail
}  // namespace ridanet::bus
