// The Cyclone DDS configuration the bus gives every domain it creates (no vendor headers here,
// so doctor and tests can print and check it).
#pragma once

#include <cstdint>
#include <string>

#include "services/bus/discovery_scope.hpp"
#include "services/bus/network_profile.hpp"

namespace ridanet::bus::cyclone {

// A complete <CycloneDDS> document for Domain Id="any": unicast on the profile's interface only,
// multicast off, the scope's participant index and unicast peers (every peer address at the
// discovery port of every index the scope announces to), the shared port mapping. Given to
// dds_create_domain for `domain_id`, which then ignores CYCLONEDDS_URI.
std::string config_xml(const NetworkProfile& profile, int32_t domain_id,
                       const DiscoveryScope& scope = DiscoveryScope::tool());

// The <Tracing> element: warnings to stderr, or the categories in RIDANET_CYCLONE_TRACE to a
// per-process file (diagnostics of discovery; see the .cpp).
std::string tracing_xml();

}  // namespace ridanet::bus::cyclone
