// The Fast DDS participant configuration, built in code from a NetworkProfile.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdint>

#include "services/bus/discovery_scope.hpp"
#include "services/bus/network_profile.hpp"

namespace ridanet::bus::fast {

// Everything network-related is set here, nothing is left to Fast's defaults or to XML:
// UDPv4 only (no shared memory), bound to profile.interface_address, unicast discovery to
// profile.peers, no multicast, the profile's RTPS port mapping and participant lease.
// Discovery follows `scope` (services/bus/discovery_scope.hpp): its fixed participant index or a
// free tool index, initial peers with an explicit port for each index it announces to.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(
    int32_t domain_id, const NetworkProfile& profile,
    const DiscoveryScope& scope = DiscoveryScope::tool());

// Empty when the process environment cannot change a participant built from participant_qos(),
// else what would change it and what to do (checked before every participant is created).
std::string environment_override();

}  // namespace ridanet::bus::fast
