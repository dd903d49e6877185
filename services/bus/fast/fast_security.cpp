#include "services/bus/fast/fast_security.hpp"

namespace ridanet::bus::fast {

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& f) {
  if (!f.enabled()) return;
  auto& props = qos.properties().properties();
  const auto set = [&](const char* name, const std::string& value) {
    props.emplace_back(name, value);
  };
  // Fast wants file URIs: "file://" then the path (three slashes for an absolute one).
  const auto file = [](const std::string& path) { return "file://" + path; };
  // Property names and plugin ids: OMG DDS Security 1.1 section 9 (builtin plugins) as Fast
  // DDS 2.9 spells them.
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file(f.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(f.identity_certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(f.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(f.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", file(f.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(f.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace ridanet::bus::fast
