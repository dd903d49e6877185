#include "services/bus/cyclone/cyclone_config.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>

namespace ridanet::bus::cyclone {
namespace {

// Cyclone announces a participant again every min(SPDPInterval, lease - 2 s): 8 s with the
// profile's 10 s participant lease (ddsi handle_xevk_spdp). It answers a participant only when
// it first hears it, so an announcement dropped in a start-up's burst (the launcher's socket
// overflows when 400 stations announce themselves: BENCHMARKS.md 2) is made good only by the
// next round. 2 s: 400 stations, each its own participant, matched after 3.9-4.7 s instead of
// 10.0-10.4 s, and an idle 400-station string's CPU did not rise measurably (BENCHMARKS.md 2).
constexpr double kSpdpInterval_s = 2.0;

}  // namespace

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

std::string config_xml(const NetworkProfile& p, int32_t domain_id, const DiscoveryScope& scope) {
  // Explicit ports: a peer without one stands for every index up to MaxAutoParticipantIndex
  // (discovery_scope.hpp says why that does not scale).
  std::string peers;
  for (const auto& a : p.peers)
    for (const auto i : scope.announce_to(p))
      peers += fmt::format("<Peer address=\"{}:{}\"/>", a, discovery_unicast_port(p, domain_id, i));
  // A tool takes the first free index below the stations'; a station its own. Cyclone 0.10
  // refuses a ParticipantIndex above 120 ("out of range"), so a station is index 0 of a port
  // base moved up by its index: the same ports (RTPS 9.6.1.1 is linear in PB and the index).
  const std::string index = scope.is_tool()
                                ? fmt::format(
                                      "<ParticipantIndex>auto</ParticipantIndex>"
                                      "<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>",
                                      DiscoveryScope::kToolIndices - 1)
                                : std::string("<ParticipantIndex>0</ParticipantIndex>");
  const int32_t base =
      p.port_base + (scope.is_tool() ? 0 : p.participant_gain * scope.participant_index);
  // Id="any": a domain id not covered by the config would get Cyclone's defaults, which
  // multicast on eth0 here (DDS-NOTES).
  return fmt::format(
      "<CycloneDDS><Domain Id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"{}\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast><EnableMulticastLoopback>false"
      "</EnableMulticastLoopback></General>"
      "<Discovery>{}"
      "<Peers>{}</Peers>"
      "<Ports><Base>{}</Base><DomainGain>{}</DomainGain><ParticipantGain>{}</ParticipantGain>"
      "</Ports>"
      "<LeaseDuration>{:.3f}s</LeaseDuration>"
      "<SPDPInterval>{:.3f}s</SPDPInterval>"
      "</Discovery>"
      "{}"
      "</Domain></CycloneDDS>",
      p.interface_address, index, peers, base, p.domain_gain, p.participant_gain,
      p.participant_lease_s, kSpdpInterval_s, tracing_xml());
}

}  // namespace ridanet::bus::cyclone
