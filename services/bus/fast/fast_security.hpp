// DDS Security on Fast DDS 2.9: the built-in plugins, switched on by participant properties
// (Fast DDS manual, "Security" / "Property policy"), from a SecurityFiles set.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "services/bus/security_files.hpp"

namespace ridanet::bus::fast {

// Adds PKI-DH authentication, Access-Permissions access control and AES-GCM-GMAC
// cryptography with the given files to `qos`; does nothing when `files` is not enabled.
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

}  // namespace ridanet::bus::fast
