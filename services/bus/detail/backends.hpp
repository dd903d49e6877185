// Entry points of the two vendor backends (bus-private; no vendor headers here). Both backends
// have the same three functions, declared once by the macro below.
#pragma once

#include <memory>
#include <string>

#include "services/bus/detail/endpoint_impl.hpp"

// The entry points a backend namespace provides.
#define RIDANET_BUS_BACKEND_ENTRY_POINTS                                                           \
  std::shared_ptr<detail::ParticipantImpl> create_participant(                                     \
      int32_t domain_id, const NetworkProfile& profile, const DiscoveryScope& scope);              \
  template <class T>                                                                               \
  std::unique_ptr<detail::WriterImpl> make_writer(                                                 \
      const std::shared_ptr<detail::ParticipantImpl>& p, const std::string& topic, const Qos& qos, \
      detail::WriterHandlers handlers);                                                            \
  template <class T>                                                                               \
  std::unique_ptr<detail::ReaderImpl> make_reader(                                                 \
      const std::shared_ptr<detail::ParticipantImpl>& p, const std::string& topic, const Qos& qos, \
      detail::ReaderHandlers handlers);

// Explicit instantiation of make_writer/make_reader for topic type T, inside the namespace that
// defines them (each backend, and the dispatching ridanet::bus::detail).
#define RIDANET_BUS_INSTANTIATE_ENDPOINTS(T)                                           \
  template std::unique_ptr<detail::WriterImpl> make_writer<T>(                         \
      const std::shared_ptr<detail::ParticipantImpl>&, const std::string&, const Qos&, \
      detail::WriterHandlers);                                                         \
  template std::unique_ptr<detail::ReaderImpl> make_reader<T>(                         \
      const std::shared_ptr<detail::ParticipantImpl>&, const std::string&, const Qos&, \
      detail::ReaderHandlers);

namespace ridanet::bus::cyclone {
RIDANET_BUS_BACKEND_ENTRY_POINTS
}  // namespace ridanet::bus::cyclone

namespace ridanet::bus::fast {
RIDANET_BUS_BACKEND_ENTRY_POINTS
}  // namespace ridanet::bus::fast
