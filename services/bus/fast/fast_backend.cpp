// ridanet::bus::fast entry points (services/bus/detail/backends.hpp) for every topic type.
#include <memory>
#include <string>

#include "services/bus/detail/backends.hpp"
#include "services/bus/fast/fast_participant.hpp"
#include "services/bus/fast/fast_reader.hpp"
#include "services/bus/fast/fast_writer.hpp"

namespace ridanet::bus::fast {

std::shared_ptr<detail::ParticipantImpl> create_participant(int32_t domain_id,
                                                            const NetworkProfile& profile,
                                                            const DiscoveryScope& scope) {
  return std::make_shared<FastParticipant>(domain_id, profile, scope);
}

template <class T>
std::unique_ptr<detail::WriterImpl> make_writer(const std::shared_ptr<detail::ParticipantImpl>& p,
                                                const std::string& topic, const Qos& qos,
                                                detail::WriterHandlers handlers) {
  return std::make_unique<FastWriter<T>>(as_fast(p), topic, qos, std::move(handlers));
}

template <class T>
std::unique_ptr<detail::ReaderImpl> make_reader(const std::shared_ptr<detail::ParticipantImpl>& p,
                                                const std::string& topic, const Qos& qos,
                                                detail::ReaderHandlers handlers) {
  return std::make_unique<FastReader<T>>(as_fast(p), topic, qos, std::move(handlers));
}

RIDANET_FOR_EACH_TOPIC_TYPE(RIDANET_BUS_INSTANTIATE_ENDPOINTS)

}  // namespace ridanet::bus::fast
