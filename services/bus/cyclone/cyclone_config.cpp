#include "services/bus/cyclone/cyclone_config.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>

namespace ridanet::bus::cyclone {

std::string tracing_xml() {
  // Diagnostics only: RIDANET_CYCLONE_TRACE=discovery,... writes Cyclone's trace of those
  // categories to RIDANET_CYCLONE_TRACE_DIR (default /tmp)/cyclonedds-PID.log. The network
  // settings above are not affected by it.
  const char* cats = std::getenv("RIDANET_CYCLONE_TRACE");
  if (cats == nullptr || *cats == '\0')
    return "<Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>";
  const char* dir = std::getenv("RIDANET_CYCLONE_TRACE_DIR");
  return fmt::format(
      "<Tracing><Category>{}</Category><OutputFile>{}/cyclonedds-{}.log</OutputFile></Tracing>",
      cats, dir != nullptr && *dir != '\0' ? dir : "/tmp", getpid());
}

std::string config_xml(const NetworkProfile& p) {
  std::string peers;
  for (const auto& a : p.peers) peers += fmt::format("<Peer address=\"{}\"/>", a);
  // Id="any": a domain id not covered by the config would get Cyclone's defaults, which
  // multicast on eth0 here (DDS-NOTES).
  return fmt::format(
      "<CycloneDDS><Domain Id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"{}\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast><EnableMulticastLoopback>false"
      "</EnableMulticastLoopback></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>"
      "<Peers>{}</Peers>"
      "<Ports><Base>{}</Base><DomainGain>{}</DomainGain><ParticipantGain>{}</ParticipantGain>"
      "</Ports>"
      "<LeaseDuration>{:.3f}s</LeaseDuration>"
      "</Discovery>"
      "{}"
      "</Domain></CycloneDDS>",
      p.interface_address, p.max_participants_per_host - 1, peers, p.port_base, p.domain_gain,
      p.participant_gain, p.participant_lease_s, tracing_xml());
}

}  // namespace ridanet::bus::cyclone
